"""How deep inside a one-way passage each region lies (``local-comm``'s first priority term).

A *passage* region is a cut vertex of the free-region graph
(:func:`ltlfleet.coordination.standoff.cut_regions`): a cell of a one-cell corridor, a
door, a hall that alone joins two rooms. Two robots meeting head-on in one cannot pass;
one must back out. The cost of backing out grows with how far the robot is from open
space, while a robot that stands in the open, or at a passage's mouth, steps aside in
a move or two. :func:`passage_depth` is that distance: the fewest moves from a region
to a free region that is not a cut vertex (0 for those; regions of the open floor of a
grid without corridors are all 0). The priority rule
(:mod:`ltlfleet.coordination.priority`) ranks a deeper robot first, so the robot that
yields is the one with the shorter way out -- as a person would do in a corridor.

Depth is a function of the region alone (not of the pair), so the priority key stays a
strict total order, which the no-deadlock argument needs (docs/coordination.md).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from types import MappingProxyType

from ltlfleet.coordination.standoff import cut_regions
from ltlfleet.world import TransitionSystem

__all__ = ["passage_depth"]


def passage_depth(ts: TransitionSystem) -> Mapping[str, int]:
    """Region name -> moves to the nearest free non-cut region (free regions only).

    A free region from which no non-cut region can be reached (a graph that is one
    chain of cut vertices cannot occur: the ends of a chain are not cut vertices) gets
    0 as well. Computed once per transition system (:meth:`TransitionSystem.derived`).
    """
    return ts.derived(_depths)


def _depths(ts: TransitionSystem) -> Mapping[str, int]:
    cuts = cut_regions(ts)
    n = ts.num_regions
    free = [ts.is_free(i) for i in range(n)]
    depth = [-1] * n
    queue: deque[int] = deque()
    for i in range(n):
        if free[i] and i not in cuts:
            depth[i] = 0
            queue.append(i)
    while queue:
        v = queue.popleft()
        for j in ts.neighbours(v):
            w = int(j)
            if free[w] and depth[w] < 0:
                depth[w] = depth[v] + 1
                queue.append(w)
    return MappingProxyType({ts.names[i]: max(0, depth[i]) for i in range(n) if free[i]})
