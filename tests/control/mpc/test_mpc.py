"""The communication-free MPC of eq. (3): closed loops against step_unicycle, fallbacks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.control.mpc.controller import (
    MovingDisc,
    MpcProblem,
    MpcSolver,
    MpcStatus,
    MpcWarmStart,
    build_mpc,
)
from ltlfleet.control.mpc.problem import halfplanes, shape_distance
from ltlfleet.dynamics import UnicycleParams, step_unicycle
from ltlfleet.geometry import Box, Point, Polygon, Pose
from ltlfleet.world.config import MpcParams

BOUNDS = UnicycleParams(0.35, 0.35)
DT_S = 0.1
ROBOT_R = 0.15
PERSON_R = 0.25


@pytest.fixture(scope="module")
def solver() -> MpcSolver:
    return build_mpc(MpcParams(), BOUNDS, max_obstacles=2, max_static=1, max_traps=2)


def _inside(p: Point, shape: Box) -> bool:
    return shape.contains(p)


def test_prediction_replays_exactly_with_step_unicycle(solver: MpcSolver) -> None:
    """The OCP's discretisation is the exact one of dynamics.step_unicycle."""
    dt = solver.params.horizon_s / solver.params.steps
    problem = MpcProblem(target=Point(1.0, 1.0), target_region=Box(0.5, 0.5, 1.5, 1.5))
    res = solver.solve(Pose(0.3, 0.3, 0.78), problem, None)
    assert res.status is MpcStatus.SOLVED
    pose = res.predicted[0]
    for cmd, expected in zip(res.inputs, res.predicted[1:], strict=True):
        pose = step_unicycle(pose, cmd, dt_s=dt, params=BOUNDS)
        assert math.hypot(pose.x_m - expected.x_m, pose.y_m - expected.y_m) < 1e-5
    # reachable X_des: the terminal constraint holds
    assert res.terminal_enforced
    end = res.predicted[-1].point
    assert 0.5 <= end.x_m <= 1.5 and 0.5 <= end.y_m <= 1.5


def test_unreachable_target_region_uses_the_terminal_cost_only(solver: MpcSolver) -> None:
    far = Box(4.0, 0.0, 5.0, 1.0)
    res = solver.solve(Pose(0.0, 0.5, 0.0), MpcProblem(target=far.centre, target_region=far),
                       None)
    assert res.status is MpcStatus.SOLVED
    assert not res.terminal_enforced
    assert res.predicted[-1].x_m > 0.8  # heading there at full speed


def _corridor_run(solver: MpcSolver, sensing_m: float) -> tuple[float, Pose, dict[str, int]]:
    """Robot east-bound in a 2 m corridor, a person walking west on the same line."""
    goal = Box(5.0, 0.5, 6.0, 1.5)
    state = Pose(0.5, 1.0, 0.0)
    warm: MpcWarmStart | None = None
    min_gap = math.inf
    statuses: dict[str, int] = {}
    for i in range(260):
        t = i * DT_S
        person = MovingDisc(6.5 - 0.3 * t, 1.02, PERSON_R, -0.3, 0.0)
        sensed = math.hypot(person.x_m - state.x_m, person.y_m - state.y_m) <= sensing_m
        problem = MpcProblem(
            target=goal.centre, target_region=goal, moving=(person,) if sensed else (),
            workspace=Box(0.0, 0.0, 7.0, 2.0), robot_radius_m=ROBOT_R,
        )
        res = solver.solve(state, problem, warm)
        statuses[res.status.value] = statuses.get(res.status.value, 0) + 1
        assert abs(res.command.v_mps) <= BOUNDS.v_max_mps
        assert abs(res.command.w_radps) <= BOUNDS.w_max_radps
        warm = res.warm
        state = step_unicycle(state, res.command, dt_s=DT_S, params=BOUNDS)
        c = person.centre_at(DT_S)
        min_gap = min(min_gap, math.hypot(state.x_m - c.x_m, state.y_m - c.y_m))
    return min_gap - ROBOT_R - PERSON_R, state, statuses


def test_person_head_on_in_corridor_no_collision_and_plan_resumed(solver: MpcSolver) -> None:
    gap, final, statuses = _corridor_run(solver, sensing_m=0.8)
    assert gap > 0.0, f"collision: footprint gap {gap:.3f} m"
    assert _inside(final.point, Box(5.0, 0.5, 6.0, 1.5)), final
    assert statuses.get("failed", 0) == 0


def test_trap_region_between_robot_and_goal_is_never_entered(solver: MpcSolver) -> None:
    trap = Box(2.0, 0.8, 3.0, 2.0)
    goal = Box(4.0, 0.5, 5.0, 1.5)
    state = Pose(0.5, 1.0, 0.0)
    warm = None
    reached = False
    for _ in range(300):
        problem = MpcProblem(
            target=goal.centre, target_region=goal, traps=(trap,),
            workspace=Box(0.0, 0.0, 5.0, 3.0), robot_radius_m=ROBOT_R,
        )
        res = solver.solve(state, problem, warm)
        assert res.status.ok
        warm = res.warm
        state = step_unicycle(state, res.command, dt_s=DT_S, params=BOUNDS)
        assert not trap.contains(state.point), f"entered the trap at {state}"
        reached = reached or goal.contains(state.point)
    assert reached


def test_static_polygon_obstacle_is_avoided(solver: MpcSolver) -> None:
    """A slanted wall runs along the route (as a blocked cell next to the plan's cells):
    the robot passes it without touching it and reaches the goal."""
    wall = Polygon((Point(1.5, 0.0), Point(3.5, 0.0), Point(3.5, 0.6), Point(1.5, 0.45)))
    goal = Box(4.0, 0.5, 5.0, 1.5)
    state = Pose(0.5, 0.7, 0.0)
    warm = None
    for _ in range(300):
        problem = MpcProblem(target=goal.centre, target_region=goal, static=(wall,),
                             workspace=Box(0.0, 0.0, 5.0, 3.0), robot_radius_m=ROBOT_R)
        res = solver.solve(state, problem, warm)
        warm = res.warm
        state = step_unicycle(state, res.command, dt_s=DT_S, params=BOUNDS)
        assert shape_distance(state.point, wall) > ROBOT_R
    assert goal.contains(state.point)


def test_nan_parameters_give_a_safe_stop(solver: MpcSolver) -> None:
    problem = MpcProblem(target=Point(1.0, 1.0),
                         moving=(MovingDisc(float("nan"), 0.0, 0.2),))
    res = solver.solve(Pose(0.0, 0.0, 0.0), problem, None)
    assert res.status is MpcStatus.INVALID_INPUT
    assert (res.command.v_mps, res.command.w_radps) == (0.0, 0.0)
    res = solver.solve(Pose(float("nan"), 0.0, 0.0), MpcProblem(target=Point(1, 1)), None)
    assert res.status is MpcStatus.INVALID_INPUT


def test_too_many_obstacles_is_an_invalid_input_not_a_crash(solver: MpcSolver) -> None:
    discs = tuple(MovingDisc(2.0 + i, 2.0, 0.2) for i in range(5))
    res = solver.solve(Pose(0.0, 0.0, 0.0), MpcProblem(target=Point(1, 1), moving=discs), None)
    assert res.status is MpcStatus.INVALID_INPUT
    assert res.command.v_mps == 0.0


def test_infeasible_start_inside_obstacle_with_hard_clearance_does_not_crash() -> None:
    """Starting inside an obstacle makes the hard clearance infeasible: the solver
    (fatrop, then IPOPT) fails and the result is the safe stop, status FAILED."""
    hard = build_mpc(MpcParams(hard_clearance=True, max_iter=30), BOUNDS,
                     max_obstacles=1, max_static=1, max_traps=0)
    problem = MpcProblem(target=Point(3.0, 0.0), static=(Box(-1.0, -1.0, 1.0, 1.0),),
                         moving=(MovingDisc(0.1, 0.0, 0.3),), robot_radius_m=ROBOT_R)
    res = hard.solve(Pose(0.0, 0.0, 0.0), problem, None)
    assert res.status is MpcStatus.FAILED
    assert (res.command.v_mps, res.command.w_radps) == (0.0, 0.0)
    assert res.message  # the solvers' return statuses are recorded


def test_soft_penalties_recover_from_a_start_inside_an_obstacle(solver: MpcSolver) -> None:
    """Without hard clearance the smooth penalty pushes outward even from inside."""
    box = Box(-0.5, -0.5, 0.5, 0.5)
    problem = MpcProblem(target=Point(3.0, 0.2), static=(box,))
    state = Pose(0.3, 0.0, 0.0)
    warm = None
    for _ in range(40):
        res = solver.solve(state, problem, warm)
        assert res.status.ok
        warm = res.warm
        state = step_unicycle(state, res.command, dt_s=DT_S, params=BOUNDS)
    assert shape_distance(state.point, box) > 0.3


def test_warm_start_of_wrong_shape_is_ignored(solver: MpcSolver) -> None:
    bad = MpcWarmStart(np.zeros((3, 3)), np.zeros((2, 2)))
    res = solver.solve(Pose(0, 0, 0), MpcProblem(target=Point(1, 0)), bad)
    assert res.status.ok


@settings(max_examples=25, deadline=None)
@given(
    x=st.floats(0.3, 4.7), y=st.floats(0.3, 2.7), th=st.floats(-3.1, 3.1),
    ox=st.floats(0.0, 5.0), oy=st.floats(0.0, 3.0), vx=st.floats(-0.5, 0.5),
    tx=st.floats(0.5, 4.5), ty=st.floats(0.5, 2.5),
)
def test_command_is_always_within_bounds(
    solver: MpcSolver, x: float, y: float, th: float, ox: float, oy: float, vx: float,
    tx: float, ty: float,
) -> None:
    problem = MpcProblem(
        target=Point(tx, ty), target_region=Box(tx - 0.5, ty - 0.5, tx + 0.5, ty + 0.5),
        moving=(MovingDisc(ox, oy, PERSON_R, vx, 0.0),), traps=(Box(2.0, 1.0, 3.0, 2.0),),
        workspace=Box(0.0, 0.0, 5.0, 3.0), robot_radius_m=ROBOT_R,
    )
    res = solver.solve(Pose(x, y, th), problem, None)
    assert abs(res.command.v_mps) <= BOUNDS.v_max_mps
    assert abs(res.command.w_radps) <= BOUNDS.w_max_radps
    assert math.isfinite(res.command.v_mps) and math.isfinite(res.command.w_radps)


def test_halfplanes_of_a_nonconvex_polygon_are_its_hull() -> None:
    l_shape = Polygon((Point(0, 0), Point(2, 0), Point(2, 1), Point(1, 1), Point(1, 2),
                       Point(0, 2)))
    rows = halfplanes(l_shape)
    assert len(rows) == 5  # the hull cuts the notch with one diagonal edge
    for ax, ay, _ in rows:
        assert math.isclose(math.hypot(ax, ay), 1.0)
    # every vertex satisfies every half-plane
    for p in l_shape.points:
        assert all(ax * p.x_m + ay * p.y_m <= b + 1e-12 for ax, ay, b in rows)


def test_relaxed_arena_bound_contains_the_robot_but_never_creeps_out() -> None:
    """Relaxing the arena bound to ``x0 - room`` every tick let a robot pressed against
    the edge creep out 2 cm per tick; inside the arena the bound now stops 5 mm short."""
    from ltlfleet.control.mpc.layout import EDGE_M, RELAX_ROOM_M, _relaxed_low

    assert _relaxed_low(0.0, 0.05, 0.5) == 0.05  # well inside: the margin
    assert _relaxed_low(0.0, 0.05, 0.06) == pytest.approx(0.06 - RELAX_ROOM_M)
    assert _relaxed_low(0.0, 0.05, 0.01) == EDGE_M  # near the edge: floor at EDGE_M
    x = 0.03
    for _ in range(50):  # a robot stepping onto its bound every tick stays inside
        x = _relaxed_low(0.0, 0.05, x)
    assert x >= EDGE_M
    assert _relaxed_low(0.0, 0.05, -0.1) == pytest.approx(-0.1 - RELAX_ROOM_M)  # outside


def _free_row(solver: MpcSolver, moving: tuple[MovingDisc, ...], ticks: int,
              robots: frozenset[int] = frozenset(), drift: list[float] | None = None
              ) -> list[float]:
    """Drive east along a row of 1 m cells, X_des = the next cell, as comm-free asks;
    the speeds, and in ``drift`` how far off the row's centre line the robot gets."""
    arena = Box(0.0, 0.0, 10.0, 3.0)
    pose, warm, speeds = Pose(0.5, 1.5, 0.0), None, []
    for k in range(ticks):
        cell = int(pose.x_m) + 1
        region = Box(float(cell), 1.0, cell + 1.0, 2.0)
        discs = tuple(MovingDisc(d.x_m + d.vx_mps * k * DT_S, d.y_m + d.vy_mps * k * DT_S,
                                 d.radius_m, d.vx_mps, d.vy_mps) for d in moving)
        problem = MpcProblem(target=region.centre, target_region=region, moving=discs,
                             static=(), traps=(), workspace=arena, robot_radius_m=ROBOT_R,
                             robots=robots)
        res = solver.solve(pose, problem, warm)
        warm = res.warm
        speeds.append(res.command.v_mps)
        pose = step_unicycle(pose, res.command, dt_s=DT_S, params=BOUNDS)
        if drift is not None:
            drift.append(abs(pose.y_m - 1.5))
    return speeds


def test_reaches_v_max_on_a_straight_free_segment(solver: MpcSolver) -> None:
    """Pace (issue 11): with nothing in the way the MPC cruises at v_max, every tick."""
    speeds = _free_row(solver, (), 40)
    assert min(speeds) >= BOUNDS.v_max_mps - 1e-3


def test_a_robot_behind_driving_away_does_not_slow_it(solver: MpcSolver) -> None:
    """A robot 0.5 m behind, standing or driving the other way, is not in the way."""
    for vx in (0.0, -0.3):
        behind = MovingDisc(0.0, 1.5, ROBOT_R, vx, 0.0)
        speeds = _free_row(solver, (behind,), 30)
        assert min(speeds) >= BOUNDS.v_max_mps - 1e-3, vx


def test_a_robot_beside_the_row_does_not_bend_the_path_a_person_there_does() -> None:
    """Pace (issue 11): a robot standing 0.85 m beside the row (0.5 m between the
    footprints plus clearance) is not in the way: with ``robot_influence_m`` at 0.45 m
    (the default is the people's 0.75 m: docs/mpc.md, cost) its penalty is cut off and
    the MPC drives the row straight at v_max. A person at the same spot keeps
    ``influence_m`` (0.75 m) and the MPC still gives it room. With the people's cut-off
    for robots too (the default), robots in neighbouring cells push each other off their
    lines (seed-9 grids: 26% more distance driven than nominal to the first cycle)."""
    solver = build_mpc(MpcParams(robot_influence_m=0.45), BOUNDS, max_obstacles=2,
                       max_static=1, max_traps=2)
    side = MovingDisc(2.5, 1.5 + 0.85, ROBOT_R, 0.0, 0.0)
    robot_drift: list[float] = []
    speeds = _free_row(solver, (side,), 40, robots=frozenset({0}), drift=robot_drift)
    assert max(robot_drift) < 0.01 and min(speeds) >= BOUNDS.v_max_mps - 1e-3
    person = MovingDisc(2.5, 1.5 + 0.85, PERSON_R, 0.0, 0.0)
    person_drift: list[float] = []
    _free_row(solver, (person,), 40, drift=person_drift)
    assert max(person_drift) > 0.03
