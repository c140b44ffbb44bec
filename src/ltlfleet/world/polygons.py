"""Workspaces of named polygon (or box) regions; adjacency is a shared edge.

Two regions are adjacent when a side of one and a side of the other lie on the same
line and overlap over a positive length (touching at a corner is not enough). Polygon
regions may be added to a grid workspace: they are appended after the grid cells, so
cell indices do not move.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

from ltlfleet.geometry import Point, Shape
from ltlfleet.world.regions import Region, Workspace, bounding_box, overlapped_regions

_TOL = 1e-9


def _sides(shape: Shape) -> list[tuple[Point, Point]]:
    v = shape.vertices()
    return list(zip(v, v[1:] + v[:1], strict=True))


def _collinear_overlap(a: Point, b: Point, c: Point, d: Point) -> float:
    """Length over which segments [a, b] and [c, d] overlap when collinear, else 0."""
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    length = math.hypot(dx, dy)
    if length < _TOL:
        return 0.0
    ux, uy = dx / length, dy / length

    def offset(p: Point) -> float:  # signed distance of p from the line through a, b
        return (p.x_m - a.x_m) * uy - (p.y_m - a.y_m) * ux

    if abs(offset(c)) > 1e-7 or abs(offset(d)) > 1e-7:
        return 0.0
    tc = (c.x_m - a.x_m) * ux + (c.y_m - a.y_m) * uy
    td = (d.x_m - a.x_m) * ux + (d.y_m - a.y_m) * uy
    lo, hi = max(0.0, min(tc, td)), min(length, max(tc, td))
    return max(0.0, hi - lo)


def shared_edge_length(a: Shape, b: Shape) -> float:
    """Total length of boundary two shapes share (0 when they meet at a point or not at all)."""
    total = 0.0
    for p, q in _sides(a):
        for r, s in _sides(b):
            total += _collinear_overlap(p, q, r, s)
    return total


def shared_edge(a: Shape, b: Shape) -> tuple[Point, Point] | None:
    """The longest piece of boundary two shapes share, as its end points (None if none)."""
    best, where = 1e-7, None
    for p, q in _sides(a):
        for r, s in _sides(b):
            length = _collinear_overlap(p, q, r, s)
            if length > best:
                best, where = length, _overlap_ends(p, q, r, s)
    return where


def _overlap_ends(a: Point, b: Point, c: Point, d: Point) -> tuple[Point, Point]:
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    length = math.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    tc = (c.x_m - a.x_m) * ux + (c.y_m - a.y_m) * uy
    td = (d.x_m - a.x_m) * ux + (d.y_m - a.y_m) * uy
    lo, hi = max(0.0, min(tc, td)), min(length, max(tc, td))
    return Point(a.x_m + lo * ux, a.y_m + lo * uy), Point(a.x_m + hi * ux, a.y_m + hi * uy)


def adjacent_pairs(regions: Sequence[Region], candidates: Iterable[int]) -> list[tuple[int, int]]:
    """Pairs (i, j), i in ``candidates``, j any other region, whose shapes share an edge."""
    out = []
    for i in candidates:
        for j, other in enumerate(regions):
            if j != i and shared_edge_length(regions[i].shape, other.shape) > 1e-7:
                out.append((i, j))
    return out


def polygon_workspace(
    regions: Sequence[Region],
    *,
    obstacles: Iterable[Shape] = (),
    obstacle_regions: Iterable[str] = (),
    base: Workspace | None = None,
) -> Workspace:
    """A workspace of the given regions, appended to ``base`` (e.g. a grid) if given.

    ``obstacle_regions`` names regions (of ``regions`` or ``base``) to block;
    ``obstacles`` are obstacle shapes, blocking every region they overlap.
    """
    first = tuple(base.regions) if base is not None else ()
    all_regions = first + tuple(regions)
    obs = tuple(obstacles)
    index = {r.name: i for i, r in enumerate(all_regions)}
    blocked = set(base.blocked) if base is not None else set()
    for name in obstacle_regions:
        if name not in index:
            raise KeyError(f"no region named {name!r}")
        blocked.add(index[name])
    blocked |= overlapped_regions(all_regions, obs)
    shapes: list[Shape] = [r.shape for r in all_regions]
    bounds = bounding_box(shapes)
    base_obstacles = base.obstacles if base is not None else ()
    return Workspace(
        all_regions,
        base_obstacles + obs,
        bounds,
        frozenset(blocked),
        base.grid if base is not None else None,
    )
