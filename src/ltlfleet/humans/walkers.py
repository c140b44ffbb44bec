"""People as moving obstacles: discs that walk, blindly or by social forces.

Four motion models, each a frozen spec; :func:`step_person` advances a
:class:`PersonState` by one time step, purely (randomness comes in as a numpy
``Generator``, what the person sees as a :class:`~ltlfleet.humans.social.Surroundings`):

* :class:`ScriptedWalk` -- through ``waypoints`` at the given speed per leg, then stop
  at the last one or start over (``loop``); optionally waiting until ``start_s``.
* :class:`RandomWalk` -- constant speed, heading diffusing with ``turn_std_radps``
  (standard deviation of the heading change per square-root second). A step that
  would leave the workspace (shrunk by the person's radius) or touch a static
  obstacle is not taken; the walker turns around by a random angle instead. So the
  walker always stays inside the bounds and outside the obstacles.
* :class:`GoalSeeking` -- straight to each goal in turn at ``speed_mps``, pausing
  ``pause_s`` at each; with no goals given it draws goals uniformly in the free
  workspace (segments that would cross an obstacle are redrawn).
* :class:`~ltlfleet.humans.social.SocialForce` -- Helbing & Molnár's social forces
  toward each goal (given, or drawn like GoalSeeking's), away from the other people,
  the robots and the walls. A step that would leave the workspace (shrunk by the
  radius) or touch a static obstacle is projected: it slides along x or y alone if
  that is free, else the person stands; so it too stays inside and outside.

The first three are blind: they ignore ``seen``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ltlfleet.geometry import Box, Point, Shape, distance_point_shape, distance_segment_shape
from ltlfleet.humans.social import SocialForce, Surroundings, social_velocity

__all__ = [
    "GoalSeeking",
    "PersonModel",
    "PersonState",
    "RandomWalk",
    "ScriptedWalk",
    "SocialForce",
    "Surroundings",
    "WalkerSpec",
    "initial_person_state",
    "step_person",
]


@dataclass(frozen=True, slots=True)
class ScriptedWalk:
    """Waypoints walked in order; ``speeds_mps`` per leg (one value for all legs)."""

    waypoints: tuple[Point, ...]
    speeds_mps: tuple[float, ...] = (0.5,)
    loop: bool = False
    start_s: float = 0.0

    def __post_init__(self) -> None:
        if not self.waypoints:
            raise ValueError("a scripted walk needs at least one waypoint")
        if not self.speeds_mps or any(s <= 0 for s in self.speeds_mps):
            raise ValueError("walking speeds must be positive")

    def speed(self, leg: int) -> float:
        return self.speeds_mps[min(leg, len(self.speeds_mps) - 1)]


@dataclass(frozen=True, slots=True)
class RandomWalk:
    """A seeded random walk from ``start`` inside ``bounds``, outside ``obstacles``."""

    start: Point
    bounds: Box
    obstacles: tuple[Shape, ...] = ()
    speed_mps: float = 0.5
    turn_std_radps: float = 1.0


@dataclass(frozen=True, slots=True)
class GoalSeeking:
    """Straight lines to goals (given, or drawn in the free workspace when empty)."""

    start: Point
    bounds: Box
    goals: tuple[Point, ...] = ()
    obstacles: tuple[Shape, ...] = ()
    speed_mps: float = 0.5
    pause_s: float = 1.0
    loop: bool = True
    start_s: float = 0.0


WalkerSpec = ScriptedWalk | RandomWalk | GoalSeeking | SocialForce


@dataclass(frozen=True, slots=True)
class PersonModel:
    """A person: name, footprint radius and how they walk."""

    name: str
    radius_m: float
    motion: WalkerSpec


@dataclass(frozen=True, slots=True)
class PersonState:
    """Where a person is and how fast they go; ``leg``/``goal`` index the next target
    (taken at ``goal_since_s``, for a social walker's patience)."""

    position: Point
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    heading_rad: float = 0.0
    leg: int = 0
    goal: Point | None = None
    wait_s: float = 0.0
    time_s: float = 0.0
    done: bool = False
    goal_since_s: float = 0.0


def initial_person_state(model: PersonModel, rng: np.random.Generator) -> PersonState:
    """The state at time 0 (a random walker draws its initial heading)."""
    motion = model.motion
    if isinstance(motion, ScriptedWalk):
        return PersonState(motion.waypoints[0], leg=1)
    if isinstance(motion, RandomWalk):
        return PersonState(motion.start, heading_rad=float(rng.uniform(-math.pi, math.pi)))
    return PersonState(motion.start, leg=0)


def _walk_towards(
    state: PersonState, goal: Point, speed: float, dt_s: float
) -> tuple[PersonState, bool]:
    """Move at most speed*dt towards goal; True when the goal is reached this step."""
    dx, dy = goal.x_m - state.position.x_m, goal.y_m - state.position.y_m
    dist = math.hypot(dx, dy)
    step = speed * dt_s
    if dist <= step:
        v = dist / dt_s
        ux, uy = (dx / dist, dy / dist) if dist > 0 else (0.0, 0.0)
        return replace(state, position=goal, vx_mps=v * ux, vy_mps=v * uy), True
    ux, uy = dx / dist, dy / dist
    pos = Point(state.position.x_m + step * ux, state.position.y_m + step * uy)
    return replace(
        state, position=pos, vx_mps=speed * ux, vy_mps=speed * uy, heading_rad=math.atan2(uy, ux)
    ), False


def _stand(state: PersonState) -> PersonState:
    return replace(state, vx_mps=0.0, vy_mps=0.0)


def _step_scripted(state: PersonState, spec: ScriptedWalk, dt_s: float) -> PersonState:
    if state.done or state.time_s < spec.start_s or len(spec.waypoints) == 1:
        return _stand(state)
    n = len(spec.waypoints)
    goal = spec.waypoints[state.leg % n]
    moved, reached = _walk_towards(state, goal, spec.speed(state.leg - 1), dt_s)
    if not reached:
        return moved
    nxt = state.leg + 1
    if nxt >= n and not spec.loop:
        return replace(moved, leg=nxt, done=True)
    return replace(moved, leg=nxt % n if spec.loop else nxt)


def _free(p: Point, radius: float, bounds: Box, obstacles: tuple[Shape, ...]) -> bool:
    if not (
        bounds.xmin_m + radius <= p.x_m <= bounds.xmax_m - radius
        and bounds.ymin_m + radius <= p.y_m <= bounds.ymax_m - radius
    ):
        return False
    return all(distance_point_shape(p, o) > radius for o in obstacles)


def _step_random(
    state: PersonState, spec: RandomWalk, radius: float, dt_s: float, rng: np.random.Generator
) -> PersonState:
    heading = state.heading_rad + float(rng.normal(0.0, spec.turn_std_radps * math.sqrt(dt_s)))
    ux, uy = math.cos(heading), math.sin(heading)
    step = spec.speed_mps * dt_s
    pos = Point(state.position.x_m + step * ux, state.position.y_m + step * uy)
    if _free(pos, radius, spec.bounds, spec.obstacles):
        return replace(
            state, position=pos, vx_mps=spec.speed_mps * ux, vy_mps=spec.speed_mps * uy,
            heading_rad=math.remainder(heading, 2 * math.pi),
        )
    turn = math.pi + float(rng.uniform(-math.pi / 2, math.pi / 2))
    return replace(_stand(state), heading_rad=math.remainder(heading + turn, 2 * math.pi))


def _draw_goal(
    state: PersonState, spec: GoalSeeking | SocialForce, radius: float, rng: np.random.Generator
) -> Point | None:
    b = spec.bounds
    for _ in range(50):
        p = Point(
            float(rng.uniform(b.xmin_m + radius, b.xmax_m - radius)),
            float(rng.uniform(b.ymin_m + radius, b.ymax_m - radius)),
        )
        if all(distance_segment_shape(state.position, p, o) > radius for o in spec.obstacles):
            return p
    return None


def _step_goal(
    state: PersonState, spec: GoalSeeking, radius: float, dt_s: float, rng: np.random.Generator
) -> PersonState:
    if state.done or state.time_s < spec.start_s:
        return _stand(state)
    if state.wait_s > 0.0:
        return replace(_stand(state), wait_s=max(0.0, state.wait_s - dt_s))
    goal = state.goal
    if goal is None:
        if spec.goals:
            if state.leg >= len(spec.goals) and not spec.loop:
                return replace(_stand(state), done=True)
            goal = spec.goals[state.leg % len(spec.goals)]
        else:
            goal = _draw_goal(state, spec, radius, rng)
            if goal is None:
                return _stand(state)
    moved, reached = _walk_towards(state, goal, spec.speed_mps, dt_s)
    if reached:
        return replace(moved, goal=None, leg=state.leg + 1, wait_s=spec.pause_s)
    return replace(moved, goal=goal)


def _social_goal(
    state: PersonState, spec: SocialForce, radius: float, rng: np.random.Generator
) -> PersonState:
    """The state with its next goal taken (or ``done``); the goal stays None when no
    free goal could be drawn (the person stands and tries again next step)."""
    if spec.goals:
        if state.leg >= len(spec.goals) and not spec.loop:
            return replace(_stand(state), done=True)
        goal: Point | None = spec.goals[state.leg % len(spec.goals)]
    else:
        goal = _draw_goal(state, spec, radius, rng)
    return replace(state, goal=goal, goal_since_s=state.time_s)


def _projected(state: PersonState, v: tuple[float, float], radius: float, dt_s: float,
               spec: SocialForce) -> PersonState:  # fmt: skip
    """Move at ``v`` if that ends free, else slide along x or y alone, else stand."""
    p = state.position
    for vx, vy in (v, (v[0], 0.0), (0.0, v[1])):
        q = Point(p.x_m + vx * dt_s, p.y_m + vy * dt_s)
        if (vx or vy) and _free(q, radius, spec.bounds, spec.obstacles):
            heading = math.atan2(vy, vx)
            return replace(state, position=q, vx_mps=vx, vy_mps=vy, heading_rad=heading)
    return _stand(state)


def _step_social(
    state: PersonState, spec: SocialForce, radius: float, dt_s: float,
    rng: np.random.Generator, seen: Surroundings,
) -> PersonState:  # fmt: skip
    if state.done or state.time_s < spec.start_s:
        return _stand(state)
    if state.wait_s > 0.0:
        return replace(_stand(state), wait_s=max(0.0, state.wait_s - dt_s))
    if state.goal is None:
        state = _social_goal(state, spec, radius, rng)
        if state.done or state.goal is None:
            return _stand(state)
    goal = state.goal
    assert goal is not None
    if state.position.distance_to(goal) <= spec.goal_tolerance_m:
        return replace(_stand(state), goal=None, leg=state.leg + 1, wait_s=spec.pause_s)
    if state.time_s - state.goal_since_s > spec.patience_s:
        return replace(state, goal=None, leg=state.leg + 1)
    v = social_velocity(state.position, (state.vx_mps, state.vy_mps), goal, radius, spec,
                        seen, dt_s, rng)  # fmt: skip
    return _projected(state, v, radius, dt_s, spec)


def step_person(
    state: PersonState,
    model: PersonModel,
    dt_s: float,
    rng: np.random.Generator,
    seen: Surroundings | None = None,
) -> PersonState:
    """The person's state ``dt_s`` seconds later; ``seen`` (the other people and the
    robots, default none) matters to a social-force walker only."""
    motion = model.motion
    if isinstance(motion, ScriptedWalk):
        nxt = _step_scripted(state, motion, dt_s)
    elif isinstance(motion, RandomWalk):
        nxt = _step_random(state, motion, model.radius_m, dt_s, rng)
    elif isinstance(motion, SocialForce):
        nxt = _step_social(state, motion, model.radius_m, dt_s, rng, seen or Surroundings())
    else:
        nxt = _step_goal(state, motion, model.radius_m, dt_s, rng)
    return replace(nxt, time_s=state.time_s + dt_s)
