"""Many points against many shapes at once (numpy): distances and containment.

A controller that checks dozens of candidate trajectories per tick (the safety shield)
asks "how far is each of these points from the nearest obstacle" and "which of them
lie inside a trap region" for hundreds of points; :class:`ShapeSet` answers both with
a few vector operations instead of one Python call per point and shape.

Containment follows :meth:`Box.contains` (half-open) and :meth:`Polygon.contains`
(even-odd rule), so it agrees with the workspace's point location.

>>> s = shape_set([Box(0.0, 0.0, 1.0, 1.0)])
>>> s.distances(np.array([[2.0, 0.5], [0.5, 0.5]])).tolist()
[1.0, 0.0]
>>> s.contains(np.array([[2.0, 0.5], [0.5, 0.5]])).tolist()
[False, True]
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ltlfleet.geometry.shapes import Box, Shape

__all__ = ["ShapeSet", "shape_set"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, slots=True, eq=False)
class ShapeSet:
    """Boxes as a (K, 4) array, polygons as (start, end) edge arrays, one pair per polygon."""

    boxes: FloatArray
    polygons: tuple[tuple[FloatArray, FloatArray], ...]

    @property
    def empty(self) -> bool:
        return self.boxes.shape[0] == 0 and not self.polygons

    def distances(self, xy: FloatArray) -> FloatArray:
        """Distance from each point (rows of ``xy``) to the nearest shape; 0 inside, inf if none."""
        out = np.full(xy.shape[0], np.inf)
        if self.boxes.shape[0]:
            b = self.boxes
            x = xy[:, 0:1]
            y = xy[:, 1:2]
            dx = np.maximum(np.maximum(b[None, :, 0] - x, 0.0), x - b[None, :, 2])
            dy = np.maximum(np.maximum(b[None, :, 1] - y, 0.0), y - b[None, :, 3])
            out = np.minimum(out, np.hypot(dx, dy).min(axis=1))
        for a, e in self.polygons:
            d = _segment_distances(xy, a, e).min(axis=1)
            d[_inside_polygon(xy, a, e)] = 0.0
            out = np.minimum(out, d)
        return out

    def contains(self, xy: FloatArray) -> BoolArray:
        """Whether each point lies inside some shape."""
        out = np.zeros(xy.shape[0], dtype=bool)
        if self.boxes.shape[0]:
            b = self.boxes
            x = xy[:, 0:1]
            y = xy[:, 1:2]
            inside = (b[None, :, 0] <= x) & (x < b[None, :, 2])
            inside &= (b[None, :, 1] <= y) & (y < b[None, :, 3])
            out |= inside.any(axis=1)
        for a, e in self.polygons:
            out |= _inside_polygon(xy, a, e)
        return out


def _segment_distances(xy: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """(N, E) distances from points to the segments a[k]-b[k]."""
    d = b - a
    len_sq = np.maximum((d * d).sum(axis=1), 1e-300)
    rel = xy[:, None, :] - a[None, :, :]
    t = np.clip((rel * d[None, :, :]).sum(axis=2) / len_sq[None, :], 0.0, 1.0)
    near = a[None, :, :] + t[:, :, None] * d[None, :, :]
    out: FloatArray = np.hypot(xy[:, None, 0] - near[:, :, 0], xy[:, None, 1] - near[:, :, 1])
    return out


def _inside_polygon(xy: FloatArray, a: FloatArray, b: FloatArray) -> BoolArray:
    """Even-odd rule for every point against one polygon's edges, as Polygon.contains."""
    py = xy[:, None, 1]
    ay = a[None, :, 1]
    by = b[None, :, 1]
    crosses = (ay > py) != (by > py)
    dy = np.where(by == ay, 1.0, by - ay)
    x_cross = a[None, :, 0] + (py - ay) * (b[None, :, 0] - a[None, :, 0]) / dy
    hits = crosses & (xy[:, None, 0] < x_cross)
    out: BoolArray = (hits.sum(axis=1) % 2) == 1
    return out


def shape_set(shapes: Iterable[Shape]) -> ShapeSet:
    """The shapes as arrays (boxes vectorised together, one edge array per polygon)."""
    boxes: list[tuple[float, float, float, float]] = []
    polys: list[tuple[FloatArray, FloatArray]] = []
    for s in shapes:
        if isinstance(s, Box):
            boxes.append((s.xmin_m, s.ymin_m, s.xmax_m, s.ymax_m))
            continue
        v = np.array([(p.x_m, p.y_m) for p in s.vertices()], dtype=np.float64)
        a, e = v, np.roll(v, -1, axis=0)
        a.setflags(write=False)
        e.setflags(write=False)
        polys.append((a, e))
    arr = np.array(boxes, dtype=np.float64).reshape(-1, 4)
    arr.setflags(write=False)
    return ShapeSet(arr, tuple(polys))
