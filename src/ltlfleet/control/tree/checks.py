"""Geometric checks used by Algorithm 1: region crossings, isObstaclesFree, safeMotion.

Kept apart from the tree so each check can be tested on its own. All pure scalar math.

*Clearance rule.* A tree edge is the unicycle arc from ``a`` to ``b``; the checks see
its chord ``[a, b]`` and the arc's sagitta ``bulge`` (every arc point lies within
``bulge`` of the chord, so ``d(chord) - bulge`` is a lower bound on the arc's
distance to any shape). The edge is free of a shape with margin ``margin`` when that
lower bound is at least ``min(margin, d(a))``: the arc never comes closer than the
margin, and if the node ``a`` is already closer (the robot starts inside a conflict
region, or a person walked up to it) the arc may not reduce the clearance it has.
Without that second clause a robot that is already too close could never move away,
and the tree would fail exactly when it is needed most.

The bulge must be subtracted on *both* sides of the rule. Folding it into the margin
instead (``d(chord) >= min(margin + bulge, d(a))``) drops it whenever ``d(a)`` is
below ``margin + bulge``: an arc starting 6 mm outside the footprint margin could then
bulge 15 mm towards a wall and overlap it (the corridor collision of seed 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ltlfleet.geometry import (
    Box,
    MovingDisc,
    Point,
    Shape,
    distance_point_shape,
    distance_segment_shape,
)
from ltlfleet.world.regions import GridLayout, Workspace


def arc_sagitta(length_m: float, turn_rad: float) -> float:
    """How far an arc of this length and total turn strays from its chord (at most)."""
    if turn_rad < 1e-9:
        return 0.0
    radius = length_m / turn_rad
    if turn_rad >= math.pi:
        return 2.0 * radius
    return radius * (1.0 - math.cos(turn_rad / 2.0))


def point_segment_distance(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:
    """Distance from the point p to the segment [a, b]."""
    dx, dy = bx - ax, by - ay
    ll = dx * dx + dy * dy
    if ll == 0.0:
        return math.hypot(px - ax, py - ay)
    t = min(1.0, max(0.0, ((px - ax) * dx + (py - ay) * dy) / ll))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def _box_point(b: Box, x: float, y: float) -> float:
    dx = max(b.xmin_m - x, 0.0, x - b.xmax_m)
    dy = max(b.ymin_m - y, 0.0, y - b.ymax_m)
    return math.hypot(dx, dy)


def _segment_hits_box(b: Box, ax: float, ay: float, bx: float, by: float) -> bool:
    """Liang-Barsky clipping: whether the closed segment meets the closed box."""
    t0, t1 = 0.0, 1.0
    dx, dy = bx - ax, by - ay
    for p, q in (
        (-dx, ax - b.xmin_m),
        (dx, b.xmax_m - ax),
        (-dy, ay - b.ymin_m),
        (dy, b.ymax_m - ay),
    ):
        if p == 0.0:
            if q < 0.0:
                return False
            continue
        r = q / p
        if p < 0.0:
            t0 = max(t0, r)
        else:
            t1 = min(t1, r)
        if t0 > t1:
            return False
    return True


def segment_shape_distance(a: Point, b: Point, shape: Shape) -> float:
    """Distance from the segment [a, b] to a shape; a fast exact path for boxes.

    Polygons go through :func:`ltlfleet.geometry.distance_segment_shape`.
    """
    if not isinstance(shape, Box):
        return distance_segment_shape(a, b, shape)
    if _segment_hits_box(shape, a.x_m, a.y_m, b.x_m, b.y_m):
        return 0.0
    best = min(_box_point(shape, a.x_m, a.y_m), _box_point(shape, b.x_m, b.y_m))
    for v in shape.vertices():
        best = min(best, point_segment_distance(v.x_m, v.y_m, a.x_m, a.y_m, b.x_m, b.y_m))
    return best


def point_shape_distance(p: Point, shape: Shape) -> float:
    """Distance from a point to a shape (0 inside)."""
    if isinstance(shape, Box):
        return _box_point(shape, p.x_m, p.y_m)
    return distance_point_shape(p, shape)


def is_obstacles_free(
    a: Point, b: Point, shapes: Sequence[Shape], margin_m: float, *, bulge_m: float = 0.0
) -> bool:
    """isObstaclesFree: the arc (chord ``[a, b]``, sagitta ``bulge_m``) keeps ``margin_m``
    from every shape, by the clearance rule of this module."""
    for s in shapes:
        d = segment_shape_distance(a, b, s) - bulge_m
        if d >= margin_m:
            continue
        if d < min(margin_m, point_shape_distance(a, s)):
            return False
    return True


def safe_motion(
    a: Point, b: Point, t_end_s: float, others: Sequence[MovingDisc], footprint_m: float,
    safe_radius_m: float,
) -> bool:
    """safeMotion: the edge keeps footprint + R_safe + their radius from every sensed agent.

    Each agent is taken at its predicted position at the edge's end time ``t_end_s``
    (constant velocity from the sensing instant; zero velocity gives the paper's
    snapshot check), and the whole segment is checked, not only its end ``xi_r``.
    The clearance rule of this module applies (callers fold the sagitta into
    ``footprint_m``: R_safe is a soft margin, not a collision).
    """
    for o in others:
        c = o.centre_at(t_end_s)
        need = footprint_m + safe_radius_m + o.radius_m
        d = point_segment_distance(c.x_m, c.y_m, a.x_m, a.y_m, b.x_m, b.y_m)
        if d >= need:
            continue
        if d < min(need, math.hypot(c.x_m - a.x_m, c.y_m - a.y_m)):
            return False
    return True


def clear_of_paths(
    p: Point, t_s: float, others: Sequence[MovingDisc], reach_m: float, horizon_s: float
) -> bool:
    """Whether a robot standing at ``p`` from time ``t_s`` is out of the way of every disc:
    each one's constant-velocity path over ``[t_s, t_s + horizon_s]`` keeps ``reach_m``
    plus its radius from ``p`` (the leaf test of a tree that gives way to people)."""
    for o in others:
        a, b = o.centre_at(t_s), o.centre_at(t_s + horizon_s)
        d = point_segment_distance(p.x_m, p.y_m, a.x_m, a.y_m, b.x_m, b.y_m)
        if d < reach_m + o.radius_m:
            return False
    return True


def _grid_walk(g: GridLayout, a: Point, b: Point) -> list[int | None] | None:
    """Cells entered by the segment a -> b in order (exact, half-open cells), or None.

    None means an endpoint is off the grid and the caller must fall back to point
    location. A cell index is None when the walk leaves the grid. When the segment
    passes exactly through a grid corner the cell owning the corner point is listed
    too (the robot occupies it for an instant, and a Büchi edge may fire on it).
    """
    x0, y0 = (a.x_m - g.x0_m) / g.cell_m, (a.y_m - g.y0_m) / g.cell_m
    x1, y1 = (b.x_m - g.x0_m) / g.cell_m, (b.y_m - g.y0_m) / g.cell_m
    cx, cy = math.floor(x0), math.floor(y0)
    ex, ey = math.floor(x1), math.floor(y1)
    if not (0 <= cx < g.cols and 0 <= cy < g.rows and 0 <= ex < g.cols and 0 <= ey < g.rows):
        return None
    dx, dy = x1 - x0, y1 - y0
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    tx = ((cx + (1 if sx > 0 else 0)) - x0) / dx if dx != 0.0 else math.inf
    ty = ((cy + (1 if sy > 0 else 0)) - y0) / dy if dy != 0.0 else math.inf
    ddx = abs(1.0 / dx) if dx != 0.0 else math.inf
    ddy = abs(1.0 / dy) if dy != 0.0 else math.inf
    out: list[int | None] = []
    for _ in range(abs(ex - cx) + abs(ey - cy) + 2):
        if (cx, cy) == (ex, ey):
            break
        if tx < ty:
            cx += sx
            tx += ddx
        elif ty < tx:
            cy += sy
            ty += ddy
        else:  # exactly through a corner: the corner point belongs to the cell at its upper right
            corner = (cx + (1 if sx > 0 else 0), cy + (1 if sy > 0 else 0))
            if corner not in ((cx, cy), (cx + sx, cy + sy)):
                out.append(_cell(g, *corner))
            cx += sx
            cy += sy
            tx += ddx
            ty += ddy
        out.append(_cell(g, cx, cy))
    return out


def _cell(g: GridLayout, c: int, r: int) -> int | None:
    if 0 <= r < g.rows and 0 <= c < g.cols:
        return g.first + r * g.cols + c
    return None


def regions_entered(
    ws: Workspace, a: Point, b: Point, start_region: int | None
) -> list[int | None]:
    """The regions entered in order along the short segment a -> b (the start's excluded).

    Exact on grid workspaces (a cell walk); elsewhere the region of ``b`` if it differs
    (callers keep segments short: sub-steps of ``edge_resolution_m``).
    """
    if ws.grid is not None:
        walk = _grid_walk(ws.grid, a, b)
        if walk is not None:
            return walk
    rb = ws.region_index_at(b)
    return [] if rb == start_region else [rb]
