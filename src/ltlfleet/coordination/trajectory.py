"""Building p_i([t, t + Delta_i]): a path clipped where it first leaves the sensing disc.

The robot's planned path is a polyline (its position, then the centres of the regions
its plan visits next, or the nodes of an Algorithm-1 branch). :func:`clip_to_disc`
samples it every ``step_m`` and stops at the first point outside ``B(p, R)`` -- the
paper's ``Delta_i`` -- keeping that point (the trajectory reaches the disc's edge).
:func:`path_regions` lists the regions the sampled path passes through, exactly on
grids (a cell walk between consecutive points, corners included).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from ltlfleet.control.tree.checks import regions_entered
from ltlfleet.geometry import Point
from ltlfleet.world.regions import Workspace


def clip_to_disc(
    path: Sequence[Point], centre: Point, radius_m: float, step_m: float
) -> tuple[Point, ...]:
    """Points every ``step_m`` along ``path`` up to and including the first one outside
    ``B(centre, radius_m)`` (the whole path if it never leaves)."""
    if not path:
        return ()
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        seg = a.distance_to(b)
        n = max(1, math.ceil(seg / step_m))
        for k in range(1, n + 1):
            t = k / n
            p = Point(a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m))
            out.append(p)
            if p.distance_to(centre) > radius_m:
                return tuple(out)
    return tuple(out)


def path_regions(ws: Workspace, points: Sequence[Point]) -> tuple[int, ...]:
    """The regions visited along ``points`` in order (repeats collapsed, off-map skipped)."""
    if not points:
        return ()
    first = ws.region_index_at(points[0])
    out: list[int] = [] if first is None else [first]
    cur = first
    for a, b in itertools.pairwise(points):
        for r in regions_entered(ws, a, b, cur):
            if r is None:
                continue
            if not out or out[-1] != r:
                out.append(r)
            cur = r
    return tuple(out)
