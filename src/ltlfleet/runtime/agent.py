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

The agent does not care which bus it has (in-process or Zenoh): it only publishes
bytes and drains subscriptions. It hears only its neighbours: a message whose sender
is not among the robots it senses this tick is dropped, as the paper's neighbour set
N_i(t) = {j : |p_i - p_j| <= R_i} prescribes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ltlfleet.control.nominal import PlanProgress, advance_progress, start_progress
from ltlfleet.control.shield import ShieldInput, ShieldMap, ShieldResult, shield, shield_map
from ltlfleet.dynamics import Command
from ltlfleet.geometry import MovingDisc, Pose
from ltlfleet.planning import Plan
from ltlfleet.runtime.bus import Bus, Subscription
from ltlfleet.runtime.strategies import (
    AgentContext,
    Event,
    EventKind,
    Observation,
    Received,
    Strategy,
)
from ltlfleet.sim.sensing import Detections

__all__ = ["TOPIC_PREFIX", "Agent", "AgentStep", "TimedEvent", "topic_for"]

TOPIC_PREFIX = "fleet/robot"
SHIELD_EVENT_GAP_TICKS = 5  # shield changes this many ticks apart are separate interventions


def topic_for(robot: str, channel: str) -> str:
    """The topic a robot publishes a channel on: ``fleet/robot/<robot>/<channel>``."""
    return f"{TOPIC_PREFIX}/{robot}/{channel}"


@dataclass(frozen=True, slots=True)
class TimedEvent:
    """An event with its time and robot, as the report lists it."""

    time_s: float
    robot: str
    kind: EventKind
    detail: str = ""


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

    def _track(self, pose: Pose) -> None:
        region = self.ctx.workspace.region_index_at(pose.point)
        if region is not None and region != self.region:
            self.region = region
            self.buchi = self.ctx.task.advance(self.buchi, region)
            self.progress = advance_progress(self.progress, region)

    def step(
        self,
        time_s: float,
        pose: Pose,
        detections: Detections,
        human: Command | None = None,
    ) -> AgentStep:
        """Run the strategy on this tick's sensing; return the command and events."""
        self._track(pose)
        messages: tuple[Received, ...] = ()
        if self._inbox:
            near = {d.name for d in detections.robots}
            messages = tuple(m for m in self._inbox if m.sender in near)
            self._inbox.clear()
        obs = Observation(
            time_s,
            pose,
            self.last_command,
            self.region,
            self.buchi,
            self.progress,
            detections.robots,
            detections.people,
            messages,
            human,
        )
        decision = self.strategy.decide(self.ctx, obs, self.memory)
        self.memory = decision.memory
        events: list[Event] = list(decision.events)
        replanned = decision.plan is not None
        if decision.plan is not None:
            self.laps_done += self.progress.laps
            self.plan = decision.plan
            here = self.region if self.region is not None else decision.plan.start
            self.progress = start_progress(decision.plan, here)
            self.replans += 1
            if not any(e.kind == "replan" for e in events):
                events.append(Event("replan"))
        for out in decision.outgoing:
            self.bus.publish(topic_for(self.ctx.name, out.channel), out.payload)
        command = self._shielded(pose, detections, decision.command, events)
        self.last_command = command
        stamped = tuple(TimedEvent(time_s, self.ctx.name, e.kind, e.detail) for e in events)
        return AgentStep(command, stamped, decision.human_driven, replanned)

    def _shielded(
        self, pose: Pose, detections: Detections, command: Command, events: list[Event]
    ) -> Command:
        """The command after the safety shield; an event when an intervention starts."""
        if self.shield is None:
            return command
        discs = tuple(
            MovingDisc(d.position.x_m, d.position.y_m, d.radius_m, d.vx_mps, d.vy_mps)
            for d in detections.robots + detections.people
        )
        robots = frozenset(range(len(detections.robots)))
        x = ShieldInput(pose, self.last_command, self.region, self.buchi, discs, robots,
                        self.shield_action == "evade")  # fmt: skip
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
