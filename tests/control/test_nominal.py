"""The nominal controller: bounds, turn-then-go, no corner cutting, and plan progress."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.control.nominal import (
    advance_progress,
    nominal_command,
    nominal_waypoint,
    route_guard,
    route_regions,
    start_progress,
)
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Box, Point, Pose
from ltlfleet.planning import Plan
from ltlfleet.world.config import NominalParams

PARAMS = NominalParams.model_validate({})
BOUNDS = UnicycleParams(0.35, 0.35)


def plan(prefix: tuple[int, ...], suffix: tuple[int, ...]) -> Plan:
    return Plan(prefix, suffix, (0,) * len(prefix), (0,) * len(suffix), 1.0, 1.0)


@given(
    st.floats(-3, 3), st.floats(-3, 3), st.floats(-math.pi, math.pi),
    st.floats(-3, 3), st.floats(-3, 3),
)  # fmt: skip
def test_commands_stay_in_the_input_set(
    x: float, y: float, th: float, tx: float, ty: float
) -> None:
    cmd = nominal_command(Pose(x, y, th), Point(tx, ty), PARAMS, BOUNDS)
    assert 0.0 <= cmd.v_mps <= BOUNDS.v_max_mps
    assert abs(cmd.w_radps) <= BOUNDS.w_max_radps


def test_turns_on_the_spot_when_heading_is_far_off() -> None:
    cmd = nominal_command(Pose(0, 0, 0), Point(-1, 0.01), PARAMS, BOUNDS)
    assert cmd.v_mps == 0.0 and abs(cmd.w_radps) == BOUNDS.w_max_radps


def test_slows_down_near_the_waypoint_and_stops_inside_the_arrive_radius() -> None:
    far = nominal_command(Pose(0, 0, 0), Point(1.0, 0), PARAMS, BOUNDS)
    near = nominal_command(Pose(0, 0, 0), Point(0.2, 0), PARAMS, BOUNDS)
    there = nominal_command(Pose(0, 0, 0), Point(0.1, 0), PARAMS, BOUNDS)
    assert far.v_mps == BOUNDS.v_max_mps > near.v_mps > 0.0
    assert there.v_mps == 0.0 and there.w_radps == 0.0


def test_speed_blends_in_continuously_with_the_heading_error() -> None:
    errs = [0.0, 0.1, 0.2, 0.3, 0.34]
    speeds = [
        nominal_command(Pose(0, 0, -e), Point(2.0, 0), PARAMS, BOUNDS).v_mps for e in errs
    ]
    assert speeds == sorted(speeds, reverse=True)
    assert speeds[-1] < 0.05 * BOUNDS.v_max_mps


CELL_A = Box(0.0, 0.0, 1.0, 1.0)
NEIGHBOURS = {  # the four 4-connected neighbours of A
    "east": Box(1.0, 0.0, 2.0, 1.0),
    "west": Box(-1.0, 0.0, 0.0, 1.0),
    "north": Box(0.0, 1.0, 1.0, 2.0),
    "south": Box(0.0, -1.0, 1.0, 0.0),
}


def inside(b: Box, p: Point, tol: float = 1e-9) -> bool:
    return b.xmin_m - tol <= p.x_m <= b.xmax_m + tol and b.ymin_m - tol <= p.y_m <= b.ymax_m + tol


@settings(max_examples=80, deadline=None)
@given(
    st.floats(0.05, 0.95), st.floats(0.05, 0.95), st.floats(-math.pi, math.pi),
    st.sampled_from(sorted(NEIGHBOURS)),
)  # fmt: skip
def test_driving_to_a_neighbour_never_leaves_the_two_cells(
    x: float, y: float, th: float, side: str
) -> None:
    b = NEIGHBOURS[side]
    target = b.centre
    pose = Pose(x, y, th)
    for _ in range(600):
        cmd = nominal_command(pose, target, PARAMS, BOUNDS)
        pose = step_unicycle(pose, cmd, dt_s=0.1, params=BOUNDS)
        assert inside(CELL_A, pose.point) or inside(b, pose.point), (pose, side)
    assert pose.point.distance_to(target) <= PARAMS.arrive_radius_m + 1e-9


def test_waypoint_passes_the_entered_region_centre_first() -> None:
    centres = [Point(0.5, 0.5), Point(1.5, 0.5), Point(2.5, 0.5)]
    prog = advance_progress(start_progress(plan((0, 1, 2), (2, 1)), 0), 1)
    assert prog.last == 1 and prog.target == 2
    at_edge = Pose(1.02, 0.5, 0.0)
    point, passed = nominal_waypoint(prog, at_edge, centres, PARAMS, None)
    assert point == centres[1] and passed is None
    near = Pose(1.4, 0.5, 0.0)
    point, passed = nominal_waypoint(prog, near, centres, PARAMS, passed)
    assert point == centres[2] and passed == 1
    # once passed, it stays on the next waypoint even when drifting back
    point, _ = nominal_waypoint(prog, at_edge, centres, PARAMS, passed)
    assert point == centres[2]


def test_progress_runs_the_prefix_once_then_the_suffix_forever() -> None:
    p = start_progress(plan((0, 1, 2), (2, 3, 4)), 0)
    route = []
    for _ in range(10):
        route.append(p.target)
        p = advance_progress(p, p.target)
    assert route == [1, 2, 3, 4, 2, 3, 4, 2, 3, 4]
    assert p.laps == 2 and not p.deviated  # a lap ends on returning to suffix[0]


def test_progress_with_a_one_region_prefix_starts_on_the_cycle() -> None:
    p = start_progress(plan((5,), (5, 6)), 5)
    assert p.in_suffix and p.target == 6
    p = advance_progress(p, 6)
    assert p.target == 5 and p.laps == 0
    p = advance_progress(p, 5)
    assert p.laps == 1 and p.target == 6


def test_stepping_back_is_harmless_and_a_foreign_region_is_a_deviation() -> None:
    p = start_progress(plan((0, 1, 2), (2, 3)), 0)
    assert advance_progress(p, 0) == p
    off = advance_progress(p, 7)
    assert off.deviated and off.target == p.target
    assert not advance_progress(off, 1).deviated


def test_a_stay_cycle_counts_one_lap_on_arrival() -> None:
    p = start_progress(plan((0, 1), (1,)), 0)
    assert p.target == 1
    p = advance_progress(p, 1)
    assert p.stays and p.laps == 1


def test_one_step_back_is_tolerated_and_leads_back_to_the_route() -> None:
    centres = [Point(0.5 + k, 0.5) for k in range(4)]
    p = start_progress(plan((0, 1, 2), (2, 3)), 0)
    p = advance_progress(p, 1)
    assert p.previous == 0 and p.last == 1 and p.target == 2
    back = advance_progress(p, 0)
    assert not back.deviated and back.stepped_back and back.target == 2
    point, passed = nominal_waypoint(back, Pose(0.9, 0.5, 0.0), centres, PARAMS, 1)
    assert point == centres[1] and passed is None  # return to R(last) first
    again = advance_progress(back, 1)
    assert not again.stepped_back and again.target == 2
    # two steps away from the route is a deviation
    assert advance_progress(advance_progress(p, 0), 3).deviated


def _cell_at(p: Point) -> int | None:
    """3x3 unit grid, cells 0..8 row by row from the lower left; None outside."""
    if not (0.0 <= p.x_m < 3.0 and 0.0 <= p.y_m < 3.0):
        return None
    return int(p.y_m) * 3 + int(p.x_m)


@settings(max_examples=300, deadline=None)
@given(
    st.floats(0.0, 2.999), st.floats(0.0, 2.999), st.floats(-math.pi, math.pi),
    st.floats(0.0, 0.35), st.floats(-0.35, 0.35),
    st.sets(st.integers(0, 8), min_size=1, max_size=4),
)  # fmt: skip
def test_the_route_guard_never_moves_the_robot_into_a_region_not_allowed(
    x: float, y: float, th: float, v: float, w: float, extra: set[int]
) -> None:
    pose = Pose(x, y, th)
    here = _cell_at(pose.point)
    assert here is not None
    allowed = frozenset({here, *extra})
    cmd = route_guard(pose, Command(v, w), allowed, _cell_at, dt_s=0.1, bounds=BOUNDS)
    nxt = step_unicycle(pose, cmd, dt_s=0.1, params=BOUNDS)
    assert _cell_at(nxt.point) in allowed
    assert cmd.w_radps == w and cmd.v_mps in (v, 0.0)  # it only ever drops the speed
    if _cell_at(step_unicycle(pose, Command(v, w), dt_s=0.1, params=BOUNDS).point) in allowed:
        assert cmd == Command(v, w)  # and only when it must


def test_cornering_a_side_cell_keeps_the_target_and_a_plan_breaking_entry_deviates() -> None:
    p = start_progress(plan((0, 4), (4, 8)), 0)  # a diagonal 0 -> 4 of a 3x3 grid
    corner = advance_progress(p, 1, sides=(1, 3))
    assert corner.cornering and not corner.deviated and not corner.stepped_back
    assert corner.target == 4 and route_regions(corner, (1, 3)) == {1, 4, 3}
    assert advance_progress(corner, 4).last == 4  # and on into the target
    assert advance_progress(p, 1, sides=(1, 3), keeps_plan=False).deviated
    assert advance_progress(p, 0, keeps_plan=False).deviated  # a cut back that breaks it
