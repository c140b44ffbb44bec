"""The one tick loop: what is measured and recorded at every tick, whoever decides the commands.

The in-process runner (:mod:`ltlfleet.runtime.runner`) and the simulator server of a
distributed run (:mod:`ltlfleet.runtime.sim_server`) both call :func:`run_ticks`; they
differ only in their :class:`CommandSource` (agents stepped in this process, or agents
asked over a bus). Tick k at time t_k:

1. ``before_tick`` (:mod:`ltlfleet.runtime.tick_hook`), the final tick included; it may
   pace the run and, if the source allows it, change the model and world;
2. distances, contacts and sensing for all robots at once (:mod:`ltlfleet.sim.collisions`),
   folded into the metrics; positions and headings go into the trace;
3. the source gives one command per robot (plus which ones a human shaped, and events);
4. the world advances by dt (:func:`ltlfleet.sim.world.step_world`); the trace records
   the commands *as applied* (saturated and acceleration-limited), the metrics the step.

So both kinds of run record the same quantities at the same moment.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, TypeVar

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import Command
from ltlfleet.planning import Plan
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.metrics import CollisionTotals, MetricsAccumulator, RobotStats
from ltlfleet.runtime.tick_hook import TickHook, TickState
from ltlfleet.sim.collisions import StepGeometry, obstacle_field, step_geometry
from ltlfleet.sim.sensing import Detections, detections_for_all
from ltlfleet.sim.world import SimModel, WorldState, step_world

__all__ = ["CommandSource", "RunResult", "SourceTotals", "TickCommands", "Trace", "run_ticks"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, slots=True, eq=False)
class Trace:
    """Everything that moved, per tick: ``robots[k, i] = (x, y, theta, v, w)``.

    ``human_driven[k, i]`` marks ticks whose command a human shaped; ``people[k, p]``
    is person p's position. Arrays are read-only.
    """

    times_s: FloatArray
    robots: FloatArray
    human_driven: BoolArray
    people: FloatArray


@dataclass(frozen=True, slots=True, eq=False)
class RunResult:
    """The outcome of a run: per-robot statistics, events, collisions and the trace."""

    model: SimModel
    plans: tuple[Plan, ...]
    final_plans: tuple[Plan, ...]
    stats: tuple[RobotStats, ...]
    events: tuple[TimedEvent, ...]
    collisions: int
    trace: Trace
    duration_s: float
    seed: int
    strategies: tuple[str, ...]
    final_world: WorldState
    collision_totals: CollisionTotals = field(default_factory=CollisionTotals)


@dataclass(frozen=True, slots=True)
class TickCommands:
    """A source's answer for one tick: one command per robot, in robot order.

    ``notes`` are setup notes the source learned only now (an agent elsewhere says in its
    first reply why its human input is missing); they are recorded ahead of the run's
    ``initial_events``, where the in-process runner has them from the start.
    """

    commands: tuple[Command, ...]
    human_driven: tuple[bool, ...]
    events: tuple[TimedEvent, ...] = ()
    notes: tuple[TimedEvent, ...] = ()


@dataclass(frozen=True, slots=True)
class SourceTotals:
    """What a source knows at the end: laps and replans per robot, the plans in force, and
    ``events`` it gathered on its own (each stamped with its time; a ROS 2 agent's status)."""

    laps: tuple[int, ...]
    replans: tuple[int, ...]
    final_plans: tuple[Plan, ...]
    events: tuple[TimedEvent, ...] = ()


class CommandSource(Protocol):
    """Who decides the commands: agents in this process, or agents over a bus."""

    @property
    def agents(self) -> Sequence[Agent]:
        """The agent objects a tick hook may see (none when they run elsewhere)."""
        ...

    @property
    def accepts_changes(self) -> bool:
        """Whether a tick hook may change the model and world (it needs the agents here)."""
        ...

    def commands(
        self, k: int, t: float, model: SimModel, world: WorldState, geo: StepGeometry,
        detections: Sequence[Detections],
    ) -> TickCommands:  # fmt: skip
        """The commands of tick ``k`` (time ``t``) for the world as sensed."""
        ...

    def after_step(self, k: int) -> None:
        """Called once the world has stepped past tick ``k`` (e.g. pace to the wall clock)."""
        ...

    def totals(self) -> SourceTotals:
        """Laps, replans and final plans, asked once after the last tick."""
        ...


_A = TypeVar("_A", bound=npt.NDArray[Any])


def _frozen(a: _A) -> _A:
    a.setflags(write=False)
    return a


def _detections(model: SimModel, world: WorldState, geo: StepGeometry) -> list[Detections]:
    rdata = (model.robot_names, world.robot_xy(), world.robot_velocity(), model.robot_radii)
    pdata = (model.person_names, world.person_xy(), world.person_velocity(), model.person_radii)
    sensing = np.array([r.sensing_radius_m for r in model.robots], dtype=np.float64)
    return detections_for_all(sensing, geo.robot_dist, geo.person_dist, rdata, pdata)


def run_ticks(
    model: SimModel,
    world: WorldState,
    source: CommandSource,
    *,
    steps: int,
    rng: np.random.Generator,
    person_rngs: Sequence[np.random.Generator],
    plans: Sequence[Plan],
    seed: int,
    strategy_names: Sequence[str],
    initial_events: Sequence[TimedEvent] = (),
    before_tick: TickHook | None = None,
    on_tick: Callable[[float], None] | None = None,
) -> RunResult:
    """Run ticks 0..``steps`` from ``world`` (module docstring); the world steps ``steps`` times."""
    n, p = len(model.robots), len(model.people)
    obstacles = obstacle_field(model.workspace)
    metrics = MetricsAccumulator(model, world)
    times = np.arange(steps + 1, dtype=np.float64) * model.dt_s
    robots_tr = np.zeros((steps + 1, n, 5))
    human_tr = np.zeros((steps + 1, n), dtype=bool)
    people_tr = np.zeros((steps + 1, p, 2))
    events: list[TimedEvent] = list(initial_events)
    notes: list[TimedEvent] = []
    for k in range(steps + 1):
        t = float(times[k])
        if before_tick is not None:
            state = TickState(t, k, k == steps, model, world, source.agents, events)
            changed = before_tick(state)
            if changed is not None and source.accepts_changes:
                model, world = changed
                obstacles = obstacle_field(model.workspace)
                metrics.retask(model)
        rxy, pxy = world.robot_xy(), world.person_xy()
        geo = step_geometry(rxy, model.robot_radii, pxy, model.person_radii, obstacles)
        events += metrics.observe(t, geo, world)
        robots_tr[k, :, 0:2] = rxy
        robots_tr[k, :, 2] = [r.pose.theta_rad for r in world.robots]
        if p:
            people_tr[k] = pxy
        if k == steps:
            break
        out = source.commands(k, t, model, world, geo, _detections(model, world, geo))
        human_tr[k] = out.human_driven
        events += out.events
        notes += out.notes
        world, outcome = step_world(world, out.commands, model, rng, person_rngs)
        robots_tr[k, :, 3] = [r.command.v_mps for r in world.robots]  # as applied (saturated)
        robots_tr[k, :, 4] = [r.command.w_radps for r in world.robots]
        events += metrics.after_step(world, outcome)
        source.after_step(k)
        if on_tick is not None:
            on_tick(float(times[k + 1]))
    totals = source.totals()
    events = notes + events + list(totals.events)
    events.sort(key=lambda e: e.time_s)  # stable: same-time events keep their order
    stats = metrics.finish(list(totals.laps), list(totals.replans), events)
    trace = Trace(_frozen(times), _frozen(robots_tr), _frozen(human_tr), _frozen(people_tr))
    return RunResult(
        model=model,
        plans=tuple(plans),
        final_plans=totals.final_plans,
        stats=stats,
        events=tuple(events),
        collisions=metrics.collisions,
        trace=trace,
        duration_s=steps * model.dt_s,
        seed=seed,
        strategies=tuple(strategy_names) or ("?",) * n,
        final_world=world,
        collision_totals=metrics.totals(),
    )
