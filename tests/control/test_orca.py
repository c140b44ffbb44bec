"""ORCA core (pyrvo) and its unicycle conversion: sanity in closed loop, and the pieces."""

from __future__ import annotations

import math
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.control.orca import (
    HalfPlane,
    OrcaBody,
    OrcaResult,
    OrcaSolver,
    import_pyrvo,
    least_violating_speed,
    obstacle_polygons,
    perturbation,
    speed_interval,
    unicycle_command,
)
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.errors import MissingExtraError
from ltlfleet.geometry import Point, Polygon, Pose
from ltlfleet.world import Workspace, grid_workspace
from ltlfleet.world.config import OrcaParams
from support.orca_circle import circle_swap, closed_loop

CONTACT_M = 0.30  # two footprints of 0.15 m


@pytest.mark.parametrize(("n", "seed"), [(4, 0), (6, 1), (8, 2)])
def test_robots_swapping_across_a_circle_reach_their_antipodes_without_contact(
    n: int, seed: int
) -> None:
    res = circle_swap(n, seed, OrcaParams())
    assert res.min_gap_m > CONTACT_M
    assert res.arrived_s is not None


def test_the_deadlock_rule_is_what_resolves_the_symmetric_cross() -> None:
    """Four robots meeting in a cross freeze (every ORCA velocity zero) without it."""
    frozen = circle_swap(4, 2, OrcaParams(deadlock_speed_mps=0.0), duration_s=40.0)
    assert frozen.arrived_s is None and frozen.min_gap_m > CONTACT_M
    assert circle_swap(4, 2, OrcaParams(), duration_s=40.0).arrived_s is not None


def _head_on(seed: int) -> tuple[float | None, float, tuple[tuple[Pose, ...], ...]]:
    res = closed_loop([Pose(0, 0, 0), Pose(3, 0, math.pi)], [Point(3, 0), Point(0, 0)],
                      seed=seed, params=OrcaParams(), duration_s=40.0)  # fmt: skip
    return res.arrived_s, res.min_gap_m, res.poses


def test_head_on_pair_resolves_deterministically_with_the_seed() -> None:
    sides = set()
    for seed in (0, 1):
        arrived, gap, poses = _head_on(seed)
        assert arrived is not None and gap > CONTACT_M
        assert _head_on(seed)[2] == poses  # same seed, same run
        mid = min(poses, key=lambda ps: abs(ps[0].x_m - ps[1].x_m))
        sides.add(mid[0].y_m > mid[1].y_m)  # which side robot 0 passed on
    assert sides == {True, False}  # the perturbation's seed decides it


def test_solve_depends_on_its_arguments_only() -> None:
    """pyrvo's reused simulators keep stale agents in their k-d tree; ours never reuse one."""
    solver = OrcaSolver((), OrcaParams(), 0.1)
    crowd = [OrcaBody((0.5 * k, 0.6), (0.0, -0.3), 0.15) for k in range(-3, 4)]
    alone = dict(radius_m=0.2, max_speed_mps=0.35, others=())
    first = solver.solve((0.0, 0.0), (0.3, 0.0), (0.35, 0.0), **alone)  # type: ignore[arg-type]
    solver.solve((0.0, 0.0), (0.0, 0.3), (0.0, 0.35), radius_m=0.2, max_speed_mps=0.35,
                 others=crowd)  # fmt: skip
    again = solver.solve((0.0, 0.0), (0.3, 0.0), (0.35, 0.0), **alone)  # type: ignore[arg-type]
    assert again == first and first.lines == ()
    assert math.isclose(first.velocity[0], 0.35, rel_tol=1e-5)


def test_a_robot_driving_at_a_wall_is_slowed_before_it() -> None:
    ws = grid_workspace(1, 3, 1.0)
    solver = OrcaSolver(obstacle_polygons(ws, boundary=True), OrcaParams(), 0.1)
    res = solver.solve((2.7, 0.5), (0.35, 0.0), (0.35, 0.0), radius_m=0.2,
                       max_speed_mps=0.35, others=())  # fmt: skip
    assert res.lines and res.velocity[0] < 0.35
    assert res.velocity[0] * OrcaParams().time_horizon_obstacles_s <= 3.0 - 2.7 - 0.2 + 1e-6


def _area2(poly: tuple[tuple[float, float], ...]) -> float:
    return sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(poly, poly[1:] + poly[:1], strict=True))


def test_obstacles_are_counter_clockwise_and_the_boundary_clockwise() -> None:
    cw_triangle = Polygon((Point(1, 1), Point(1.5, 2), Point(2, 1)))
    ws = grid_workspace(3, 3, 1.0).with_blocked(["R9"])
    ws = Workspace(ws.regions, (cw_triangle,), ws.bounds, ws.blocked, ws.grid)
    polys = obstacle_polygons(ws, boundary=True)
    assert len(polys) == 3
    assert _area2(polys[0]) > 0 and _area2(polys[1]) > 0 and _area2(polys[2]) < 0
    assert len(obstacle_polygons(ws, boundary=False)) == 2


def test_perturbation_is_seeded_and_bounded() -> None:
    draws = {perturbation(7, i, t, 0.01) for i in range(3) for t in range(50)}
    assert len(draws) == 150 and all(math.hypot(*d) <= 0.01 for d in draws)
    assert perturbation(7, 1, 9, 0.01) == perturbation(7, 1, 9, 0.01)
    assert perturbation(7, 1, 9, 0.0) == (0.0, 0.0)


lines_st = st.lists(
    st.builds(HalfPlane, st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)),
              st.floats(-math.pi, math.pi).map(lambda a: (math.cos(a), math.sin(a)))),
    max_size=6,
)  # fmt: skip


@settings(max_examples=50, deadline=None)
@given(lines_st, st.floats(-math.pi, math.pi))
def test_speed_interval_is_exactly_the_feasible_speeds(lines: list[HalfPlane], th: float) -> None:
    h = (math.cos(th), math.sin(th))
    got = speed_interval(lines, h, 0.0, 0.35)
    grid = [0.35 * k / 100 for k in range(101)]
    # speeds feasible by a margin (a line through the origin nearly along the heading
    # may be judged either way within rounding)
    clear = [s for s in grid if all(ln.slack((s * h[0], s * h[1])) >= 1e-6 for ln in lines)]
    if got is None:
        assert not clear
    else:
        lo, hi = got
        assert 0.0 <= lo <= hi <= 0.35
        assert all(lo - 1e-6 <= s <= hi + 1e-6 for s in clear)
        assert all(ln.slack((s * h[0], s * h[1])) >= -1e-6 for s in (lo, hi) for ln in lines)


@settings(max_examples=50, deadline=None)
@given(lines_st.filter(bool), st.floats(-math.pi, math.pi))
def test_least_violating_speed_maximises_the_smallest_slack(
    lines: list[HalfPlane], th: float
) -> None:
    h = (math.cos(th), math.sin(th))

    def worst(s: float) -> float:
        return min(ln.slack((s * h[0], s * h[1])) for ln in lines)

    best = least_violating_speed(lines, h, 0.0, 0.35)
    assert 0.0 <= best <= 0.35
    assert all(worst(best) >= worst(0.35 * k / 100) - 1e-9 for k in range(101))


@settings(max_examples=80, deadline=None)
@given(
    st.floats(-math.pi, math.pi), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), lines_st,
    st.floats(0.0, 0.35), st.sampled_from([None, 0.5]),
)  # fmt: skip
def test_unicycle_command_stays_in_the_input_set_and_keeps_the_lines_when_it_can(
    th: float, ux: float, uy: float, lines: list[HalfPlane], last_v: float, a_max: float | None
) -> None:
    b = UnicycleParams(0.35, 0.35, a_max)
    cmd = unicycle_command(Pose(0, 0, th), OrcaResult((ux, uy), tuple(lines)), bounds=b,
                           last_v_mps=last_v, dt_s=0.1, heading_gain=1.5)  # fmt: skip
    assert 0.0 <= cmd.v_mps <= 0.35 and abs(cmd.w_radps) <= 0.35
    if a_max is not None:
        assert abs(cmd.v_mps - last_v) <= a_max * 0.1 + 1e-9
    h = (math.cos(th), math.sin(th))
    lo = max(0.0, last_v - a_max * 0.1) if a_max else 0.0
    hi = min(0.35, last_v + a_max * 0.1) if a_max else 0.35
    if speed_interval(lines, h, lo, hi) is not None:
        assert all(ln.slack((cmd.v_mps * h[0], cmd.v_mps * h[1])) >= -1e-6 for ln in lines)


def test_a_missing_pyrvo_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrvo", None)
    with pytest.raises(MissingExtraError, match=r"ltlfleet\[baselines\]"):
        import_pyrvo()


def test_docs_list_every_orca_parameter_with_its_default() -> None:
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "baselines.md").read_text()
    for name, field in OrcaParams.model_fields.items():
        default = str(field.default).lower() if isinstance(field.default, bool) else field.default
        assert f"| `{name}` | `{default}` |" in text, name
