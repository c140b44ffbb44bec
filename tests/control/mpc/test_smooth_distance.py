"""Smooth distances of the MPC penalties: positive, smooth, close to the exact ones."""

from __future__ import annotations

import itertools
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ltlfleet.control.mpc.problem import halfplanes, shape_distance
from ltlfleet.control.mpc.smooth_distance import NUMPY_OPS as OPS
from ltlfleet.control.mpc.smooth_distance import (
    beta_from_smoothing,
    disc_smooth_distance,
    polygon_signed_distance,
    polygon_smooth_distance,
    smooth_max,
    soft_positive,
)
from ltlfleet.geometry import Box, Point, Polygon

BOX = Box(1.0, 1.0, 2.0, 3.0)
TRI = Polygon((Point(0.0, 0.0), Point(2.0, 0.0), Point(0.5, 1.5)))
FLOOR = 0.05
SMOOTH = 0.05
coords = st.floats(-4.0, 6.0, allow_nan=False)


@given(coords, coords)
def test_smooth_distance_is_positive_and_close_to_the_exact_one(x: float, y: float) -> None:
    for shape in (BOX, TRI):
        rows = halfplanes(shape)
        d = float(polygon_smooth_distance(x, y, rows, beta_per_m=1 / SMOOTH, floor_m=FLOOR))
        exact = shape_distance(Point(x, y), shape)
        assert d > 0.0
        # never above the exact distance by more than the floor and the LSE bias ...
        assert d <= exact + FLOOR + SMOOTH * math.log(len(rows)) + 1e-9
        # ... and, at right-angle corners, never below exact / sqrt(2) (acute corners of
        # polygons underestimate more: conservative)
        if exact > 0.2 and isinstance(shape, Box):
            assert d >= exact / math.sqrt(2) - SMOOTH


def test_signed_distance_is_exact_on_faces_and_negative_inside() -> None:
    rows = halfplanes(BOX)
    s_face = float(polygon_signed_distance(3.0, 2.0, rows, 1 / SMOOTH, OPS))
    assert math.isclose(s_face, 1.0, abs_tol=1e-9)
    s_in = float(polygon_signed_distance(1.5, 2.0, rows, 1 / SMOOTH, OPS))
    assert s_in < -0.4


def test_penalty_keeps_growing_towards_the_inside() -> None:
    """1/d increases monotonically along a line from outside to the centre: the
    gradient of the penalty points outwards even from inside the shape."""
    rows = halfplanes(BOX)
    xs = np.linspace(4.0, 1.5, 200)
    inv = [1.0 / float(polygon_smooth_distance(x, 2.0, rows, beta_per_m=1 / SMOOTH,
                                               floor_m=FLOOR)) for x in xs]
    assert all(b > a for a, b in itertools.pairwise(inv))
    assert all(math.isfinite(v) for v in inv)


@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(0.1, 1.0))
def test_disc_distance_positive_and_exact_far_out(x: float, y: float, r: float) -> None:
    d = float(disc_smooth_distance(x, y, 0.0, 0.0, r, floor_m=FLOOR))
    assert d > 0.0
    exact = math.hypot(x, y) - r
    if exact > 0.5:
        assert abs(d - exact) < 0.01


def test_soft_positive_and_smooth_max_basics() -> None:
    assert math.isclose(float(soft_positive(0.0, 0.1, OPS)), 0.1)
    assert float(soft_positive(-10.0, 0.1, OPS)) > 0.0
    m = float(smooth_max([1.0, 1.0], beta_from_smoothing(0.1), OPS))
    assert math.isclose(m, 1.0 + 0.1 * math.log(2.0))
    # the shift by the hard max keeps huge arguments finite
    assert math.isfinite(float(smooth_max([1e4, -1e4], 100.0, OPS)))
