"""Task progress of a robot: remaining cost to its next accepting visit, longest stall.

:func:`remaining_cost_m` is the cost (metres) still to go from the robot's position
to its next accepting visit, refined inside a region: the minimum over the regions
``r'`` adjacent to the current region of ``|p - c(r')| + V_P(r', B')``, where ``B'`` is
the Büchi set after entering ``r'`` and V_P the product potential (inf when none is
finite: the task is lost). Between region entries it falls as the robot drives
toward its next region; standing still, circling or backing off does not lower it.

:func:`longest_stall_s` is the longest time without progress, where progress is the
remaining cost falling at least ``tol_m`` below its lowest value since the last
reference point. References are reset (to the current value, without counting as
progress) at a replan, since a new plan may start from a higher cost; an accepting
visit counts as progress and starts a new reference (the next visit's cost is new).
A robot whose task is done for good -- its Büchi set holds an accepting state with a
``true`` self-loop, so any continuation is accepted -- has nothing left to progress
on and is never stalled.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ltlfleet.planning import Task

__all__ = ["RemainingCache", "longest_stall_s", "remaining_cost_m", "task_done"]

Targets = tuple[tuple[float, float, float], ...]  # (x, y, V_P after entering) per neighbour
RemainingCache = dict[tuple[int, int, frozenset[int]], Targets]


def task_done(task: Task, buchi: frozenset[int]) -> bool:
    """Whether ``buchi`` holds an accepting Büchi state with a ``true`` self-loop."""
    nba = task.nba
    return any(
        b in nba.accepting and any(e.dst == b and e.guard.is_true() for e in nba.edges[b])
        for b in buchi
    )


def _targets(task: Task, region: int, buchi: frozenset[int]) -> Targets:
    """Centre and potential (after entering) of each neighbour with a finite potential."""
    adj = task.ts.adjacency
    nbrs = adj.indices[adj.indptr[region] : adj.indptr[region + 1]]
    out = []
    for r in nbrs.tolist():
        v = task.potential(r, task.advance(buchi, r))
        if math.isfinite(v):
            x, y = task.ts.centres[r]
            out.append((float(x), float(y), v))
    return tuple(out)


def remaining_cost_m(
    task: Task, region: int, buchi: frozenset[int], x_m: float, y_m: float,
    cache: RemainingCache | None = None,
) -> float:  # fmt: skip
    """Cost still to go to the next accepting visit from ``(x_m, y_m)`` in ``region``."""
    key = (id(task), region, buchi)
    hit = cache.get(key) if cache is not None else None
    if hit is None:
        hit = _targets(task, region, buchi)
        if cache is not None:
            cache[key] = hit
    # a handful of neighbours: plain floats beat numpy here (this runs per robot per tick)
    return min((math.hypot(x - x_m, y - y_m) + v for x, y, v in hit), default=math.inf)


def longest_stall_s(
    times_s: Sequence[float],
    remaining_m: Sequence[float],
    *,
    resets_s: Sequence[float] = (),
    visits_s: Sequence[float] = (),
    done: Sequence[bool] = (),
    tol_m: float = 0.01,
) -> float:
    """Longest time without progress (see the module docstring); 0 for fewer than 2 ticks.

    ``resets_s``: replan times; ``visits_s``: accepting-visit times; ``done[k]``: the task
    is done for good at tick ``k`` (no stall accrues).
    """
    resets = sorted(resets_s)
    visits = sorted(visits_s)
    ri = vi = 0
    best = math.inf
    last = times_s[0] if times_s else 0.0
    longest = 0.0
    for k, (t, rem) in enumerate(zip(times_s, remaining_m, strict=True)):
        progress = False
        while vi < len(visits) and visits[vi] <= t:
            vi += 1
            progress = True
        while ri < len(resets) and resets[ri] <= t:
            ri += 1
            best = rem
        if (k < len(done) and done[k]) or progress or rem < best - tol_m:
            best, last = rem, t
        longest = max(longest, t - last)
    return longest
