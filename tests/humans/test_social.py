"""Social-force pedestrians: they pass each other, give robots room, stay in free space.

Every claim is checked against the blind walkers on the same geometry, so a test fails
when the force is switched off (the blind walkers collide where the social ones pass).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ltlfleet.automata.translate import translate
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Box, MovingDisc, Point, Polygon, Pose, distance_point_shape
from ltlfleet.humans.social import social_acceleration
from ltlfleet.humans.walkers import (
    GoalSeeking,
    PersonModel,
    PersonState,
    SocialForce,
    Surroundings,
    initial_person_state,
    step_person,
)
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.sim.world import RobotModel, SimModel, initial_world, step_world
from ltlfleet.world import grid_workspace, transition_system

DT = 0.1
RADIUS = 0.25
HALL = Box(0.0, 0.0, 10.0, 4.0)


def _walker(social: bool, start: Point, goal: Point, speed: float) -> PersonModel:
    if social:
        motion: SocialForce | GoalSeeking = SocialForce(start, HALL, (goal,), speed_mps=speed,
                                                        loop=False)  # fmt: skip
    else:
        motion = GoalSeeking(start, HALL, (goal,), speed_mps=speed, pause_s=0.0, loop=False)
    return PersonModel("p", RADIUS, motion)


def _disc(s: PersonState, radius: float = RADIUS) -> MovingDisc:
    return MovingDisc(s.position.x_m, s.position.y_m, radius, s.vx_mps, s.vy_mps)


def _head_on(social: bool, speed: float, seed: int) -> tuple[float, bool]:
    """Two people swapping ends of the hall on one line: closest distance, both arrived."""
    models = [_walker(social, Point(1, 2), Point(9, 2), speed),
              _walker(social, Point(9, 2), Point(1, 2), speed)]  # fmt: skip
    rngs = [np.random.default_rng([seed, k]) for k in range(2)]
    states = [initial_person_state(m, r) for m, r in zip(models, rngs, strict=True)]
    closest = math.inf
    for _ in range(round(60 / DT)):
        discs = [_disc(s) for s in states]
        states = [step_person(s, m, DT, rngs[k], Surroundings((discs[1 - k],)))
                  for k, (s, m) in enumerate(zip(states, models, strict=True))]  # fmt: skip
        closest = min(closest, states[0].position.distance_to(states[1].position))
    return closest, all(s.done for s in states)


@pytest.mark.parametrize("speed", [0.3, 0.6, 1.34])
def test_two_people_head_on_pass_without_contact_where_blind_walkers_collide(
    speed: float,
) -> None:
    for seed in range(3):
        closest, arrived = _head_on(True, speed, seed)
        assert closest > 2 * RADIUS + 0.1, (speed, seed, closest)
        assert arrived, (speed, seed)
    blind, _ = _head_on(False, speed, 0)
    assert blind < 2 * RADIUS  # the same walk without the forces ends in contact


def _robot_world(social: bool) -> tuple[SimModel, RobotModel]:
    """A 4x10 grid of 1 m cells, one robot standing at (5, 2), a person walking through it."""
    ws = grid_workspace(4, 10, 1.0)
    task = compile_task(transition_system(ws), translate(parse("[]<> R26")))
    robot = RobotModel("r", Pose(5.0, 2.0, 0.0), UnicycleParams(0.35, 0.35), 0.15, 0.8, task)
    person = _walker(social, Point(1.0, 2.0), Point(9.0, 2.0), 0.5)
    motion = person.motion
    if isinstance(motion, SocialForce):  # the grid's bounds, as a scenario file would give
        person = replace(person, motion=replace(motion, bounds=ws.bounds))
    return SimModel(ws, (robot,), (person,), DT), robot


def _past_robot(social: bool) -> tuple[float, float, bool]:
    """Closest centre distance to the standing robot, largest sideways swerve, arrived."""
    model, robot = _robot_world(social)
    rng = np.random.default_rng(3)
    world = initial_world(model, rng)
    closest, swerve = math.inf, 0.0
    for _ in range(round(40 / DT)):
        world, _ = step_world(world, [Command()], model, rng, [rng])
        p = world.people[0].position
        closest = min(closest, p.distance_to(robot.start.point))
        swerve = max(swerve, abs(p.y_m - 2.0))
    return closest, swerve, world.people[0].done


def test_a_person_deflects_around_a_standing_robot_and_keeps_more_clearance() -> None:
    closest, swerve, arrived = _past_robot(True)
    blind_closest, blind_swerve, _ = _past_robot(False)
    assert blind_closest < 0.15 + RADIUS and blind_swerve == 0.0  # walks straight into it
    assert closest > 0.15 + RADIUS + 0.2 > blind_closest
    assert swerve > 0.3 and arrived  # went around and on to its goal


_OBSTACLES = (Box(3.0, 1.0, 4.0, 3.0), Box(6.0, 0.0, 7.0, 1.0),
              Polygon((Point(7.5, 2.5), Point(9.0, 3.0), Point(8.0, 3.8))))  # fmt: skip


def _crowd(seed: int, n_people: int = 5) -> list[list[PersonState]]:
    """Social walkers with drawn goals among obstacles and two robots crossing the hall."""
    rng = np.random.default_rng(seed)
    starts = [Point(0.5 + 1.0 * k, 0.4 if k % 2 else 3.6) for k in range(n_people)]
    models = [
        PersonModel(f"p{k}", RADIUS, SocialForce(
            s, HALL, (), _OBSTACLES, speed_mps=float(rng.uniform(0.3, 1.3)), pause_s=0.0,
            noise_mps2=float(rng.uniform(0.0, 0.5))))
        for k, s in enumerate(starts)
    ]  # fmt: skip
    rngs = [np.random.default_rng([seed, k]) for k in range(n_people)]
    states = [initial_person_state(m, r) for m, r in zip(models, rngs, strict=True)]
    history = [states]
    for t in range(round(30 / DT)):
        x = (0.35 * t * DT) % 10.0
        robots = (MovingDisc(x, 2.0, 0.2, 0.35, 0.0), MovingDisc(10.0 - x, 1.0, 0.2, -0.35, 0.0))
        discs = [_disc(s) for s in states]
        seen = [Surroundings(tuple(discs[:k] + discs[k + 1 :]), robots) for k in range(n_people)]
        states = [step_person(s, m, DT, rngs[k], seen[k])
                  for k, (s, m) in enumerate(zip(states, models, strict=True))]  # fmt: skip
        history.append(states)
    return history


def test_never_inside_an_obstacle_or_outside_the_workspace_over_seeded_runs() -> None:
    moved = 0.0
    for seed in range(4):
        history = _crowd(seed)
        for states in history:
            for s in states:
                p = s.position
                assert RADIUS <= p.x_m <= HALL.xmax_m - RADIUS, (seed, p)
                assert RADIUS <= p.y_m <= HALL.ymax_m - RADIUS, (seed, p)
                assert all(distance_point_shape(p, o) > RADIUS for o in _OBSTACLES), (seed, p)
                assert math.hypot(s.vx_mps, s.vy_mps) <= 1.3 * 1.3 + 1e-9
        moved += sum(a.position.distance_to(b.position)
                     for a, b in zip(history[0], history[-1], strict=True))  # fmt: skip
    assert moved > 10.0  # they walk, rather than standing still where it is safe


def test_the_walk_is_a_pure_function_of_the_seed() -> None:
    a, b = _crowd(7, 3), _crowd(7, 3)
    assert a[-1] == b[-1]
    assert _crowd(8, 3)[-1] != a[-1]


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="speed_max_mps"):
        SocialForce(Point(1, 1), HALL, speed_mps=1.0, speed_max_mps=0.5)
    with pytest.raises(ValueError, match="anisotropy"):
        SocialForce(Point(1, 1), HALL, anisotropy=1.5)
    with pytest.raises(ValueError, match="positive"):
        SocialForce(Point(1, 1), HALL, relaxation_s=0.0)


def test_the_simulator_shows_each_person_the_others() -> None:
    """Through step_world: two social people head-on in the grid pass without contact."""
    model, _ = _robot_world(True)
    person = model.people[0]
    assert isinstance(person.motion, SocialForce)
    back = replace(person.motion, start=Point(9.0, 3.0), goals=(Point(1.0, 3.0),))
    there = replace(person.motion, start=Point(1.0, 3.0), goals=(Point(9.0, 3.0),))
    people = (replace(person, name="a", motion=there), replace(person, name="b", motion=back))
    model = SimModel(model.workspace, model.robots, people, DT)
    rng = np.random.default_rng(5)
    rngs = [np.random.default_rng([5, k]) for k in range(2)]
    world = initial_world(model, rng)
    closest = math.inf
    for _ in range(round(30 / DT)):
        world, _ = step_world(world, [Command()], model, rng, rngs)
        a, b = world.people
        closest = min(closest, a.position.distance_to(b.position))
    assert closest > 2 * RADIUS + 0.1
    assert all(p.done for p in world.people)


def test_blind_walkers_ignore_what_they_are_shown() -> None:
    """Handing surroundings to the blind models changes nothing (old runs stay the same)."""
    crowd = Surroundings((MovingDisc(2.0, 2.0, 0.25, 0.3, 0.0),), (MovingDisc(3.0, 2.0, 0.2),))
    blind = _walker(False, Point(1, 2), Point(9, 2), 0.5)
    for seen in (None, crowd):
        rng = np.random.default_rng(0)
        s = initial_person_state(blind, rng)
        for _ in range(50):
            s = step_person(s, blind, DT, rng, seen)
        if seen is None:
            alone = s
    assert s == alone


@pytest.mark.parametrize("d", [0.6, 1.0, 2.0])
def test_between_standing_bodies_the_force_is_the_circular_exponential(d: float) -> None:
    """Nobody moving: y = 0, so the ellipse is a circle and the force is A exp((r_i + r_j
    - d) / B) straight away from the other (walls far away, isotropic, no goal)."""
    far = Box(-1e3, -1e3, 1e3, 1e3)
    spec = SocialForce(Point(0, 0), far, anisotropy=1.0, side_bias=0.0)
    other = MovingDisc(d / math.sqrt(2), d / math.sqrt(2), 0.2)
    ax, ay = social_acceleration(Point(0, 0), (0.0, 0.0), None, RADIUS, spec,
                                 Surroundings((other,)))  # fmt: skip
    expected = spec.people_strength_mps2 * math.exp((RADIUS + 0.2 - d) / spec.people_range_m)
    assert math.hypot(ax, ay) == pytest.approx(expected, rel=1e-9)
    assert ax == pytest.approx(ay) and ax < 0  # along the line, away from the other
    robot = social_acceleration(Point(0, 0), (0.0, 0.0), None, RADIUS, spec,
                                Surroundings((), (other,)))  # fmt: skip
    strong = spec.robot_strength_mps2 * math.exp((RADIUS + 0.2 - d) / spec.robot_range_m)
    assert math.hypot(*robot) == pytest.approx(strong, rel=1e-9)
