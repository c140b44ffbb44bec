"""The simulator side of a distributed run: the world, the people and the shared clock.

:class:`SimServer` owns the world (:mod:`ltlfleet.sim.world`) and drives time. Tick k:

1. distances, contacts and sensing for every robot (as in the in-process runner);
   the metrics fold them in;
2. liveliness: which agents are up (``NS/alive/agent/<robot>``). An agent that
   vanished is *lost*: its robot is halted (zero command) until an agent for it comes
   back (*rejoined*); both are events in the report;
3. one :class:`~ltlfleet.transport.wire.WorldView` per robot on ``NS/sim/view/<robot>``:
   pose, region and Büchi set as the simulator tracks them, the detections inside the
   robot's sensing radius, whether it is halted, and how many broadcasts each sensed
   robot said (in its command of tick k - 1) it published, so the agent can wait for
   exactly those before it decides (the in-process rule: heard at the next tick);
4. the server waits for a :class:`~ltlfleet.transport.wire.CommandMsg` of tick k from
   every live agent, at most ``tick_timeout_s`` of wall clock, then applies what has
   arrived. A robot without a command for tick k holds still (zero command, the safe
   choice for a unicycle); a command for an earlier tick is **late**: counted and
   discarded, never applied out of time. Commands that never arrive are **dropped**;
5. the world steps by dt (optionally paced to the wall clock with ``real_time``).

The result is the in-process runner's :class:`~ltlfleet.runtime.runner.RunResult`
(so the same report and figures are made from it) plus :class:`TransportStats`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ltlfleet.dynamics import Command, UnicycleParams, saturate
from ltlfleet.errors import FormatError, LtlfleetError
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import Plan, compile_robot_tasks, optimal_plan
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.setup import person_model, person_seeds, shield_notes
from ltlfleet.runtime.tick_hook import TickHook
from ltlfleet.runtime.tick_loop import RunResult, SourceTotals, TickCommands, run_ticks
from ltlfleet.runtime.transport_stats import RobotTransport, TransportStats
from ltlfleet.sim.collisions import StepGeometry
from ltlfleet.sim.sensing import Detections
from ltlfleet.sim.world import RobotModel, SimModel, WorldState, initial_world
from ltlfleet.transport import codec
from ltlfleet.transport.bus import LivelinessBus, wait_for_sample
from ltlfleet.transport.wire import CommandMsg, SentCount, SimStatus, Topics, WorldView
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario

__all__ = ["RobotTransport", "SimServer", "TransportStats", "world_model"]


@dataclass(frozen=True, slots=True, eq=False)
class WorldSide:
    """What the simulator needs of a scenario: the model, the initial plans, the seeds."""

    model: SimModel
    plans: tuple[Plan, ...]
    strategy_names: tuple[str, ...]
    person_seeds: tuple[int | None, ...]
    human_robots: frozenset[int]


def world_model(sc: Scenario, *, strategy: str | None = None) -> WorldSide:
    """Compile the tasks and build the world model, without building any strategy."""
    ws = sc.workspace_model()
    tasks = compile_robot_tasks(sc)
    robots, plans, names = [], [], []
    name = strategy or sc.strategy
    humans = {h.robot for h in sc.human_inputs}
    for i, spec in enumerate(sc.robots):
        task = tasks[i]
        start = Pose(spec.start.x_m, spec.start.y_m, spec.start.theta_rad)
        bounds = UnicycleParams(spec.v_max_mps, spec.w_max_radps, spec.a_max_mps2)
        robots.append(RobotModel(spec.name, start, bounds, spec.footprint_radius_m,
                                 spec.sensing_radius_m, task))  # fmt: skip
        plans.append(optimal_plan(task, sc.start_region(i), gamma=sc.gamma, robot=spec.name))
        names.append(f"{name}+mic" if spec.name in humans else name)
    people = tuple(person_model(p, ws) for p in sc.people)
    seeds = person_seeds(sc)
    model = SimModel(ws, tuple(robots), people, sc.dt_s)
    human_idx = frozenset(i for i, r in enumerate(sc.robots) if r.name in humans)
    return WorldSide(model, tuple(plans), tuple(names), seeds, human_idx)


class SimServer:
    """Runs the world and the clock over a bus; agents run elsewhere (module docstring)."""

    def __init__(
        self,
        sc: Scenario,
        bus: LivelinessBus,
        *,
        duration_s: float | None = None,
        seed: int | None = None,
        strategy: str | None = None,
        params: RuntimeParams | None = None,
        topics: Topics | None = None,
        on_tick: Callable[[float], None] | None = None,
        world: WorldSide | None = None,
        injected_drops: Callable[[], int] | None = None,
    ) -> None:
        self.sc = sc
        self.bus = bus
        self.params = params if params is not None else sc.runtime
        self.topics = topics if topics is not None else Topics()
        self.duration_s = sc.duration_s if duration_s is None else duration_s
        self.seed = sc.seed if seed is None else seed
        self.side = world if world is not None else world_model(sc, strategy=strategy)
        self.on_tick = on_tick
        # a watcher (the live view): called at the start of every tick, may pause the clock;
        # it sees no agents (they run elsewhere) and cannot change the world
        self.before_tick: TickHook | None = None
        self._injected = injected_drops
        names = self.side.model.robot_names
        self.stats = TransportStats({n: RobotTransport() for n in names})
        self._index = {n: i for i, n in enumerate(names)}
        self._cmds = bus.subscribe(self.topics.all_commands)
        self._token = bus.declare_token(self.topics.sim_alive)

    def alive_robots(self) -> frozenset[str]:
        keys = self.bus.alive(self.topics.all_agents_alive)
        return frozenset(r for k in keys if (r := self.topics.robot_of(k)) in self._index)

    def wait_for_agents(self, timeout_s: float | None = None) -> None:
        """Block until every robot's agent is alive; LtlfleetError naming the missing ones."""
        limit = self.params.startup_timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + limit
        names = self.side.model.robot_names
        while True:
            up = self.alive_robots()
            if up >= set(names):
                return
            if time.monotonic() > deadline:
                missing = ", ".join(n for n in names if n not in up)
                raise LtlfleetError(f"agents not up after {limit:g} s: {missing}")
            self._status("waiting", 0, 0.0)
            time.sleep(0.05)

    def _status(self, state: Literal["waiting", "running", "done"], tick: int, t: float) -> None:
        msg = SimStatus(state, tick, t, self.side.model.robot_names)
        self.bus.publish(self.topics.status, codec.encode(msg))

    def run(self) -> RunResult:
        """Run the whole clock; returns the run's result (transport figures in ``stats``).

        The tick itself is the in-process runner's (:func:`~ltlfleet.runtime.tick_loop.run_ticks`);
        :class:`_BusSource` publishes the views and collects the commands; the final plans
        are the ones the agents last reported in their commands.
        """
        model = self.side.model
        rng = np.random.default_rng(self.seed)
        person_rngs = [
            np.random.default_rng(s if s is not None else [self.seed, k])
            for k, s in enumerate(self.side.person_seeds)
        ]
        world = initial_world(model, rng)
        steps = max(0, round(self.duration_s / model.dt_s))
        source = _BusSource(self, set(self.alive_robots()), time.monotonic())
        self._status("running", 0, 0.0)
        result = run_ticks(
            model, world, source, steps=steps, rng=rng, person_rngs=person_rngs,
            plans=self.side.plans, seed=self.seed, strategy_names=self.side.strategy_names,
            initial_events=shield_notes(self.sc, model.robots),
            before_tick=self.before_tick, on_tick=self.on_tick,
        )  # fmt: skip
        self._drain_late(steps)
        for _ in range(3):  # status is best effort: say it a few times
            self._status("done", steps, steps * model.dt_s)
        self.stats.ticks = steps
        self.stats.wall_s = time.monotonic() - source.t_wall0
        if self._injected is not None:
            self.stats.views_dropped_by_faults = self._injected()
        return result

    def _liveliness(
        self, k: int, t: float, was_alive: set[str]
    ) -> tuple[set[str], list[TimedEvent]]:
        """Who is up now, and the losses and rejoins since the last tick (counted)."""
        alive = set(self.alive_robots())
        events = []
        for nm in self.side.model.robot_names:
            if nm in was_alive and nm not in alive:
                self.stats.robots[nm].losses += 1
                events.append(TimedEvent(t, nm, "agent_lost", "robot halted"))
            elif nm not in was_alive and nm in alive and k > 0:
                self.stats.robots[nm].rejoins += 1
                events.append(TimedEvent(t, nm, "agent_rejoined", "robot released"))
        return alive, events

    def _publish_views(
        self, k: int, t: float, world: WorldState, dets: Sequence[Detections], alive: set[str],
        sent: dict[str, tuple[SentCount, ...]],
    ) -> None:  # fmt: skip
        rxy, pxy = world.robot_xy(), world.person_xy()
        for i, nm in enumerate(self.side.model.robot_names):
            det, rs = dets[i], world.robots[i]
            human = i in self.side.human_robots
            view = WorldView(
                nm, k, t, rs.pose, rs.command, rs.region, rs.buchi, det.robots, det.people,
                nm not in alive, self.params.tick_timeout_s,
                tuple(Point(float(x), float(y)) for x, y in pxy) if human else (),
                tuple(Point(float(x), float(y)) for j, (x, y) in enumerate(rxy) if j != i)
                if human else (),
                tuple(c for d in det.robots for c in sent.get(d.name, ())),
            )  # fmt: skip
            self.bus.publish(self.topics.view(nm), codec.encode(view))
            self.stats.robots[nm].views_sent += 1

    def _apply(self, i: int, nm: str, msg: CommandMsg | None, alive: set[str]) -> Command:
        """Count one robot's reply of this tick; the command to apply (zero if none)."""
        rt = self.stats.robots[nm]
        if nm not in alive:
            rt.halted_ticks += 1
        if msg is None:
            if nm in alive:
                rt.missing += 1
            return Command()
        rt.late_broadcasts[msg.incarnation] = msg.broadcasts_late
        if rt.cpu_first_s is None:
            rt.cpu_first_s = msg.cpu_s
        rt.cpu_s = msg.cpu_s if msg.cpu_s > rt.cpu_s else rt.cpu_s
        return saturate(msg.command, self.side.model.robots[i].bounds)

    def _collect(self, k: int, alive: set[str], sent_at: float) -> dict[str, CommandMsg]:
        """Commands of tick ``k`` that arrive before the deadline; count late ones."""
        got: dict[str, CommandMsg] = {}
        deadline = time.monotonic() + self.params.tick_timeout_s
        while True:
            for sample in self._cmds.drain():
                msg = self._decode(sample.payload)
                if msg is None or msg.robot not in self._index:
                    self.stats.malformed += 1
                    continue
                rt = self.stats.robots[msg.robot]
                rt.injected_drops = max(rt.injected_drops, msg.injected_drops)
                if msg.tick < k:
                    rt.late += 1
                elif msg.tick == k and msg.robot not in got:
                    now = time.time()
                    rt.on_time += 1
                    rt.latency_s.append(max(0.0, now - msg.sent_wall_s))
                    rt.round_trip_s.append(max(0.0, now - sent_at))
                    got[msg.robot] = msg
            if alive <= got.keys():
                return got
            left = deadline - time.monotonic()
            if left <= 0:
                return got
            if not wait_for_sample(self._cmds, min(left, 0.05)):
                time.sleep(0.0005 if left > 0.0005 else 0.0)

    def _drain_late(self, k: int) -> None:
        for sample in self._cmds.drain():
            msg = self._decode(sample.payload)
            if msg is not None and msg.robot in self._index and msg.tick < k:
                self.stats.robots[msg.robot].late += 1

    @staticmethod
    def _decode(payload: bytes) -> CommandMsg | None:
        try:
            return codec.decode_as(payload, CommandMsg)
        except FormatError:
            return None

    def close(self) -> None:
        self._cmds.close()
        self._token.undeclare()


class _BusSource:
    """The simulator server's command source: views out, commands back, over the bus."""

    def __init__(self, server: SimServer, alive: set[str], t_wall0: float) -> None:
        self.server = server
        self.was_alive = alive
        self.t_wall0 = t_wall0
        self.sent: dict[str, tuple[SentCount, ...]] = {}  # last tick's broadcasts, per robot
        self.plans = list(server.side.plans)  # the newest plan each agent reported
        self.laps: dict[str, dict[int, tuple[int, int]]] = {
            nm: {} for nm in server.side.model.robot_names
        }

    @property
    def agents(self) -> Sequence[Agent]:
        return ()  # they run elsewhere

    @property
    def accepts_changes(self) -> bool:
        return False  # a watcher only: the agents would not know of a change

    def commands(
        self, k: int, t: float, model: SimModel, world: WorldState, geo: StepGeometry,
        detections: Sequence[Detections],
    ) -> TickCommands:  # fmt: skip
        srv = self.server
        alive, events = srv._liveliness(k, t, self.was_alive)
        self.was_alive = alive
        sent_at = time.time()
        srv._publish_views(k, t, world, detections, alive, self.sent)
        got = srv._collect(k, alive, sent_at)
        self.sent = {nm: msg.broadcasts for nm, msg in got.items()}
        commands: list[Command] = []
        human: list[bool] = []
        notes: list[TimedEvent] = []
        for i, nm in enumerate(model.robot_names):
            msg = got.get(nm)
            commands.append(srv._apply(i, nm, msg, alive))
            human.append(msg is not None and msg.human_driven)
            if msg is not None:
                self.laps[nm][msg.incarnation] = (msg.laps, msg.replans)
                if msg.plan is not None:
                    self.plans[i] = msg.plan
                for e in msg.events:  # the agent's setup notes: its human input is missing
                    note = e.kind == "human_input_unavailable"
                    (notes if note else events).append(TimedEvent(t, nm, e.kind, e.detail))
        return TickCommands(tuple(commands), tuple(human), tuple(events), tuple(notes))

    def after_step(self, k: int) -> None:
        if self.server.params.real_time:
            delay = self.t_wall0 + (k + 1) * self.server.side.model.dt_s - time.monotonic()
            if delay > 0:
                time.sleep(delay)

    def totals(self) -> SourceTotals:
        names = self.server.side.model.robot_names
        return SourceTotals(
            tuple(sum(v[0] for v in self.laps[nm].values()) for nm in names),
            tuple(sum(v[1] for v in self.laps[nm].values()) for nm in names),
            tuple(self.plans),
        )
