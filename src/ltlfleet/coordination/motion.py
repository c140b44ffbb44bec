"""Pure motion helpers of the local-comm strategy: route look-ahead, safety stop, detour.

* :func:`upcoming_regions` -- the next regions of a plan, from the current target on
  (what the broadcast local trajectory is built from);
* :func:`safety_stop` -- cancel a command whose arc would close in on a sensed body;
* :func:`entry_point` -- a region-centre detour when the straight line to the next
  target would bring the footprint too close to an obstacle;
* :func:`wall_stop` -- cancel a command whose next tick would bring the footprint onto
  a static obstacle or blocked region, or the centre out of the workspace;
* :func:`detour_point`, :func:`portal_point` -- through the shared edge of two polygon
  regions when the straight line between them would cut through a third.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ltlfleet.control.nominal import PlanProgress
from ltlfleet.control.tree.checks import arc_sagitta, is_obstacles_free, point_shape_distance
from ltlfleet.control.tree.steering import end_pose
from ltlfleet.dynamics import Command
from ltlfleet.geometry import MovingDisc, Point, Pose, Shape
from ltlfleet.world.regions import Workspace


def upcoming_regions(p: PlanProgress, n: int) -> list[int]:
    """The next ``n`` regions of the route, from the current target on (prefix, then cycle)."""
    if p.stays:
        return []
    out: list[int] = []
    in_suffix, idx = p.in_suffix, p.index
    while len(out) < n:
        if not in_suffix:
            out.append(p.prefix[idx])
            idx += 1
            if idx >= len(p.prefix):
                in_suffix, idx = True, 0
        elif p.cycle:
            out.append(p.cycle[idx % len(p.cycle)])
            idx += 1
        else:
            break
    return out


def safety_stop(
    pose: Pose, cmd: Command, bodies: Sequence[MovingDisc], *, footprint_m: float,
    gap_m: float, horizon_s: float, dt_s: float,
) -> Command:
    """``cmd``, or ``cmd`` with v = 0 if its arc would close in on a body within the horizon.

    The robot's arc and each body's constant-velocity prediction are compared at every
    tick of the next ``horizon_s`` seconds (an endpoint check alone misses two bodies
    that pass through each other); closing in means coming within
    ``footprint + radius + gap_m`` of the body and closer than the robot would be had it
    stopped: motion is cancelled where it makes the approach worse than standing still,
    not where the body alone closes in -- stopping a robot that backs away from a walker
    coming at it only lets the walker reach it sooner. Turning stays allowed.
    """
    if cmd.v_mps == 0.0 or not bodies:
        return cmd
    steps = max(1, math.ceil(horizon_s / dt_s))
    here = pose.point
    mine = [end_pose(pose, cmd.v_mps, cmd.w_radps, k * dt_s).point for k in range(1, steps + 1)]
    for d in bodies:
        need = footprint_m + d.radius_m + gap_m
        for k, p in enumerate(mine, start=1):
            c = d.centre_at(k * dt_s)
            dist = p.distance_to(c)
            if dist < need and dist < here.distance_to(c):
                return Command(0.0, cmd.w_radps)
    return cmd


def entry_point(
    ws: Workspace, here: Point, region: int | None, target: Point, *, footprint_m: float,
    margin_m: float,
) -> Point | None:
    """The centre of ``region`` when the straight line ``here -> target`` would bring the
    footprint within ``margin_m`` of its clearance to an obstacle; None when it is clear.

    A local branch can end anywhere in a cell, e.g. next to a wall, and the nominal
    controller then drives straight to the next centre, which can clip a blocked corner.
    From a region's centre it runs centre to centre, half a cell from every wall, so the
    detour is rare and short.
    """
    if region is None or _clear(ws, here, target, footprint_m + margin_m):
        return None
    return ws.regions[region].centre


def wall_stop(
    ws: Workspace, pose: Pose, cmd: Command, *, footprint_m: float, dt_s: float
) -> Command:
    """``cmd``, or ``cmd`` with v = 0 if its next ``dt_s`` would hit a wall.

    The motion of one tick is an exact arc; it is checked (chord less sagitta, the
    clearance rule of :mod:`ltlfleet.control.tree.checks`) against the static obstacles
    and blocked regions with the footprint, and its end must stay inside the workspace
    bounds. Every command the local-comm strategy issues passes here, so whatever
    produced it (a local branch, the nominal follower, the region-centre detour), the
    executed motion never brings the footprint onto a wall that was clear of it.
    Turning in place stays allowed.
    """
    if cmd.v_mps == 0.0:
        return cmd
    end = end_pose(pose, cmd.v_mps, cmd.w_radps, dt_s)
    b = ws.bounds
    if not (b.xmin_m <= end.x_m <= b.xmax_m and b.ymin_m <= end.y_m <= b.ymax_m):
        return Command(0.0, cmd.w_radps)
    length = abs(cmd.v_mps) * dt_s
    here = pose.point
    reach = length + footprint_m
    shapes = [
        s for s in (*ws.obstacles, *(ws.regions[k].shape for k in sorted(ws.blocked)))
        if point_shape_distance(here, s) <= reach
    ]
    bulge = arc_sagitta(length, abs(cmd.w_radps) * dt_s)
    if is_obstacles_free(here, end.point, shapes, footprint_m, bulge_m=bulge):
        return cmd
    return Command(0.0, cmd.w_radps)


def portal_point(ws: Workspace, region: int, target: int, inset_m: float) -> Point | None:
    """A point of ``target`` just past the longest boundary it shares with ``region``.

    The midpoint of the shared stretch of boundary, moved ``inset_m`` into ``target``
    (at most half way to its centre); None when the two regions share no edge. For
    polygon regions the straight line between two centres can cut through a third
    region (a blocked hall between a bay and a corridor); through the shared edge the
    robot passes from one region into the other and nowhere else.
    """
    best: tuple[float, Point, Point] | None = None
    a_shape, b_shape = ws.regions[region].shape, ws.regions[target].shape
    for p, q in _sides(a_shape):
        for r, s in _sides(b_shape):
            seg = _overlap(p, q, r, s)
            if seg is not None and (best is None or seg[0] > best[0]):
                best = seg
    if best is None:
        return None
    _, lo, hi = best
    mid = Point((lo.x_m + hi.x_m) / 2, (lo.y_m + hi.y_m) / 2)
    length = lo.distance_to(hi)
    nx, ny = -(hi.y_m - lo.y_m) / length, (hi.x_m - lo.x_m) / length
    c = ws.regions[target].centre
    depth = (c.x_m - mid.x_m) * nx + (c.y_m - mid.y_m) * ny
    if depth < 0.0:
        nx, ny, depth = -nx, -ny, -depth
    step = min(inset_m, depth / 2)
    return Point(mid.x_m + nx * step, mid.y_m + ny * step)


def _sides(shape: Shape) -> list[tuple[Point, Point]]:
    v = shape.vertices()
    return list(zip(v, v[1:] + v[:1], strict=True))


def _overlap(a: Point, b: Point, c: Point, d: Point) -> tuple[float, Point, Point] | None:
    """(length, start, end) of the overlap of segments [a, b] and [c, d] when collinear."""
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    length = math.hypot(dx, dy)
    if length < 1e-12:
        return None
    ux, uy = dx / length, dy / length
    for p in (c, d):
        if abs((p.x_m - a.x_m) * uy - (p.y_m - a.y_m) * ux) > 1e-7:
            return None
    tc = (c.x_m - a.x_m) * ux + (c.y_m - a.y_m) * uy
    td = (d.x_m - a.x_m) * ux + (d.y_m - a.y_m) * uy
    lo, hi = max(0.0, min(tc, td)), min(length, max(tc, td))
    if hi - lo <= 1e-7:
        return None
    return hi - lo, Point(a.x_m + ux * lo, a.y_m + uy * lo), Point(a.x_m + ux * hi, a.y_m + uy * hi)


def detour_point(
    ws: Workspace, here: Point, region: int | None, target: int, goal: Point, *,
    footprint_m: float, margin_m: float,
) -> Point | None:
    """Where to drive instead of ``goal`` (a point of region ``target``); None: go straight.

    When the straight line ``here -> goal`` would bring the footprint within
    ``margin_m`` of its clearance to an obstacle or blocked region: the first of the
    :func:`portal_point` of ``region -> target`` (just inside ``target``), the same
    portal seen from ``target`` (just inside ``region``, the approach) and the centre
    of ``region`` (:func:`entry_point`) to which the line is clear.
    """
    clearance = footprint_m + margin_m
    if region is None or _clear(ws, here, goal, clearance):
        return None
    if region != target:
        for a, b in ((region, target), (target, region)):
            portal = portal_point(ws, a, b, clearance)
            if portal is not None and _clear(ws, here, portal, clearance):
                return portal
    return ws.regions[region].centre


def _clear(ws: Workspace, a: Point, b: Point, clearance_m: float) -> bool:
    reach = a.distance_to(b) + clearance_m
    shapes = [
        s for s in (*ws.obstacles, *(ws.regions[k].shape for k in sorted(ws.blocked)))
        if point_shape_distance(a, s) <= reach
    ]
    return is_obstacles_free(a, b, shapes, clearance_m)


def trap_stop(
    ws: Workspace, pose: Pose, cmd: Command, traps: frozenset[int], *, dt_s: float
) -> Command:
    """``cmd``, or ``cmd`` with v = 0 if its next ``dt_s`` would take the centre into one
    of the ``traps`` (regions whose entry loses the task) from outside it.

    A Büchi edge fires on the region the centre enters, so the centre is what must
    stay out. Turning in place stays allowed; a robot already in such a region may move
    (it can only be leaving).
    """
    if cmd.v_mps == 0.0 or not traps:
        return cmd
    here = ws.region_index_at(pose.point)
    end = end_pose(pose, cmd.v_mps, cmd.w_radps, dt_s)
    there = ws.region_index_at(end.point)
    if there is not None and there != here and there in traps:
        return Command(0.0, cmd.w_radps)
    return cmd
