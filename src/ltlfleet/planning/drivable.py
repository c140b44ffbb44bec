"""Moves a robot can drive for its task: the task-aware filter applied before the product.

A move ``i -> j`` whose centre-to-centre segment touches other regions (its *side
regions*, :meth:`~ltlfleet.world.TransitionSystem.side_regions`: the two orthogonal
cells of a grid diagonal, a third polygon a straight move cuts) can only be driven up to
the tracking error: the robot may enter a side region ``k`` before ``j``, and the
Büchi set it tracks then reads ``L(k)`` too. The move is kept only when that is harmless
for the task, judged on the task's atoms: for every Büchi state ``b`` and every way
``w`` of passing the side regions (one of them, or both in either order),

    advance(advance({b}, w), j)  ⊇  advance({b}, j)

so every product state the plan may expect after the move is still tracked, whichever
side the robot clips, and no side region is a trap on the way (it has a move to ``j``).
A side region carrying a forbidden atom (entering it empties the set) or a trigger atom
whose obligation the direct move does not start (``[](a -> X(!a U b))``) fails the test,
so the diagonal is dropped and the plan goes round through the orthogonal cells. A side
region that is blocked drops the move too (the robot would touch an obstacle).

The filter is state-independent (it quantifies over all Büchi states) so it is applied
to the transition system once per task, before :func:`~ltlfleet.planning.compile_task`
builds the product; the result is the robot's own transition system (``task.ts``).

>>> from ltlfleet.automata.translate import translate
>>> from ltlfleet.logic import parse
>>> from ltlfleet.world import grid_workspace, transition_system
>>> ts = transition_system(grid_workspace(3, 3, 1.0), connectivity=8)
>>> task = compile_drivable(ts, translate(parse("<> R5 && [] !R2")))
>>> R = ts.index_of
>>> task.ts.move_cost(R("R1"), R("R5")), ts.move_cost(R("R1"), R("R5")) < 2
(inf, True)
"""

from __future__ import annotations

import itertools

from ltlfleet.automata import Buchi
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets
from ltlfleet.planning.product import Task, compile_task
from ltlfleet.world.transition_system import TransitionSystem

__all__ = ["compile_drivable", "drivable_system", "undrivable_moves"]


def _advance(nba: Buchi, states: frozenset[int], mask: int) -> frozenset[int]:
    out: set[int] = set()
    for b in states:
        out |= nba.successors_mask(b, mask)
    return frozenset(out)


def _harmless(nba: Buchi, side_masks: tuple[int, ...], dst_mask: int) -> bool:
    """Whether passing the side regions (any order, any non-empty subset) keeps the set."""
    words = [
        w
        for n in range(1, len(side_masks) + 1)
        for w in itertools.permutations(side_masks, n)
    ]
    for b in range(nba.num_states):
        start = frozenset((b,))
        direct = _advance(nba, start, dst_mask)
        for w in words:
            got = start
            for m in w:
                got = _advance(nba, got, m)
            if not direct <= _advance(nba, got, dst_mask):
                return False
    return True


def undrivable_moves(ts: TransitionSystem, nba: Buchi) -> list[tuple[int, int]]:
    """The moves of ``ts`` the filter drops for ``nba`` (see the module docstring)."""
    masks = ts.label_masks(nba.atoms).tolist()
    verdict: dict[tuple[tuple[int, ...], int], bool] = {}
    drop: list[tuple[int, int]] = []
    for (i, j), sides in sorted(ts.sides.items()):
        if not ts.move_cost(i, j) < float("inf"):
            continue
        if any(k in ts.blocked for k in sides):
            drop.append((i, j))
            continue
        key = (tuple(sorted(masks[k] for k in sides)), masks[j])
        ok = verdict.get(key)
        if ok is None:
            ok = verdict[key] = _harmless(nba, key[0], key[1])
        if not ok:
            drop.append((i, j))
    return drop


def drivable_system(ts: TransitionSystem, nba: Buchi) -> TransitionSystem:
    """``ts`` without the moves a robot carrying ``nba``'s task cannot drive safely."""
    return ts.with_moves_removed(undrivable_moves(ts, nba))


def compile_drivable(
    ts: TransitionSystem, nba: Buchi, *, budgets: Budgets = DEFAULT_BUDGETS, what: str = ""
) -> Task:
    """:func:`~ltlfleet.planning.compile_task` on :func:`drivable_system` ``(ts, nba)``."""
    return compile_task(drivable_system(ts, nba), nba, budgets=budgets, what=what)
