"""Resolving a standoff without messages: who gives way, and where to (``comm-free``).

Two robots that meet head-on where there is no room to pass (a one-cell corridor, a
door) stop in front of each other; the MPC's right-hand passing rule needs room beside
the other robot. The rule here uses only what both robots know or sense -- the map, the
two positions and the two names -- so both reach the same verdict without exchanging a
word:

* a **refuge** of a robot standing in region ``m``, facing a robot in region ``o``, is
  the nearest free region (in moves, never through ``o``) that is not a cut vertex of
  the free-region graph and is not next to ``o``: standing there blocks no way between
  other regions, so the other robot can pass (:func:`refuge_route`); the way there only
  enters regions whose centre is nearer to the robot than to the other one (it backs
  off, never squeezes past), and of equally near refuges it takes the one farthest
  from the other robot's line of travel (:func:`off_its_line`: out of its way);
* the robot with the *shorter* way to its refuge gives way; equal lengths: the robot
  whose name is larger (:func:`gives_way`). Both compute both lengths from the same
  sensed positions, so exactly one of them gives way. Every other :data:`TURN_S` of
  the shared clock the verdict is reversed, so that no robot gives way at every
  meeting (the clocks of the team are synchronised, as the paper's robots are); only
  between ways at most :data:`TURN_SPAN_MOVES` apart, so a turn never sends a robot
  far back while the other stands next to a refuge, nor a robot without one;
* where the two have room to pass side by side (:func:`room_to_pass`) the passing
  rule of the MPC is given a first chance (``comm_free_standoff``).

The robot that gives way first tries a global replan with the other robot's region
masked (another door); if that is infeasible or keeps the same way, it backs into its
refuge along :func:`refuge_route` (which never enters a trap region of its Büchi set),
waits there until the other robot is no longer in its way, and replans.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from ltlfleet.control.tree.checks import point_shape_distance
from ltlfleet.geometry import Point
from ltlfleet.world import TransitionSystem
from ltlfleet.world.regions import Workspace

__all__ = [
    "TURN_S",
    "TURN_SPAN_MOVES",
    "Side",
    "cut_regions",
    "gives_way",
    "my_side",
    "off_its_line",
    "refuge_route",
    "room_to_pass",
]


TURN_S = 40.0
"""Length of one turn of the shared clock: in odd turns the other robot gives way."""
TURN_SPAN_MOVES = 2
"""Odd turns reverse the verdict only between refuge ways this close (in moves)."""


def cut_regions(ts: TransitionSystem) -> frozenset[int]:
    """The free regions whose removal disconnects the free-region graph (cut vertices).

    Computed once per transition system (:meth:`TransitionSystem.derived`).
    """
    return ts.derived(_cut_vertices)


def _cut_vertices(ts: TransitionSystem) -> frozenset[int]:
    """Tarjan's low-link algorithm, iterative; moves are taken as undirected."""
    n = ts.num_regions
    free = [ts.is_free(i) for i in range(n)]
    nbrs = [[int(j) for j in ts.neighbours(i) if free[int(j)] and int(j) != i]
            for i in range(n)]
    disc = [-1] * n
    low = [0] * n
    cuts: set[int] = set()
    clock = 0
    for root in range(n):
        if not free[root] or disc[root] >= 0:
            continue
        disc[root] = low[root] = clock
        clock += 1
        children = 0
        stack: list[tuple[int, int, int]] = [(root, -1, 0)]
        while stack:
            v, parent, k = stack[-1]
            if k < len(nbrs[v]):
                stack[-1] = (v, parent, k + 1)
                w = nbrs[v][k]
                if disc[w] < 0:
                    disc[w] = low[w] = clock
                    clock += 1
                    if v == root:
                        children += 1
                    stack.append((w, v, 0))
                elif w != parent:
                    low[v] = min(low[v], disc[w])
                continue
            stack.pop()
            if parent >= 0:
                low[parent] = min(low[parent], low[v])
                if parent != root and low[v] >= disc[parent]:
                    cuts.add(parent)
        if children > 1:
            cuts.add(root)
    return frozenset(cuts)


def refuge_route(
    ts: TransitionSystem, here: int, other: int, cuts: frozenset[int],
    allowed: Callable[[int, int], bool] = lambda _a, _b: True,
    score: Callable[[int], float] = lambda _r: 0.0,
) -> tuple[int, ...] | None:
    """The regions from ``here`` (excluded) to the nearest refuge facing a robot in
    ``other``; () when ``here`` is one, None when there is none.

    Breadth-first over free regions, never entering ``other``; a refuge is not in
    ``cuts`` and not a neighbour of ``other``. ``allowed(a, b)`` may veto the move
    a -> b (e.g. it would enter a trap region of the robot's Büchi set). Of the refuges
    equally near, the one of highest ``score`` wins (ties: the first found).
    """
    near_other = {int(j) for j in ts.neighbours(other)} | {other}
    prev: dict[int, int] = {here: here}
    layer = [here]
    while layer:
        found = [v for v in layer if v not in cuts and v not in near_other]
        if found:
            v = max(found, key=score)  # max keeps the first of equal scores
            route: list[int] = []
            while v != here:
                route.append(v)
                v = prev[v]
            return tuple(reversed(route))
        nxt: list[int] = []
        for v in layer:
            for w in (int(j) for j in ts.neighbours(v)):
                if w not in prev and w != other and ts.is_free(w) and allowed(v, w):
                    prev[w] = v
                    nxt.append(w)
        layer = nxt
    return None


def off_its_line(centres: Sequence[Point], me: Point, other: Point, vx_mps: float,
                 vy_mps: float) -> Callable[[int], float]:
    """Score of a refuge: how far its centre lies from the other robot's line of travel
    (its velocity, or the direction towards this robot when it stands still)."""
    speed = math.hypot(vx_mps, vy_mps)
    if speed >= 0.05:
        ux, uy = vx_mps / speed, vy_mps / speed
    else:
        d = max(me.distance_to(other), 1e-9)
        ux, uy = (me.x_m - other.x_m) / d, (me.y_m - other.y_m) / d
    return lambda r: abs((centres[r].x_m - other.x_m) * uy - (centres[r].y_m - other.y_m) * ux)


def route_length(route: tuple[int, ...] | None) -> float:
    """Moves of a refuge route; inf when there is none."""
    return float("inf") if route is None else float(len(route))


PASS_STEP_M = 0.02
"""Resolution of the free-width scan of :func:`room_to_pass`."""
PASS_SLACK_M = 0.1
"""Room beyond the passing distance that :func:`room_to_pass` asks for each robot."""


def room_to_pass(ws: Workspace, a: Point, b: Point, *, footprint_m: float, pass_m: float,
                 margin_m: float = 0.1) -> bool:
    """Whether two robots at ``a`` and ``b`` have room to pass each other side by side.

    Across the line through the two centres, at its midpoint, the scan measures how far
    a centre can move to either side with the footprint off every static obstacle and
    blocked region and the centre ``margin_m`` inside the workspace bounds; there is
    room when the two reaches together are at least ``pass_m`` (the passing distance
    between the centres) plus :data:`PASS_SLACK_M` for each robot. A one-cell corridor
    has no room (1 m, 0.15 m footprints: 0.7 m of centre positions across it, against
    0.65 + 0.2 m); a 1.55 m hall between rooms and the arena's edge has. Symmetric in
    ``a`` and ``b``, so both robots of a meeting reach the same answer from the two
    positions. A midpoint that is itself not free (the robots meet round
    a corner) has no room.
    """
    dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
    d = math.hypot(dx, dy)
    if d == 0.0:
        return False
    nx, ny = -dy / d, dx / d
    mx, my = (a.x_m + b.x_m) / 2.0, (a.y_m + b.y_m) / 2.0
    bx = ws.bounds
    shapes = (*ws.obstacles, *(ws.regions[k].shape for k in sorted(ws.blocked)))
    reach_m = pass_m + 2.0 * PASS_SLACK_M + footprint_m
    near = [s for s in shapes if point_shape_distance(Point(mx, my), s) <= reach_m]

    def free(t: float) -> bool:
        p = Point(mx + t * nx, my + t * ny)
        inside = (bx.xmin_m + margin_m <= p.x_m <= bx.xmax_m - margin_m
                  and bx.ymin_m + margin_m <= p.y_m <= bx.ymax_m - margin_m)
        return inside and all(point_shape_distance(p, s) >= footprint_m for s in near)

    if not free(0.0):
        return False
    need = pass_m + 2.0 * PASS_SLACK_M
    reach = 0.0
    for sign in (1.0, -1.0):
        t = 0.0
        while reach + t < need and free(sign * (t + PASS_STEP_M)):
            t += PASS_STEP_M
        reach += t
    return reach >= need


Side = tuple[str, int, Point]
"""A robot of a standoff: (name, region, position)."""


def my_side(centres: Sequence[Point], me: Point, other: Point) -> Callable[[int, int], bool]:
    """Moves into regions whose centre is nearer to ``me`` than to ``other`` (backing off
    never passes the other robot, also when both stand in one region)."""
    return lambda _a, b: centres[b].distance_to(me) < centres[b].distance_to(other)


def gives_way(
    ts: TransitionSystem, cuts: frozenset[int], centres: Sequence[Point], me: Side,
    other: Side, turn: int = 0,
) -> bool:
    """Whether the robot ``me`` gives way to ``other`` (each ``(name, region, position)``).

    The one with the shorter way to a refuge gives way; ties: the larger name. Both
    robots evaluate this on the same (name, region) pairs, so exactly one gives way.
    An odd ``turn`` (the shared clock's period, :data:`TURN_S`) reverses the verdict
    when the two ways differ by at most :data:`TURN_SPAN_MOVES`: without it a robot
    whose refuge is always the nearer one gives way at every meeting and can starve
    (rooms-0001 of the eval: the robot beside a side room backed into it five times in
    180 s and never reached its goal past the other robot's beat). Ways that differ
    more are not reversed: then the turn sent a robot five cells back through a
    one-cell corridor while the other stood one move from a side cell (eval
    ``corridor-0003`` of seed 7, twice in 180 s: no cycle), and a robot with no
    refuge at all was made to give way and could only hold.
    The Büchi sets are not used here (the other robot's is unknown): the lengths are
    those of the map alone, and the robot that gives way then looks for a route its
    own task allows.
    """
    mine = route_length(refuge_route(ts, me[1], other[1], cuts,
                                     my_side(centres, me[2], other[2])))
    theirs = route_length(refuge_route(ts, other[1], me[1], cuts,
                                       my_side(centres, other[2], me[2])))
    verdict = mine < theirs if mine != theirs else me[0] > other[0]
    close = mine == theirs or abs(mine - theirs) <= TURN_SPAN_MOVES
    return verdict != (turn % 2 == 1 and close)
