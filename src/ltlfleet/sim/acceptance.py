"""Accepting visits along one automaton run: a max-count dynamic programme.

A robot's ground truth is its *visit word* ``w_0 w_1 ... w_n``: the regions it
entered, the start region first. A *run* on it is a sequence of Büchi states
``b_0 ... b_n`` with ``b_0`` a successor of an initial state on ``w_0``'s label and
``b_k`` a successor of ``b_(k-1)`` on ``w_k``'s label (the house rule: an edge is
taken on the label of the region entered). Step ``k`` is an *accepting visit* of the
run when ``(w_k, b_k)`` is a self-reachable accepting product state (accepting, on a
product cycle). A run is *live* when its last product state ``(w_n, b_n)`` can still
reach such a state (finite potential V_P), i.e. the run can be continued to an
accepting run.

:func:`accepting_visits` is the largest number of accepting visits of a single live
run (0 when no run is live). Counting on the tracked *set* of Büchi states instead
mixes runs: for ``FG a`` the word ``R3 (R2 R3)^10`` with ``a`` on R2 has a set holding
an accepting state at every R2, but no single run survives an R3 after one, so the
count here is 0 and the task is not reported satisfied.

The programme keeps, per Büchi state ``b``, the best count of a run ending in ``b``:
``best'[b'] = max(best[b] : b' in succ(b, w_k)) + [ (w_k, b') self-reachable ]``.
It costs O(|word| * |edges of the automaton|). :func:`first_cycle_index` runs the same
programme once and reports the first prefix of the word on which the count reaches 2
(one completed suffix cycle): the entry that ``first_cycle_s`` of the report times.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

from ltlfleet.planning import Task

__all__ = ["accepting_visits", "first_cycle_index", "live_counts"]

_NONE = -1  # no run ends in this state


def _bonus(task: Task, region: int, b: int) -> int:
    return 1 if bool(task.self_reachable[task.state(region, b)]) else 0


def live_counts(task: Task, word: Sequence[int]) -> Iterator[int]:
    """For each prefix ``word[:k + 1]``, the max accepting visits of a single live run on it.

    One pass of the programme; the last value is :func:`accepting_visits` of the word.
    """
    if not word:
        return
    nb = task.num_buchi
    best = [_NONE] * nb
    first = word[0]
    for b in task.initial_buchi(first):
        best[b] = _bonus(task, first, b)
    yield _live_max(task, first, best)
    for region in word[1:]:
        row = task.succ[int(task.mask_id[region])]
        nxt = [_NONE] * nb
        for b, count in enumerate(best):
            if count == _NONE:
                continue
            for b2 in row[b]:
                c = count + _bonus(task, region, b2)
                if c > nxt[b2]:
                    nxt[b2] = c
        best = nxt
        yield _live_max(task, region, best)


def _live_max(task: Task, last: int, best: list[int]) -> int:
    live = [
        c
        for b, c in enumerate(best)
        if c != _NONE and math.isfinite(float(task.values[task.state(last, b)]))
    ]
    return max(live, default=0)


def accepting_visits(task: Task, word: Sequence[int]) -> int:
    """Max accepting visits of a single live run of ``task``'s automaton on ``word``."""
    counts = list(live_counts(task, word))
    return counts[-1] if counts else 0


def first_cycle_index(task: Task, word: Sequence[int]) -> int | None:
    """The smallest ``k`` with ``accepting_visits(task, word[:k + 1]) >= 2``, or None.

    The entry at which the robot would first have been reported with a completed suffix
    cycle (``suffix_cycles >= 1``) had the run ended there; ``first_cycle_s`` of the report
    is the time of that entry.
    """
    for k, count in enumerate(live_counts(task, word)):
        if count >= 2:
            return k
    return None
