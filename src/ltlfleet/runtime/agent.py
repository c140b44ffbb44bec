"""The per-robot agent: the one stateful object of ltlfleet.

An :class:`Agent` holds what one robot knows and remembers -- its current region and
Büchi set (tracked from the regions it enters), its progress along its plan, the
strategy's memory, the messages received -- and runs its strategy once per tick:

1. :meth:`Agent.receive` drains its bus subscriptions into an inbox. A runner calls it
   for every agent *before* any agent steps, so a message published at tick k is
   heard at tick k+1 whatever the order of the agents.
2. :meth:`Agent.step` takes what the robot senses this tick (its pose, the
   detections inside its sensing radius, the human command if any), updates the
   tracked region, Büchi set and plan progress, builds the
   :class:`~ltlfleet.runtime.strategies.Observation`, asks the strategy, applies a
   replan if the strategy made one, publishes the strategy's outgoing messages on
   ``fleet/robot/<name>/<channel>``, passes the command through the safety shield
   (:mod:`ltlfleet.control.shield`; off when ``ctx.shield.enabled`` is false), and
   returns the shielded command and the time-stamped events. A ``shield`` event marks
   each intervention: a run of ticks in which the shield changes the strategy's
   command, with gaps shorter than ``SHIELD_EVENT_GAP_TICKS``; a change of kind
   (limit, evade, stop) within one starts a new event.

Tracking and recovery (the agent's part, so that every strategy has it):

* Every region entered that is not the route's target is reported as a ``deviation``
  event, saying whether the tracked Büchi set keeps the plan's
  (:func:`~ltlfleet.runtime.recovery.keeps_plan`); a side region of the current move
  (harmless by :mod:`ltlfleet.planning.drivable`) or a step back that keeps it is
  tolerated, anything else marks the progress deviated and the strategy replans.
* In a blocked region or outside every region the strategy is not asked (no plan starts
  there): one ``recovery`` event, and the agent drives to the nearest free region from
  which the task is still satisfiable (:mod:`ltlfleet.runtime.recovery`), then replans.
* A strategy that finds no accepting run (``InfeasibleTaskError``) does not end the run:
  the robot stops that tick with a ``hold`` event saying why.
* Once the task is lost (a trap state: no accepting run remains) the robot stops for
  good and one ``task_lost`` event says so; the other robots go on.

The agent does not care which bus it has (in-process or Zenoh): it only publishes
bytes and drains subscriptions. It hears only its neighbours: a message whose sender
is not among the robots it senses this tick is dropped, as the paper's neighbour set
N_i(t) = {j : |p_i - p_j| <= R_i} prescribes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ltlfleet.control.nominal import PlanProgress, advance_progress, start_progress
from ltlfleet.control.shield.filter import ShieldInput, ShieldMap, ShieldResult, shield, shield_map
from ltlfleet.dynamics import Command
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.geometry import Pose
from ltlfleet.planning import Plan, optimal_plan
from ltlfleet.runtime.recovery import keeps_plan, recoverable, recovery_command, recovery_target
from ltlfleet.runtime.strategies import (
    AgentContext,
    Event,
    Observation,
    Received,
    Strategy,
)
from ltlfleet.sim.events import TimedEvent
from ltlfleet.sim.sensing import Detections
from ltlfleet.transport.bus import Bus, Subscription
from ltlfleet.transport.topics import TOPIC_PREFIX, topic_for

__all__ = ["TOPIC_PREFIX", "Agent", "AgentStep", "TimedEvent", "topic_for"]

SHIELD_EVENT_GAP_TICKS = 5  # shield changes this many ticks apart are separate interventions


@dataclass(frozen=True, slots=True)
class AgentStep:
    """The outcome of one agent tick."""

    command: Command
    events: tuple[TimedEvent, ...]
    human_driven: bool
    replanned: bool


class Agent:
    """One robot's agent; see the module docstring for the tick protocol."""

    def __init__(
        self,
        ctx: AgentContext,
        strategy: Strategy[Any],
        bus: Bus,
        plan: Plan,
        start: Pose,
    ) -> None:
        self.ctx = ctx
        self.strategy = strategy
        self.bus = bus
        self.memory: Any = strategy.initial_memory()
        region = ctx.workspace.region_index_at(start.point)
        if region is None:
            raise ValueError(f"robot {ctx.name} starts outside every region")
        self.region: int | None = region
        self.buchi: frozenset[int] = ctx.task.initial_buchi(region)
        self.plan = plan
        self.progress: PlanProgress = start_progress(plan, region)
        self.laps_done = 0  # laps of plans replaced by replans
        self.replans = 0
        self.last_command = Command()
        self._subs: list[Subscription] = [
            bus.subscribe(f"{TOPIC_PREFIX}/*/{ch}") for ch in strategy.channels
        ]
        self._inbox: list[Received] = []
        self.shield: ShieldMap | None = None
        if ctx.shield.enabled:
            self.shield = shield_map(
                ctx.task, ctx.workspace, ctx.bounds, ctx.footprint_radius_m, ctx.dt_s, ctx.shield
            )
        self.shield_action = "pass"  # the last intervention, until a calm gap ends it
        self.shield_interventions = 0  # ticks at which the shield changed the command
        self._calm_ticks = SHIELD_EVENT_GAP_TICKS
        self.where: int | None = region  # the region the robot is in now (None: off the map)
        self._route_buchi = self.buchi  # the Büchi set along the route (at ``progress.last``)
        self._recovering: int | None = None  # the region it recovers to, if any
        self._lost = False
        self._hold_reason: str | None = None
        self._pending: list[Event] = []  # events of region entries, for the next step

    @property
    def laps(self) -> int:
        """Suffix cycles completed, over every plan this robot has followed."""
        return self.laps_done + self.progress.laps

    def receive(self) -> None:
        """Move everything that arrived on the bus into the inbox."""
        skip = len(TOPIC_PREFIX) + 1
        for sub in self._subs:
            for sample in sub.drain():
                sender, _, channel = sample.topic[skip:].partition("/")
                if sender != self.ctx.name:
                    self._inbox.append(Received(channel, sender, sample.payload))

    def _track(self, pose: Pose) -> list[Event]:
        """Update where the robot is from its pose; the events of any region entry."""
        region = self.ctx.workspace.region_index_at(pose.point)
        self.where = region
        if region is not None and region != self.region:
            self.enter(region)
        out, self._pending = self._pending, []
        return out

    def enter(self, region: int) -> None:
        """The robot entered ``region``: update region, Büchi set and progress; a
        ``deviation`` event (reported at the next step) per entry off the route."""
        ctx = self.ctx
        before = self.progress
        self.region = region
        self.buchi = ctx.task.advance(self.buchi, region)
        if region == before.target and not before.deviated:
            self.progress = advance_progress(before, region)
            self._route_buchi = self.buchi
            return
        keeps = keeps_plan(ctx.task, self._route_buchi, self.buchi, before.target)
        sides = ctx.task.ts.side_regions(before.last, before.target)
        self.progress = advance_progress(before, region, sides=sides, keeps_plan=keeps)
        if region == before.target:  # back on the route after a deviation
            self._route_buchi = self.buchi
        names = ctx.ts.names
        verdict = "keeps the plan's" if keeps else "left the plan's"
        detail = (
            f"entered {names[region]} off the plan (move {names[before.last]} -> "
            f"{names[before.target]}): the tracked Büchi set {verdict}"
        )
        self._pending.append(Event("deviation", detail))

    def set_plan(self, plan: Plan) -> None:
        """Follow ``plan`` from the current region (a replan): progress restarts on it."""
        self.laps_done += self.progress.laps
        self.plan = plan
        here = self.region if self.region is not None else plan.start
        self.progress = start_progress(plan, here)
        self._route_buchi = self.buchi
        self.replans += 1

    def _unexpected(self, pose: Pose) -> tuple[Command, list[Event]] | None:
        """Recovery from a blocked region or off the map; None when the robot is free."""
        ctx, where = self.ctx, self.where
        if where is not None and where not in ctx.workspace.blocked:
            if self._recovering is None:
                return None
            self._recovering = None  # back in a free region: plan from here
            try:
                plan = optimal_plan(ctx.task, where, self.buchi, gamma=ctx.gamma)
            except InfeasibleTaskError:
                return None  # a trap state: the lost test stops it
            self.set_plan(plan)
            self.memory = self.strategy.initial_memory()
            return None if self._lost_now() else (Command(), [Event("replan", "recovered")])
        events: list[Event] = []
        if self._recovering is None:
            target = recovery_target(ctx, pose, self.buchi)
            if target is None:
                return Command(), []  # nowhere to go: the lost test reports it
            self._recovering = target
            what = "outside every region" if where is None else f"in blocked {ctx.ts.names[where]}"
            detail = f"{what}: recovering to {ctx.ts.names[target]}"
            events.append(Event("recovery", detail))
        return recovery_command(ctx, pose, self._recovering), events

    def _lost_now(self) -> bool:
        if self.where is not None and self.where in self.ctx.workspace.blocked:
            return not recoverable(self.ctx, self.buchi)
        return not self.buchi or (
            self.where is not None
            and not self.ctx.task.potential(self.where, self.buchi) < float("inf")
        )

    def step(
        self,
        time_s: float,
        pose: Pose,
        detections: Detections,
        human: Command | None = None,
    ) -> AgentStep:
        """Run the strategy on this tick's sensing; return the command and events."""
        events: list[Event] = self._track(pose)
        unexpected = None if self._lost else self._unexpected(pose)
        if not self._lost and self._lost_now():
            where = "off the map" if self.where is None else self.ctx.ts.names[self.where]
            events.append(Event("task_lost", f"no accepting run remains from {where}: stopped"))
            self._lost = True
        if unexpected is not None and not self._lost:
            self._inbox.clear()
            self.last_command = unexpected[0]
            return self._stamped(time_s, unexpected[0], [*events, *unexpected[1]], False, False)
        messages: tuple[Received, ...] = ()
        if self._inbox:
            near = {d.name for d in detections.robots}
            messages = tuple(m for m in self._inbox if m.sender in near)
            self._inbox.clear()
        obs = Observation(
            time_s, pose, self.last_command, self.region, self.buchi, self.progress,
            detections.robots, detections.people, messages, human,
        )  # fmt: skip
        try:
            decision = self.strategy.decide(self.ctx, obs, self.memory)
        except InfeasibleTaskError as exc:  # no accepting run from here: stop, do not abort
            if str(exc) != self._hold_reason:
                self._hold_reason = str(exc)
                events.append(Event("hold", f"{exc}: stopped"))
            self.last_command = Command()
            return self._stamped(time_s, Command(), events, False, False)
        self._hold_reason = None
        self.memory = decision.memory
        events += decision.events
        replanned = decision.plan is not None
        if decision.plan is not None:
            self.set_plan(decision.plan)
            if not any(e.kind == "replan" for e in events):
                events.append(Event("replan"))
        for out in decision.outgoing:
            self.bus.publish(topic_for(self.ctx.name, out.channel), out.payload)
        command = self._shielded(pose, detections, decision.command, events,
                                 human_driven=decision.human_driven)
        command = Command() if self._lost else command  # lost: stopped for good
        self.last_command = command
        return self._stamped(time_s, command, events, decision.human_driven, replanned)

    def _shielded(
        self, pose: Pose, detections: Detections, command: Command, events: list[Event], *,
        human_driven: bool = False,
    ) -> Command:
        """The command after the safety shield; an event when an intervention starts.

        While a person drives, the shield keeps the mixed-initiative controller's d_s
        from the trap regions too (an evasion pushed the driven robot of
        ``human_in_the_loop_trap.yaml`` to 2 mm from its forbidden cell)."""
        if self.shield is None:
            return command
        discs = tuple(d.disc for d in detections.robots + detections.people)
        robots = frozenset(range(len(detections.robots)))
        floor = self.ctx.mic.safety_distance_m if human_driven else 0.0
        x = ShieldInput(pose, self.last_command, self.region, self.buchi, discs, robots,
                        self.shield_action == "evade", floor)  # fmt: skip
        res: ShieldResult = shield(self.shield, x, command)
        if res.action != "pass":
            self.shield_interventions += 1
            if self._calm_ticks >= SHIELD_EVENT_GAP_TICKS or res.action != self.shield_action:
                events.append(Event("shield", f"{res.action}: {res.reason}"))
            self._calm_ticks = 0
            self.shield_action = res.action
        else:
            self._calm_ticks += 1
            if self._calm_ticks >= SHIELD_EVENT_GAP_TICKS:
                self.shield_action = "pass"
        return res.command

    def _stamped(
        self, time_s: float, cmd: Command, events: list[Event], human: bool, replanned: bool
    ) -> AgentStep:
        stamped = tuple(TimedEvent(time_s, self.ctx.name, e.kind, e.detail) for e in events)
        return AgentStep(cmd, stamped, human, replanned)
