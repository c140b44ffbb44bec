"""Report schema 2 metrics: collisions by kind and fault, stalls (synthetic ticks)."""

from __future__ import annotations

import numpy as np

from ltlfleet.automata.translate import translate
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Point, Pose
from ltlfleet.humans.walkers import PersonModel, PersonState, ScriptedWalk
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.runtime.metrics import MetricsAccumulator
from ltlfleet.sim.collisions import obstacle_field, step_geometry
from ltlfleet.sim.progress import longest_stall_s, remaining_cost_m
from ltlfleet.sim.world import RobotModel, RobotState, SimModel, WorldState
from ltlfleet.world.grid import grid_workspace
from ltlfleet.world.transition_system import transition_system

WS = grid_workspace(3, 4, 1.0, obstacle_cells=["R12"])  # R12: x in [3, 4), y in [2, 3)
TASK = compile_task(transition_system(WS), translate(parse("[]<> R1 && []<> R4")))


def _model(robots: int, people: int) -> SimModel:
    rms = tuple(RobotModel(f"r{i}", Pose(0.5, 0.5), UnicycleParams(0.35, 0.35), 0.15, 0.8, TASK)
                for i in range(robots))  # fmt: skip
    walk = ScriptedWalk((Point(0.0, 0.0),), (0.5,), False, 0.0)
    pms = tuple(PersonModel(f"p{j}", 0.25, walk) for j in range(people))
    return SimModel(WS, rms, pms, 0.1)


def _world(
    robots: list[tuple[float, float, float, float]], people: list[tuple[float, float, float, float]]
) -> WorldState:
    """Robots as (x, y, heading, v); people as (x, y, vx, vy)."""
    rs = []
    for x, y, th, v in robots:
        region = WS.region_index_at(Point(x, y))
        rs.append(RobotState(Pose(x, y, th), Command(v, 0.0), region, TASK.initial_buchi(0)))
    ps = tuple(PersonState(Point(x, y), vx, vy) for x, y, vx, vy in people)
    return WorldState(0.0, 0, tuple(rs), ps)


def _observe(model: SimModel, world: WorldState) -> tuple[MetricsAccumulator, list[str]]:
    acc = MetricsAccumulator(model, world)
    geo = step_geometry(world.robot_xy(), model.robot_radii, world.person_xy(),
                        model.person_radii, obstacle_field(model.workspace))  # fmt: skip
    events = acc.observe(0.0, geo, world)
    return acc, [e.detail for e in events]


def test_robot_robot_contact_fault_is_judged_on_each_robots_own_velocity() -> None:
    model = _model(2, 0)
    # r0 drives at r1 (east), r1 stands still: r0 at fault, r1 passive
    acc, details = _observe(model, _world([(1.0, 1.5, 0.0, 0.3), (1.25, 1.5, 0.0, 0.0)], []))
    assert details == ["with robot r1; at fault: r0"]
    assert list(acc.at_fault) == [1, 0] and list(acc.passive) == [0, 1]
    assert acc.at_fault_kind.tolist() == [[1, 0, 0], [0, 0, 0]]  # by KINDS: robot, person, obst
    t = acc.totals()
    assert dict(t.by_kind)["robot"] == 1 and t.at_fault == 1 and t.at_fault_parties == 1
    # head-on: both at fault -- one contact in the totals, two faulty parties
    acc, details = _observe(model, _world([(1.0, 1.5, 0.0, 0.3), (1.25, 1.5, np.pi, 0.2)], []))
    assert details == ["with robot r1; at fault: r0, r1"]
    assert acc.collisions == 1 and acc.totals().at_fault == 1
    assert acc.totals().at_fault_parties == 2
    assert acc.at_fault_kind.tolist() == [[1, 0, 0], [1, 0, 0]]
    # r1 backs away (reversing) while r0 pushes: only r0 at fault
    acc, _ = _observe(model, _world([(1.0, 1.5, 0.0, 0.3), (1.25, 1.5, np.pi, -0.2)], []))
    assert list(acc.at_fault) == [1, 0]


def test_person_walking_into_a_still_robot_is_a_passive_contact() -> None:
    model = _model(1, 1)
    acc, details = _observe(model, _world([(1.5, 1.5, 0.0, 0.0)], [(1.8, 1.5, -0.5, 0.0)]))
    assert details == ["with person p0; at fault: none"]
    assert acc.at_fault[0] == 0 and acc.passive[0] == 1 and acc.totals().at_fault == 0
    # a robot driving away from the walker is not at fault either; driving at it is
    acc, _ = _observe(model, _world([(1.5, 1.5, np.pi, 0.3)], [(1.8, 1.5, -0.5, 0.0)]))
    assert acc.at_fault[0] == 0
    acc, _ = _observe(model, _world([(1.5, 1.5, 0.0, 0.1)], [(1.8, 1.5, 0.0, 0.0)]))
    assert acc.at_fault[0] == 1 and dict(acc.totals().by_kind) == {
        "robot": 0, "person": 1, "obstacle": 0}  # fmt: skip
    assert acc.at_fault_kind.tolist() == [[0, 1, 0]]


def test_obstacle_and_leaving_the_workspace_are_obstacle_contacts() -> None:
    model = _model(1, 0)
    acc, details = _observe(model, _world([(3.5, 1.9, np.pi / 2, 0.2)], []))  # into R12
    assert details == ["with static obstacle; at fault: r0"]
    acc, details = _observe(model, _world([(0.5, -0.01, -np.pi / 2, 0.2)], []))  # out
    assert details == ["with the workspace boundary (left it); at fault: r0"]
    assert dict(acc.totals().by_kind)["obstacle"] == 1
    assert acc.at_fault_kind.tolist() == [[0, 0, 1]]


def test_remaining_cost_falls_while_driving_toward_the_next_region() -> None:
    b = TASK.initial_buchi(0)
    near = remaining_cost_m(TASK, 0, b, 0.9, 0.5)
    far = remaining_cost_m(TASK, 0, b, 0.2, 0.5)
    assert near < far  # R2 (toward R4) is to the east
    assert remaining_cost_m(TASK, 0, b, 0.2, 0.5) == remaining_cost_m(TASK, 0, b, 0.2, 0.5)


def test_longest_stall() -> None:
    t = [0.1 * k for k in range(101)]  # 10 s
    falling = [10.0 - 0.1 * k for k in range(101)]
    assert longest_stall_s(t, falling) < 0.2
    standing = [5.0] * 101
    assert abs(longest_stall_s(t, standing) - 10.0) < 1e-9
    # a detour after a replan at t = 5: reset to the higher value, then falling again
    detour = [5.0 - 0.1 * k for k in range(50)] + [9.0 - 0.1 * k for k in range(51)]
    assert longest_stall_s(t, detour, resets_s=[5.0]) < 0.2
    assert longest_stall_s(t, detour) > 3.0  # without the reset it looks stalled
    # an accepting visit counts as progress; a task done for good never stalls
    assert abs(longest_stall_s(t, standing, visits_s=[4.0]) - 6.0) < 1e-9
    assert longest_stall_s(t, standing, done=[True] * 101) == 0.0
