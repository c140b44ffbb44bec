"""The ``rooms`` family: polygon regions, trapezoid rooms off a hall.

Layout (x to the right, y up), all in metres::

    +--------+-----------+--------+   hall0..hall(n-1): boxes tiling the top strip
    | hall0  |  hall1    | hall2  |
    +--------+-----------+--------+   y = depth
    | room0 /w/  room1  /w/ room2 |   rooms: quadrilaterals between slanted walls
    +------/-/----------/-/-------+   y = 0

Walls are thin parallelogram regions listed as obstacles (blocked), so rooms are
joined only through the hall: room k shares its top edge with hall segment k, and the
hall segments share their vertical sides. Rooms, walls and hall tile the bounding box,
so no point of the workspace lies outside every region.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ltlfleet.eval.parts import TEMPLATES, Data, heading, mm, robot_entry, walkers

__all__ = ["rooms_family"]

_WALL_M = 0.2


def _layout(
    rng: np.random.Generator,
) -> tuple[list[Data], list[str], dict[str, tuple[float, float]]]:
    """Regions, wall names and a free point per room/hall region."""
    n = int(rng.integers(2, 5))
    depth = mm(rng.uniform(2.0, 3.0))
    hall = mm(rng.uniform(1.2, 2.0))
    widths = [mm(rng.uniform(2.0, 3.0)) for _ in range(n)]
    slants = [mm(rng.uniform(-0.5, 0.5)) for _ in range(n - 1)]
    # bottom and top x of each wall's left side
    x_bot, x_top, walls_at = 0.0, 0.0, []
    lefts: list[tuple[float, float]] = [(0.0, 0.0)]
    for k in range(n - 1):
        x_bot = mm(lefts[-1][0] + widths[k])
        x_top = mm(x_bot + slants[k])
        walls_at.append((x_bot, x_top))
        lefts.append((mm(x_bot + _WALL_M), mm(x_top + _WALL_M)))
    width = mm(lefts[-1][0] + widths[-1])
    regions: list[Data] = []
    points: dict[str, tuple[float, float]] = {}
    top = mm(depth + hall)
    for k in range(n):
        lb, lt = lefts[k]
        rb, rt = walls_at[k] if k < n - 1 else (width, width)
        poly = [[lb, 0.0], [rb, 0.0], [rt, depth], [lt, depth]]
        regions.append({"name": f"room{k}", "polygon": poly})
        points[f"room{k}"] = (mm((lb + rb + lt + rt) / 4), mm(depth / 2))
    for k, (b, t) in enumerate(walls_at):
        poly = [[b, 0.0], [mm(b + _WALL_M), 0.0], [mm(t + _WALL_M), depth], [t, depth]]
        regions.append({"name": f"wall{k}", "polygon": poly})
    for k in range(n):
        x0 = lefts[k][1]
        x1 = lefts[k + 1][1] if k < n - 1 else width
        regions.append({"name": f"hall{k}", "box": [x0, depth, x1, top]})
        points[f"hall{k}"] = (mm((x0 + x1) / 2), mm(depth + hall / 2))
    return regions, [f"wall{k}" for k in range(n - 1)], points


def rooms_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    """A rooms-off-a-hall scenario with 2-4 robots and 0-3 people walking the hall."""
    regions, walls, points = _layout(rng)
    names = sorted(points)
    rooms = [r for r in names if r.startswith("room")]
    n = int(rng.integers(2, min(4, len(names) - 1) + 1))
    starts = [names[int(k)] for k in rng.choice(len(names), size=n, replace=False)]
    robots = []
    for i, s in enumerate(starts):
        c = rooms[int(rng.integers(len(rooms)))]
        others = [r for r in names if r not in (s, c)]
        a, b = (others[int(k)] for k in rng.choice(len(others), size=2, replace=False))
        tmpl = TEMPLATES[int(rng.integers(len(TEMPLATES)))]
        robots.append(robot_entry(f"robot{i}", points[s], heading(rng), tmpl.format(a=a, b=b, c=c)))
    hall_points = [p for r, p in sorted(points.items()) if r.startswith("hall")]
    people = walkers(rng, hall_points, int(rng.integers(0, 4)), [points[s] for s in starts])
    data = {
        "name": name,
        "workspace": {"regions": regions, "obstacles": walls},
        "robots": robots,
        "people": people,
    }
    return data, {"rooms": len(rooms)}
