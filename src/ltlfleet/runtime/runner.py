"""The in-process runner: every agent and the simulated world in one loop.

One tick at time t_k:

1. distances, contacts and sensing for all robots at once (:mod:`ltlfleet.sim.collisions`);
   minimum distances, input maxima and collision onsets go into the metrics;
2. every agent drains its inbox, then every agent steps on its own detections (and
   the human command, if a human input source drives it);
3. the world advances by dt under the commands (:func:`ltlfleet.sim.world.step_world`),
   which tracks regions and Büchi sets and reports trap entries.

Deterministic: agents, people and bus deliveries are processed in a fixed order, and
all randomness comes from generators seeded from the run's seed, so the same inputs
give the same :class:`RunResult` (and report) byte for byte.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point
from ltlfleet.planning import Plan
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.metrics import CollisionTotals, MetricsAccumulator, RobotStats
from ltlfleet.runtime.strategies import AgentContext, HumanInputSource, HumanView, Strategy
from ltlfleet.runtime.tick_hook import TickHook, TickState
from ltlfleet.sim.collisions import obstacle_field, step_geometry
from ltlfleet.sim.sensing import detections_for_all
from ltlfleet.sim.world import SimModel, WorldState, initial_world, step_world
from ltlfleet.transport.bus import Bus, InProcessBus

__all__ = ["RunResult", "Trace", "run"]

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


_A = TypeVar("_A", bound=npt.NDArray[Any])


def _frozen(a: _A) -> _A:
    a.setflags(write=False)
    return a


def run(
    model: SimModel,
    contexts: Sequence[AgentContext],
    plans: Sequence[Plan],
    strategies: Sequence[Strategy[object]],
    *,
    duration_s: float,
    seed: int,
    strategy_names: Sequence[str] = (),
    human_sources: Mapping[int, HumanInputSource] | None = None,
    person_rngs: Sequence[np.random.Generator] | None = None,
    bus: Bus | None = None,
    on_tick: Callable[[float], None] | None = None,
    initial_events: Sequence[TimedEvent] = (),
    before_tick: TickHook | None = None,
) -> RunResult:
    """Simulate ``duration_s`` seconds; ``strategies[i]`` drives robot ``i``.

    ``before_tick`` (:mod:`ltlfleet.runtime.tick_hook`) is called at the start of every
    tick, the final one included; it may pace the run and change the model and world.
    """
    n = len(model.robots)
    if not (len(contexts) == len(plans) == len(strategies) == n):
        raise ValueError("one context, plan and strategy per robot")
    rng = np.random.default_rng(seed)
    if person_rngs is None:
        person_rngs = [np.random.default_rng([seed, k]) for k in range(len(model.people))]
    own_bus = bus is None
    the_bus: Bus = InProcessBus() if bus is None else bus
    sources = dict(human_sources or {})
    agents = [
        Agent(ctx, strat, the_bus, plan, rm.start)
        for ctx, strat, plan, rm in zip(contexts, strategies, plans, model.robots, strict=True)
    ]
    world = initial_world(model, rng)
    steps = max(0, round(duration_s / model.dt_s))
    obstacles = obstacle_field(model.workspace)
    metrics = MetricsAccumulator(model, world)
    p = len(model.people)
    times = np.arange(steps + 1, dtype=np.float64) * model.dt_s
    robots_tr = np.zeros((steps + 1, n, 5))
    human_tr = np.zeros((steps + 1, n), dtype=bool)
    people_tr = np.zeros((steps + 1, p, 2))
    events: list[TimedEvent] = list(initial_events)
    names = model.robot_names
    pnames = model.person_names
    sensing = np.array([r.sensing_radius_m for r in model.robots], dtype=np.float64)
    for k in range(steps + 1):
        t = float(times[k])
        if before_tick is not None:
            changed = before_tick(TickState(t, k, k == steps, model, world, agents, events))
            if changed is not None:
                model, world = changed
                obstacles = obstacle_field(model.workspace)
                metrics.retask(model)
        rxy = world.robot_xy()
        pxy = world.person_xy()
        geo = step_geometry(rxy, model.robot_radii, pxy, model.person_radii, obstacles)
        events += metrics.observe(t, geo, world)
        robots_tr[k, :, 0:2] = rxy
        robots_tr[k, :, 2] = [r.pose.theta_rad for r in world.robots]
        if p:
            people_tr[k] = pxy
        if k == steps:
            break
        rdata = (names, rxy, world.robot_velocity(), model.robot_radii)
        pdata = (pnames, pxy, world.person_velocity(), model.person_radii)
        for agent in agents:
            agent.receive()
        dets = detections_for_all(sensing, geo.robot_dist, geo.person_dist, rdata, pdata)
        commands: list[Command] = []
        for i, agent in enumerate(agents):
            det = dets[i]
            pose = world.robots[i].pose
            human = None
            src = sources.get(i)
            if src is not None:
                view = HumanView(
                    t,
                    pose,
                    tuple(Point(float(x), float(y)) for x, y in pxy),
                    tuple(Point(float(x), float(y)) for j, (x, y) in enumerate(rxy) if j != i),
                    agent.ctx.task.trap_regions(agent.buchi),
                )
                human = src.poll(view)
            out = agent.step(t, pose, det, human)
            commands.append(out.command)
            if out.human_driven:
                human_tr[k, i] = True
            if out.events:
                events += out.events
        world, outcome = step_world(world, commands, model, rng, person_rngs)
        robots_tr[k, :, 3] = [r.command.v_mps for r in world.robots]  # as applied (saturated)
        robots_tr[k, :, 4] = [r.command.w_radps for r in world.robots]
        events += metrics.after_step(world, outcome)
        if on_tick is not None:
            on_tick(float(times[k + 1]))
    if own_bus:
        the_bus.close()
    events.sort(key=lambda e: e.time_s)  # stable: same-time events keep their order
    stats = metrics.finish([a.laps for a in agents], [a.replans for a in agents], events)
    trace = Trace(_frozen(times), _frozen(robots_tr), _frozen(human_tr), _frozen(people_tr))
    return RunResult(
        model=model,
        plans=tuple(plans),
        final_plans=tuple(a.plan for a in agents),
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
