"""The simulated world: robots and people, stepped at a fixed time step.

:class:`SimModel` is what does not change during a run (workspace, robot and person
models, time step); :class:`WorldState` is the state at one tick. :func:`step_world`
applies one command per robot (saturated to its input set, its speed change bounded
by ``a_max_mps2`` when the robot has one, integrated exactly),
walks the people (a social-force walker sees the other people and the robots as
they were at the start of the step), and tracks each robot's region and Büchi set
from the regions it actually enters -- the ground truth the report is computed from.

Everything is pure and deterministic: randomness (random walkers) comes from the
``numpy.random.Generator`` passed in, people are stepped in a fixed order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import (
    Command,
    MotionModel,
    UnicycleParams,
    limit_acceleration,
    saturate,
    step_unicycle,
)
from ltlfleet.geometry import MovingDisc, Pose
from ltlfleet.humans.walkers import (
    PersonModel,
    PersonState,
    SocialForce,
    Surroundings,
    initial_person_state,
    step_person,
)
from ltlfleet.planning import Task
from ltlfleet.world import Workspace

__all__ = [
    "RobotModel",
    "RobotState",
    "SimModel",
    "StepOutcome",
    "WorldState",
    "initial_world",
    "step_world",
]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, slots=True, eq=False)
class RobotModel:
    """A robot's fixed data: name, start, input bounds, radii and compiled task."""

    name: str
    start: Pose
    bounds: UnicycleParams
    footprint_radius_m: float
    sensing_radius_m: float
    task: Task


@dataclass(frozen=True, slots=True, eq=False)
class SimModel:
    """Workspace, robots and people of a run, and the time step."""

    workspace: Workspace
    robots: tuple[RobotModel, ...]
    people: tuple[PersonModel, ...]
    dt_s: float
    motion: MotionModel = step_unicycle
    robot_radii: FloatArray = field(init=False, repr=False)
    person_radii: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not self.dt_s > 0:
            raise ValueError("dt_s must be positive")
        names = [r.name for r in self.robots]
        if len(set(names)) != len(names):
            raise ValueError("robot names must be unique")
        rr = np.array([r.footprint_radius_m for r in self.robots], dtype=np.float64)
        pr = np.array([p.radius_m for p in self.people], dtype=np.float64)
        rr.setflags(write=False)
        pr.setflags(write=False)
        object.__setattr__(self, "robot_radii", rr)
        object.__setattr__(self, "person_radii", pr)

    @property
    def robot_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.robots)

    @property
    def person_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.people)


@dataclass(frozen=True, slots=True)
class RobotState:
    """A robot at one tick: pose, the command it is executing, region and Büchi set."""

    pose: Pose
    command: Command
    region: int | None
    buchi: frozenset[int]


@dataclass(frozen=True, slots=True)
class WorldState:
    """Everything that moves, at ``time_s`` (tick ``step``)."""

    time_s: float
    step: int
    robots: tuple[RobotState, ...]
    people: tuple[PersonState, ...]

    def robot_xy(self) -> FloatArray:
        """Robot positions, shape (N, 2)."""
        if not self.robots:
            return np.zeros((0, 2))
        return np.array([(r.pose.x_m, r.pose.y_m) for r in self.robots], dtype=np.float64)

    def robot_velocity(self) -> FloatArray:
        """Robot planar velocities from their current commands, shape (N, 2)."""
        if not self.robots:
            return np.zeros((0, 2))
        th = np.array([r.pose.theta_rad for r in self.robots])
        v = np.array([r.command.v_mps for r in self.robots])
        return np.stack([v * np.cos(th), v * np.sin(th)], axis=1)

    def person_xy(self) -> FloatArray:
        if not self.people:
            return np.zeros((0, 2))
        return np.array([(p.position.x_m, p.position.y_m) for p in self.people], dtype=np.float64)

    def person_velocity(self) -> FloatArray:
        if not self.people:
            return np.zeros((0, 2))
        return np.array([(p.vx_mps, p.vy_mps) for p in self.people], dtype=np.float64)


@dataclass(frozen=True, slots=True)
class StepOutcome:
    """What happened in one step, for events and metrics: region entries and trap entries."""

    entered: tuple[tuple[int, int], ...] = ()  # (robot index, region entered)
    trap_entries: tuple[tuple[int, int], ...] = ()  # (robot index, region)


def _lost(task: Task, region: int, buchi: frozenset[int]) -> bool:
    """Whether no accepting run remains from (region, buchi): V_P is infinite."""
    return task.potential(region, buchi) == float("inf")


def initial_world(model: SimModel, rng: np.random.Generator) -> WorldState:
    """Robots at their start poses with their initial Büchi sets; people at their starts."""
    robots = []
    for r in model.robots:
        region = model.workspace.region_index_at(r.start.point)
        buchi = r.task.initial_buchi(region) if region is not None else r.task.nba.initial
        robots.append(RobotState(r.start, Command(), region, buchi))
    people = tuple(initial_person_state(p, rng) for p in model.people)
    return WorldState(0.0, 0, tuple(robots), people)


def _surroundings(world: WorldState, model: SimModel) -> tuple[Surroundings | None, ...]:
    """What each person sees at the start of the step: None for blind walkers, else every
    other person and every robot as a moving disc (synchronous update, fixed order)."""
    if not any(isinstance(p.motion, SocialForce) for p in model.people):
        return (None,) * len(model.people)
    robots = tuple(
        MovingDisc(r.pose.x_m, r.pose.y_m, rm.footprint_radius_m, float(v[0]), float(v[1]))
        for r, rm, v in zip(world.robots, model.robots, world.robot_velocity(), strict=True)
    )
    people = tuple(
        MovingDisc(p.position.x_m, p.position.y_m, pm.radius_m, p.vx_mps, p.vy_mps)
        for p, pm in zip(world.people, model.people, strict=True)
    )
    return tuple(
        Surroundings(people[:k] + people[k + 1 :], robots)
        if isinstance(pm.motion, SocialForce) else None
        for k, pm in enumerate(model.people)
    )  # fmt: skip


def step_world(
    world: WorldState,
    commands: Sequence[Command],
    model: SimModel,
    rng: np.random.Generator,
    person_rngs: Sequence[np.random.Generator] | None = None,
) -> tuple[WorldState, StepOutcome]:
    """Advance the world by ``model.dt_s`` under one command per robot.

    Person ``k`` draws from ``person_rngs[k]`` when given (so that one walker's draws do
    not shift another's), else everyone shares ``rng``.
    """
    if len(commands) != len(model.robots):
        raise ValueError("one command per robot")
    dt = model.dt_s
    ws = model.workspace
    robots: list[RobotState] = []
    entered: list[tuple[int, int]] = []
    traps: list[tuple[int, int]] = []
    for i, (state, cmd, rm) in enumerate(zip(world.robots, commands, model.robots, strict=True)):
        u = limit_acceleration(state.command, saturate(cmd, rm.bounds), rm.bounds, dt)
        pose = model.motion(state.pose, u, dt_s=dt, params=rm.bounds)
        region = ws.region_index_at(pose.point)
        buchi = state.buchi
        if region is not None and region != state.region:
            entered.append((i, region))
            buchi = rm.task.advance(buchi, region)
            if region not in ws.blocked and _lost(rm.task, region, buchi) and not (
                state.region is not None and _lost(rm.task, state.region, state.buchi)
            ):
                traps.append((i, region))
        elif region is None:
            region = state.region  # off the map: keep the last region (reported as a collision)
        robots.append(RobotState(pose, u, region, buchi))
    seen = _surroundings(world, model)
    people = tuple(
        step_person(p, pm, dt, rng if person_rngs is None else person_rngs[k], seen[k])
        for k, (p, pm) in enumerate(zip(world.people, model.people, strict=True))
    )
    nxt = WorldState((world.step + 1) * dt, world.step + 1, tuple(robots), people)
    return nxt, StepOutcome(tuple(entered), tuple(traps))
