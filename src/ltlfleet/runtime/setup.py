"""From a :class:`~ltlfleet.world.scenario.Scenario` to a running team.

:func:`prepare` compiles every robot's task (parse, translate, product), plans it,
builds the simulator model, the people's walkers, the agents' contexts, their
strategies (wrapped by the mixed-initiative controller for robots a human may
drive) and the human input sources. :func:`run_scenario` then runs it in-process.

Seeds: the run's seed (the scenario's ``seed:`` unless overridden) seeds the world;
person ``k`` draws from its own generator, seeded by its ``seed:`` if given, else by
``(seed, k)``, so adding a person does not change how the others walk.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ltlfleet.control.shield.filter import required_sensing_radius_m
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.errors import ScenarioError
from ltlfleet.geometry import Box, Point, Pose, Shape
from ltlfleet.humans.walkers import (
    GoalSeeking,
    PersonModel,
    RandomWalk,
    ScriptedWalk,
    SocialForce,
    WalkerSpec,
)
from ltlfleet.planning import Plan, Task, compile_robot_tasks, optimal_plan
from ltlfleet.runtime.agent import TimedEvent
from ltlfleet.runtime.runner import RunResult, run
from ltlfleet.runtime.strategies import (
    AgentContext,
    HumanInputSource,
    Strategy,
    load_human_source,
    load_strategy,
    load_wrapper,
)
from ltlfleet.runtime.tick_hook import TickHook
from ltlfleet.sim.world import RobotModel, SimModel
from ltlfleet.transport.bus import Bus
from ltlfleet.world import Workspace
from ltlfleet.world.scenario import Scenario
from ltlfleet.world.scenario_models import (
    PersonSpec,
    RandomWalkMotion,
    ScriptedMotion,
    SocialForceMotion,
)

__all__ = [
    "Prepared",
    "RobotParts",
    "person_model",
    "person_seeds",
    "prepare",
    "robot_parts",
    "run_scenario",
    "social_walker",
]


@dataclass(frozen=True, slots=True, eq=False)
class Prepared:
    """Everything a run needs, built once from a scenario."""

    scenario: Scenario
    model: SimModel
    contexts: tuple[AgentContext, ...]
    plans: tuple[Plan, ...]
    strategies: tuple[Strategy[Any], ...]
    strategy_names: tuple[str, ...]
    human_sources: dict[int, HumanInputSource]
    person_seeds: tuple[int | None, ...]
    notes: tuple[TimedEvent, ...]


def _static_shapes(ws: Workspace) -> tuple[Shape, ...]:
    return tuple(ws.obstacles) + tuple(ws.regions[i].shape for i in sorted(ws.blocked))


def person_model(spec: PersonSpec, ws: Workspace) -> PersonModel:
    """The walker of a scenario's person entry."""
    m = spec.motion
    motion: WalkerSpec
    if isinstance(m, ScriptedMotion):
        motion = ScriptedWalk(
            tuple(Point(x, y) for x, y in m.waypoints), (m.speed_mps,), m.loop, m.start_s
        )
    elif isinstance(m, RandomWalkMotion):
        area = Box(*m.area) if m.area is not None else ws.bounds
        motion = RandomWalk(
            Point(*m.start), area, _static_shapes(ws), m.speed_mps, m.turn_rate_radps
        )
    elif isinstance(m, SocialForceMotion):
        motion = social_walker(m, ws)
    else:
        motion = GoalSeeking(
            Point(*m.start),
            ws.bounds,
            tuple(Point(x, y) for x, y in m.goals),
            _static_shapes(ws),
            m.speed_mps,
            pause_s=0.0,
            loop=m.loop,
            start_s=m.start_s,
        )
    return PersonModel(spec.name, spec.radius_m, motion)


def person_seeds(sc: Scenario) -> tuple[int | None, ...]:
    """Each person's own ``seed:`` (random and social walkers), None where derived."""
    return tuple(
        p.motion.seed if isinstance(p.motion, RandomWalkMotion | SocialForceMotion) else None
        for p in sc.people
    )


def social_walker(m: SocialForceMotion, ws: Workspace) -> SocialForce:
    """The social-force walker of a ``kind: social`` entry (obstacles and blocked regions
    are its walls, with the workspace boundary)."""
    return SocialForce(
        Point(*m.start), ws.bounds, tuple(Point(x, y) for x, y in m.goals), _static_shapes(ws),
        speed_mps=m.speed_mps, speed_max_mps=m.speed_max_mps,
        relaxation_s=m.relaxation_time_s,
        people_strength_mps2=m.people_strength_mps2, people_range_m=m.people_range_m,
        robot_strength_mps2=m.robot_strength_mps2, robot_range_m=m.robot_range_m,
        wall_strength_mps2=m.wall_strength_mps2, wall_range_m=m.wall_range_m,
        anisotropy=m.anisotropy, noise_mps2=m.noise_mps2, patience_s=m.patience_s,
        pause_s=m.pause_s, loop=m.loop, start_s=m.start_s,
    )  # fmt: skip


@dataclass(frozen=True, slots=True, eq=False)
class RobotParts:
    """One robot's context, strategy (wrapped by the MIC when a human may drive it), first
    plan, start pose and human input source; ``notes`` say why a human source is missing."""

    ctx: AgentContext
    strategy: Strategy[Any]
    label: str
    plan: Plan
    start: Pose
    human: HumanInputSource | None
    notes: tuple[str, ...]


def robot_parts(
    sc: Scenario,
    i: int,
    task: Task,
    *,
    strategy: str | None = None,
    scenario_dir: Path = Path("."),
    seed: int | None = None,
) -> RobotParts:
    """Everything robot ``i`` of ``sc`` needs to run, given its compiled task.

    The one place a robot's agent is wired up, in-process (:func:`prepare`) and in an
    agent process (:func:`~ltlfleet.runtime.agent_process.prepare_agent`) alike.
    """
    spec = sc.robots[i]
    ws = sc.workspace_model()
    humans = tuple(h for h in sc.human_inputs if h.robot == spec.name)
    bounds = UnicycleParams(spec.v_max_mps, spec.w_max_radps, spec.a_max_mps2)
    ctx = AgentContext(
        spec.name, i, bounds, spec.footprint_radius_m, spec.sensing_radius_m, task, ws,
        sc.transition_system(), tuple(r.centre for r in ws.regions), sc.dt_s, sc.gamma,
        sc.nominal, sc.mpc, sc.local_comm, sc.mic, humans, sc.seed if seed is None else seed,
        sc.shield, cbf=sc.cbf, orca=sc.orca,
    )  # fmt: skip
    plan = optimal_plan(task, sc.start_region(i), gamma=sc.gamma, robot=spec.name)
    name = strategy or sc.strategy
    strat: Strategy[Any] = load_strategy(name)(ctx)
    label, source, notes = name, None, tuple[str, ...]()
    if humans:
        try:
            strat = load_wrapper("mic")(strat, ctx)
            label = f"{name}+mic"
            source = load_human_source(humans[0].source)(humans[0], ctx, scenario_dir)
        except ScenarioError as exc:
            notes = (str(exc),)
    start = Pose(spec.start.x_m, spec.start.y_m, spec.start.theta_rad)
    return RobotParts(ctx, strat, label, plan, start, source, notes)


def shield_notes(sc: Scenario, robots: Sequence[RobotModel]) -> list[TimedEvent]:
    """A ``shield`` note for each robot whose sensing radius is below what the shield's
    guarantee assumes against the largest robot or person of the scenario.

    Made from the robot models alone, so the in-process runner and the simulator server
    of a distributed run (which has no agent contexts) note the same."""
    if not sc.shield.enabled:
        return []
    other = max([r.footprint_radius_m for r in sc.robots] + [p.radius_m for p in sc.people])
    out = []
    for rm in robots:
        need = required_sensing_radius_m(rm.bounds, sc.shield, radius_m=rm.footprint_radius_m,
                                         other_radius_m=other, dt_s=sc.dt_s)  # fmt: skip
        if rm.sensing_radius_m < need:
            out.append(TimedEvent(0.0, rm.name, "shield", (
                f"assumption: sensing radius {rm.sensing_radius_m:g} m is below the "
                f"{need:.2f} m the guarantee needs (docs/shield.md)")))  # fmt: skip
    return out


def prepare(
    sc: Scenario,
    *,
    strategy: str | None = None,
    scenario_dir: Path = Path("."),
    seed: int | None = None,
) -> Prepared:
    """Compile, plan and wire up a scenario (``strategy`` and ``seed`` override the scenario's)."""
    ws = sc.workspace_model()
    tasks = compile_robot_tasks(sc)
    robots, contexts, plans, strategies, names = [], [], [], [], []
    sources: dict[int, HumanInputSource] = {}
    notes: list[TimedEvent] = []
    for i, (spec, task) in enumerate(zip(sc.robots, tasks, strict=True)):
        part = robot_parts(sc, i, task, strategy=strategy, scenario_dir=scenario_dir, seed=seed)
        if part.human is not None:
            sources[i] = part.human
        notes += [TimedEvent(0.0, spec.name, "human_input_unavailable", n) for n in part.notes]
        ctx = part.ctx
        robots.append(RobotModel(spec.name, part.start, ctx.bounds, ctx.footprint_radius_m,
                                 ctx.sensing_radius_m, task))  # fmt: skip
        contexts.append(ctx)
        plans.append(part.plan)
        strategies.append(part.strategy)
        names.append(part.label)
    people = tuple(person_model(p, ws) for p in sc.people)
    model = SimModel(ws, tuple(robots), people, sc.dt_s)
    notes += shield_notes(sc, robots)
    return Prepared(
        sc, model, tuple(contexts), tuple(plans), tuple(strategies), tuple(names), sources,
        person_seeds(sc), tuple(notes),
    )  # fmt: skip


def run_scenario(
    sc: Scenario,
    *,
    duration_s: float | None = None,
    seed: int | None = None,
    strategy: str | None = None,
    scenario_dir: Path = Path("."),
    bus: Bus | None = None,
    on_tick: Callable[[float], None] | None = None,
    prepared: Prepared | None = None,
    before_tick: TickHook | None = None,
) -> RunResult:
    """Run a scenario in-process; overrides default to the scenario's values."""
    prep = prepared or prepare(sc, strategy=strategy, scenario_dir=scenario_dir, seed=seed)
    the_seed = sc.seed if seed is None else seed
    rngs = [
        np.random.default_rng(s if s is not None else [the_seed, k])
        for k, s in enumerate(prep.person_seeds)
    ]
    return run(
        prep.model,
        prep.contexts,
        prep.plans,
        prep.strategies,
        duration_s=sc.duration_s if duration_s is None else duration_s,
        seed=the_seed,
        strategy_names=prep.strategy_names,
        human_sources=prep.human_sources,
        person_rngs=rngs,
        bus=bus,
        on_tick=on_tick,
        initial_events=prep.notes,
        before_tick=before_tick,
    )
