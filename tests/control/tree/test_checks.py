"""The geometric checks of Algorithm 1: exact cell walks, fast box distance, clearance rule."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.control.tree.checks import (
    MovingDisc,
    is_obstacles_free,
    regions_entered,
    safe_motion,
    segment_shape_distance,
)
from ltlfleet.geometry import Box, Point, Polygon, distance_segment_shape
from ltlfleet.world.grid import grid_workspace

WS = grid_workspace(5, 6, 1.0)
coords_x = st.floats(0.0, 5.999)
coords_y = st.floats(0.0, 4.999)


def _dense(a: Point, b: Point, n: int = 4000) -> list[int]:
    out: list[int] = []
    cur = WS.region_index_at(a)
    for k in range(1, n + 1):
        t = k / n
        r = WS.region_index_at(Point(a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)))
        assert r is not None
        if r != cur:
            out.append(r)
            cur = r
    return out


@settings(max_examples=80, deadline=None)
@given(coords_x, coords_y, st.floats(-0.6, 0.6), st.floats(-0.6, 0.6))
def test_cell_walk_contains_dense_sampling_in_order(
    x: float, y: float, dx: float, dy: float
) -> None:
    a = Point(x, y)
    b = Point(min(max(x + dx, 0.0), 5.999), min(max(y + dy, 0.0), 4.999))
    walk = regions_entered(WS, a, b, WS.region_index_at(a))
    assert None not in walk
    dense = _dense(a, b)
    # every region seen by dense sampling appears in the exact walk, in the same order;
    # the walk may additionally hold slivers the sampling stepped over
    it = iter(walk)
    assert all(any(r == w for w in it) for r in dense)
    if walk:
        assert walk[-1] == WS.region_index_at(b)
    # consecutive cells of the walk are 4-neighbours, except through an exact corner
    for p, q in zip([WS.region_index_at(a), *walk], walk, strict=False):
        assert p is not None and q is not None
        dr, dc = abs(p // 6 - q // 6), abs(p % 6 - q % 6)
        assert dr + dc >= 1 and max(dr, dc) == 1


def test_walk_through_exact_corner_lists_the_corner_cell() -> None:
    # from R1 (0.5, 0.5) up-left through the corner (1, 1)? use (1.5, 0.5) -> (0.5, 1.5)
    a, b = Point(1.5, 0.5), Point(0.5, 1.5)
    walk = regions_entered(WS, a, b, WS.region_index_at(a))
    names = [WS.regions[k].name for k in walk if k is not None]
    assert names == ["R8", "R7"]  # the corner point (1, 1) belongs to R8


def test_walk_leaving_the_grid_reports_outside() -> None:
    assert regions_entered(WS, Point(0.1, 0.1), Point(-0.1, 0.1), 0) == [None]


@settings(max_examples=150, deadline=None)
@given(
    st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3),
)
def test_fast_box_distance_equals_geometry(ax: float, ay: float, bx: float, by: float) -> None:
    box = Box(-0.5, -0.25, 0.75, 1.0)
    a, b = Point(ax, ay), Point(bx, by)
    assert math.isclose(
        segment_shape_distance(a, b, box), distance_segment_shape(a, b, box), abs_tol=1e-12
    )


def test_polygon_distance_delegates() -> None:
    tri = Polygon((Point(0, 0), Point(1, 0), Point(0, 1)))
    assert segment_shape_distance(Point(2, 0), Point(2, 1), tri) == distance_segment_shape(
        Point(2, 0), Point(2, 1), tri
    )


def test_clearance_rule() -> None:
    box = Box(0.0, 0.0, 1.0, 1.0)
    # well clear
    assert is_obstacles_free(Point(-1, 0.5), Point(-0.5, 0.5), [box], 0.2)
    # approaching inside the margin
    assert not is_obstacles_free(Point(-0.5, 0.5), Point(-0.1, 0.5), [box], 0.2)
    # already too close, moving away: allowed; moving closer: refused
    assert is_obstacles_free(Point(-0.1, 0.5), Point(-0.15, 0.5), [box], 0.2)
    assert not is_obstacles_free(Point(-0.1, 0.5), Point(-0.05, 0.5), [box], 0.2)


def test_clearance_rule_counts_the_arc_bulge_on_both_sides() -> None:
    """A chord that keeps d(a) is not enough when the arc bulges towards the shape."""
    box = Box(0.0, 0.0, 1.0, 1.0)
    a, b = Point(-0.156, 0.2), Point(-0.156, 0.8)  # parallel to the side, 0.156 away
    # the chord keeps 0.156 >= the margin: fine for a straight edge
    assert is_obstacles_free(a, b, [box], 0.15)
    # an arc over it bulging 15 mm reaches 0.141 < 0.15: refused (it used to pass,
    # because d(chord) >= min(0.15 + bulge, d(a)) = d(a) held)
    assert not is_obstacles_free(a, b, [box], 0.15, bulge_m=0.015)
    # a bulge that keeps the margin passes
    assert is_obstacles_free(a, b, [box], 0.15, bulge_m=0.005)
    # already closer than the margin: the arc may not lose clearance, bulge included
    c, d = Point(-0.12, 0.2), Point(-0.13, 0.8)
    assert is_obstacles_free(c, d, [box], 0.15)
    assert not is_obstacles_free(c, d, [box], 0.15, bulge_m=0.015)


def test_safe_motion_uses_predicted_positions() -> None:
    walker = MovingDisc(1.0, 0.0, 0.2, vx_mps=-1.0)
    a, b = Point(0.0, 0.0), Point(0.1, 0.0)
    assert safe_motion(a, b, 0.0, [walker], 0.15, 0.3)  # 0.9 away now, need 0.65
    assert not safe_motion(a, b, 0.5, [walker], 0.15, 0.3)  # it will be at 0.5
