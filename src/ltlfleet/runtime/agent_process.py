"""The agent side of a distributed run: one robot's agent, driven by the simulator's clock.

:func:`run_agent` builds the robot's :class:`~ltlfleet.runtime.agent.Agent` (the same
class, strategy and messages as in-process; only the bus differs), declares the
liveliness token ``NS/alive/agent/<robot>``, and then for every
:class:`~ltlfleet.transport.wire.WorldView` it receives:

1. it takes the newest view (older ones that queued up are skipped: acting on stale
   poses would be worse than acting once on the newest);
2. it aligns its tracked region and Büchi set with the simulator's (ground truth, so
   a view lost in transit cannot make the agent miss a region);
3. it waits (at most ``broadcast_wait_fraction`` of the tick deadline) until it holds
   every broadcast that the view says its neighbours published at the previous tick
   (:class:`~ltlfleet.transport.ticked.TickedBus`: broadcasts of tick k are heard at
   tick k + 1 exactly, as in-process, however loaded the machine; one that misses the
   wait is counted late and reported in the command);
4. it drains its inbox (neighbours' broadcasts), steps the agent, publishes the
   strategy's broadcasts (framed with the tick) and replies with a
   :class:`~ltlfleet.transport.wire.CommandMsg` for that tick, which counts them.

Rejoining: the first view an agent gets carries the robot's current region and Büchi
set. If the run is already under way (tick > 0) the agent *resumes*: it replans from
(region, Büchi set) -- exactly the global replan of the planning layer -- instead of
starting its task over. It stops when the simulator says ``done``, when the
simulator's liveliness token ``NS/alive/sim`` is gone, or after ``sim_timeout_s`` of
silence.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ltlfleet.dynamics import Command
from ltlfleet.errors import InfeasibleTaskError, LtlfleetError
from ltlfleet.planning import Plan, compile_robot_tasks, optimal_plan
from ltlfleet.runtime.agent import TOPIC_PREFIX, Agent, AgentStep
from ltlfleet.runtime.setup import RobotParts, robot_parts
from ltlfleet.runtime.strategies import (
    Event,
    HumanView,
)
from ltlfleet.sim.sensing import Detections
from ltlfleet.transport import codec
from ltlfleet.transport.bus import LivelinessBus, Sample, Subscription, wait_for_sample
from ltlfleet.transport.ticked import TickedBus
from ltlfleet.transport.wire import CommandMsg, SimStatus, Topics, WorldView
from ltlfleet.world.scenario import Scenario

__all__ = ["AgentSummary", "prepare_agent", "run_agent"]


def prepare_agent(
    sc: Scenario,
    robot: str,
    *,
    strategy: str | None = None,
    scenario_dir: Path = Path("."),
    seed: int | None = None,
) -> RobotParts:
    """Compile and plan one robot's task and build its strategy (as ``setup.prepare`` does)."""
    i = sc.robot_index(robot)
    task = compile_robot_tasks(sc)[i]
    return robot_parts(sc, i, task, strategy=strategy, scenario_dir=scenario_dir, seed=seed)


@dataclass(frozen=True, slots=True)
class AgentSummary:
    """How an agent's run ended."""

    robot: str
    ticks: int
    skipped_views: int
    resumed_at_tick: int | None
    reason: str


def _sync(agent: Agent, view: WorldView) -> None:
    """Adopt the simulator's region and Büchi set (ground truth) before stepping."""
    if view.region is not None and view.region != agent.region:
        agent.enter(view.region)
    agent.buchi = view.buchi


def _resume(agent: Agent, view: WorldView, gamma: float) -> list[Event]:
    """Replan from the robot's current (region, Büchi set): the rejoin of a restarted agent."""
    if view.region is None:
        return [Event("hold", "rejoined outside every region")]
    agent.region = view.region
    agent.buchi = view.buchi
    try:
        plan = optimal_plan(
            agent.ctx.task, view.region, view.buchi, gamma=gamma, robot=agent.ctx.name
        )
    except InfeasibleTaskError as exc:
        return [Event("hold", f"rejoined in a trap: {exc}")]
    agent.set_plan(plan)
    return [Event("replan", f"resumed at t={view.time_s:g} s from region "
                            f"{agent.ctx.workspace.names[view.region]}")]  # fmt: skip


@contextmanager
def _present(
    bus: LivelinessBus, key: str, ticked: TickedBus, *inboxes: Subscription
) -> Iterator[None]:
    """The agent's liveliness token ``key`` while the block runs, declared once every
    inbox exists (the simulator counts on an agent it sees hearing it); the token is
    withdrawn and the inboxes closed however the block ends."""
    token = bus.declare_token(key)
    try:
        yield
    finally:
        token.undeclare()
        ticked.close_subscriptions()
        for inbox in inboxes:
            inbox.close()


def _read_status(status: Subscription, last_heard: float) -> tuple[float, bool]:
    """Drain the simulator's status topic: when it was last heard from, and whether the
    run is done."""
    for s in status.drain():
        try:
            st = codec.decode_as(s.payload, SimStatus)
        except LtlfleetError:
            continue
        last_heard = time.monotonic()
        if st.state == "done":
            return last_heard, True
    return last_heard, False


def _why_silent(
    bus: LivelinessBus, tp: Topics, last_heard: float, timeout_s: float, ticks: int,
    seen_sim: bool,
) -> tuple[str | None, bool]:
    """No view came: the reason to stop (None: keep waiting), and whether the simulator's
    token has been seen (asked only after a second of silence in a run under way)."""
    silent_s = time.monotonic() - last_heard
    if silent_s > timeout_s:
        return "simulator silent", seen_sim
    if silent_s > 1.0 and ticks > 0:
        sim_up = bool(bus.alive(tp.sim_alive))
        if seen_sim and not sim_up:
            return "simulator gone", seen_sim
        return None, seen_sim or sim_up
    return None, seen_sim


def _newest_view(batch: list[Sample], last_tick: int) -> tuple[WorldView | None, int]:
    """The newest view after ``last_tick`` in ``batch`` (None: none), and how many it skips.

    Samples that do not decode are dropped; a delayed older view is skipped, and so is
    every fresh view but the newest.
    """
    decoded: list[WorldView] = []
    for s in batch:
        try:
            decoded.append(codec.decode_as(s.payload, WorldView))
        except LtlfleetError:
            continue
    fresh = [v for v in decoded if v.tick > last_tick]
    skipped = len(decoded) - min(1, len(fresh))
    if not fresh:
        return None, skipped
    return max(fresh, key=lambda v: v.tick), skipped


def _step(agent: Agent, p: RobotParts, ticked: TickedBus, view: WorldView) -> AgentStep:
    """Steps 2 and 4: align with the simulator, drain the inbox, decide on ``view``."""
    _sync(agent, view)
    agent.receive()
    ticked.counting = True
    human = None
    if p.human is not None:
        hv = HumanView(view.time_s, view.pose, view.everyone_people,
                       view.everyone_robots, p.ctx.task.trap_regions(agent.buchi))
        human = p.human.poll(hv)
    return agent.step(view.time_s, view.pose, Detections(view.robots, view.people), human)


def _reply(
    robot: str, incarnation: int, view: WorldView, agent: Agent, out: AgentStep,
    pending: list[Event], ticked: TickedBus, injected_drops: Callable[[], int] | None,
    plan: Plan | None,
) -> CommandMsg:
    """Step 4's answer to ``view``: the command (a stop if the simulator halted the robot),
    the events since the last reply, this incarnation's running totals and its plan when
    it changed since the last reply."""
    events = tuple(pending) + tuple(Event(e.kind, e.detail) for e in out.events)
    cmd = out.command if not view.halted else Command()
    return CommandMsg(
        robot, view.tick, cmd, events, out.human_driven, incarnation, time.time(),
        agent.laps, agent.replans, time.process_time(),
        injected_drops() if injected_drops is not None else 0, ticked.take_sent(),
        ticked.late, plan,
    )  # fmt: skip


def run_agent(
    sc: Scenario,
    robot: str,
    bus: LivelinessBus,
    *,
    strategy: str | None = None,
    scenario_dir: Path = Path("."),
    topics: Topics | None = None,
    sim_timeout_s: float = 30.0,
    injected_drops: Callable[[], int] | None = None,
    parts: RobotParts | None = None,
    broadcast_wait_fraction: float = 0.5,
) -> AgentSummary:
    """Serve one robot until the simulator is done (see the module docstring).

    ``broadcast_wait_fraction`` of a view's ``reply_within_s`` is the longest the agent
    waits for the neighbours' announced broadcasts before deciding anyway.
    """
    tp = topics if topics is not None else Topics()
    p = parts if parts is not None else prepare_agent(
        sc, robot, strategy=strategy, scenario_dir=scenario_dir
    )
    views = bus.subscribe(tp.view(robot))
    status = bus.subscribe(tp.status)
    incarnation = time.time_ns() & 0x7FFFFFFFFFFF
    agent: Agent | None = None
    sent_plan: Plan | None = None  # the plan last sent to the simulator
    channels = tuple(f"{TOPIC_PREFIX}/*/{ch}" for ch in p.strategy.channels)
    ticked = TickedBus(bus, robot, channels)
    last_tick = -1
    # watch the simulator's token from the start: Zenoh's first liveliness answer is a
    # query that a loaded machine can time out, and "not seen" must not read as "gone"
    seen_sim = bool(bus.alive(tp.sim_alive))
    ticks = skipped = 0
    resumed: int | None = None
    last_heard = time.monotonic()
    pending: list[Event] = [Event("human_input_unavailable", n) for n in p.notes]
    with _present(bus, tp.agent_alive(robot), ticked, views, status):
        while True:
            if not wait_for_sample(views, 0.05):
                time.sleep(0.0005)
            last_heard, done = _read_status(status, last_heard)
            if done:
                return AgentSummary(robot, ticks, skipped, resumed, "done")
            batch = views.drain()
            if not batch:
                why, seen_sim = _why_silent(bus, tp, last_heard, sim_timeout_s, ticks, seen_sim)
                if why is not None:
                    return AgentSummary(robot, ticks, skipped, resumed, why)
                continue
            last_heard = time.monotonic()
            if not seen_sim:  # cheap after the first call: the watch's current set
                seen_sim = bool(bus.alive(tp.sim_alive))
            view, passed = _newest_view(batch, last_tick)
            skipped += passed
            if view is None:
                continue
            last_tick = view.tick
            ticked.begin(view)
            if agent is None:
                agent = Agent(p.ctx, p.strategy, ticked, p.plan, view.pose)
                if view.tick > 0:
                    resumed = view.tick
                    pending += _resume(agent, view, sc.gamma)
            else:
                budget = broadcast_wait_fraction * view.reply_within_s
                ticked.await_announced(view, last_heard + budget)
            out = _step(agent, p, ticked, view)
            plan, sent_plan = (agent.plan if agent.plan is not sent_plan else None), agent.plan
            msg = _reply(robot, incarnation, view, agent, out, pending, ticked, injected_drops,
                         plan)  # fmt: skip
            pending = []
            bus.publish(tp.command(robot), codec.encode(msg))
            ticks += 1
