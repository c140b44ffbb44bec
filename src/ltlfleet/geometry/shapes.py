"""Immutable planar shapes and the distances between them.

Distances are Euclidean, in metres. A point inside a shape is at distance 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def wrap_angle(theta_rad: float) -> float:
    """Map an angle to (-pi, pi].

    >>> round(wrap_angle(3 * math.pi / 2), 6)
    -1.570796
    """
    wrapped = math.remainder(theta_rad, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


@dataclass(frozen=True, slots=True)
class Point:
    """A position in the plane, metres."""

    x_m: float
    y_m: float

    def distance_to(self, other: Point) -> float:
        return math.hypot(self.x_m - other.x_m, self.y_m - other.y_m)


@dataclass(frozen=True, slots=True)
class Pose:
    """A planar pose: position in metres, heading in radians in (-pi, pi]."""

    x_m: float
    y_m: float
    theta_rad: float = 0.0

    @property
    def point(self) -> Point:
        return Point(self.x_m, self.y_m)


@dataclass(frozen=True, slots=True)
class Box:
    """An axis-aligned rectangle [xmin, xmax] x [ymin, ymax], metres."""

    xmin_m: float
    ymin_m: float
    xmax_m: float
    ymax_m: float

    def __post_init__(self) -> None:
        if not (self.xmin_m < self.xmax_m and self.ymin_m < self.ymax_m):
            raise ValueError(f"empty box {self}")

    @property
    def centre(self) -> Point:
        return Point((self.xmin_m + self.xmax_m) / 2, (self.ymin_m + self.ymax_m) / 2)

    def contains(self, p: Point) -> bool:
        return self.xmin_m <= p.x_m < self.xmax_m and self.ymin_m <= p.y_m < self.ymax_m

    def vertices(self) -> tuple[Point, ...]:
        return (
            Point(self.xmin_m, self.ymin_m),
            Point(self.xmax_m, self.ymin_m),
            Point(self.xmax_m, self.ymax_m),
            Point(self.xmin_m, self.ymax_m),
        )


@dataclass(frozen=True, slots=True)
class Polygon:
    """A simple polygon given by its vertices in order (either orientation)."""

    points: tuple[Point, ...]

    def __post_init__(self) -> None:
        if len(self.points) < 3:
            raise ValueError("a polygon needs at least 3 vertices")

    @property
    def centre(self) -> Point:
        """The area centroid."""
        xs = np.array([p.x_m for p in self.points])
        ys = np.array([p.y_m for p in self.points])
        cross = xs * np.roll(ys, -1) - np.roll(xs, -1) * ys
        area = cross.sum() / 2.0
        if abs(area) < 1e-15:
            return Point(float(xs.mean()), float(ys.mean()))
        cx = ((xs + np.roll(xs, -1)) * cross).sum() / (6.0 * area)
        cy = ((ys + np.roll(ys, -1)) * cross).sum() / (6.0 * area)
        return Point(float(cx), float(cy))

    def contains(self, p: Point) -> bool:
        """Even-odd rule; points on the boundary may fall either way."""
        inside = False
        pts = self.points
        for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
            if (a.y_m > p.y_m) != (b.y_m > p.y_m):
                x_cross = a.x_m + (p.y_m - a.y_m) * (b.x_m - a.x_m) / (b.y_m - a.y_m)
                if p.x_m < x_cross:
                    inside = not inside
        return inside

    def vertices(self) -> tuple[Point, ...]:
        return self.points


Shape = Box | Polygon


def _edges(shape: Shape) -> list[tuple[Point, Point]]:
    v = shape.vertices()
    return list(zip(v, v[1:] + v[:1], strict=True))


def point_segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance from ``p`` to the segment from ``a`` to ``b``."""
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    length_sq = dx * dx + dy * dy
    if length_sq == 0.0:
        return p.distance_to(a)
    t = ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / length_sq
    t = min(1.0, max(0.0, t))
    return math.hypot(p.x_m - (a.x_m + t * dx), p.y_m - (a.y_m + t * dy))


def distance_point_shape(p: Point, shape: Shape) -> float:
    """Distance from a point to a shape (0 inside)."""
    if isinstance(shape, Box):
        dx = max(shape.xmin_m - p.x_m, 0.0, p.x_m - shape.xmax_m)
        dy = max(shape.ymin_m - p.y_m, 0.0, p.y_m - shape.ymax_m)
        return math.hypot(dx, dy)
    if shape.contains(p):
        return 0.0
    return min(point_segment_distance(p, a, b) for a, b in _edges(shape))


def _segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool:
    def orient(p: Point, q: Point, r: Point) -> float:
        return (q.x_m - p.x_m) * (r.y_m - p.y_m) - (q.y_m - p.y_m) * (r.x_m - p.x_m)

    o1, o2 = orient(a, b, c), orient(a, b, d)
    o3, o4 = orient(c, d, a), orient(c, d, b)
    return (o1 * o2 < 0) and (o3 * o4 < 0)


def segment_intersects_shape(a: Point, b: Point, shape: Shape) -> bool:
    """Whether the closed segment [a, b] touches the shape."""
    return distance_segment_shape(a, b, shape) == 0.0


def distance_segment_shape(a: Point, b: Point, shape: Shape) -> float:
    """Distance from the segment [a, b] to a shape (0 if they meet)."""
    if distance_point_shape(a, shape) == 0.0 or distance_point_shape(b, shape) == 0.0:
        return 0.0
    best = math.inf
    for c, d in _edges(shape):
        if _segments_cross(a, b, c, d):
            return 0.0
        best = min(
            best,
            point_segment_distance(c, a, b),
            point_segment_distance(d, a, b),
            point_segment_distance(a, c, d),
            point_segment_distance(b, c, d),
        )
    return best
