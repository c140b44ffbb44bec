"""Trap regions: the regions a robot in a given Büchi set must never enter.

Entering region r from Büchi set B leads to B' = advance(B, r); r is a trap for B when
B' is empty or V_P(r, B') is infinite. Regions sharing a label mask share B', so the
test is one vectorised min per distinct label.

:func:`avoid_regions` is THE rule every controller keeps out of (the safety shield,
the MPC's trap constraints, the mixed-initiative guard): the traps of the robot's
current Büchi set, minus the region it is in. That region has been entered already and
the Büchi set accounts for it; staying inside is not a new entry (the tracker advances
only when the region changes), so keeping out of it would only make the robot's own
position infeasible. Leaving it and coming back *is* a new entry: once the robot is in
another region, the rule is evaluated there and lists it again if it is a trap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ltlfleet.planning.product import Task

__all__ = ["avoid_regions", "compute_trap_regions"]


def compute_trap_regions(task: Task, buchi: frozenset[int]) -> frozenset[int]:
    """The free trap regions for Büchi set ``buchi`` (see the module docstring)."""
    ts = task.ts
    values = task.region_values()
    free = np.ones(ts.num_regions, dtype=bool)
    free[list(ts.blocked)] = False
    traps = np.zeros(ts.num_regions, dtype=bool)
    for m, row in enumerate(task.succ):
        regions = np.nonzero((task.mask_id == m) & free)[0]
        if regions.size == 0:
            continue
        nxt: set[int] = set()
        for b in buchi:
            nxt |= row[b]
        if not nxt:
            traps[regions] = True
            continue
        cols = np.array(sorted(nxt), dtype=np.int64)
        best = values[np.ix_(regions, cols)].min(axis=1)
        traps[regions[np.isinf(best)]] = True
    return frozenset(int(i) for i in np.nonzero(traps)[0])


def avoid_regions(task: Task, buchi: frozenset[int], region: int | None) -> frozenset[int]:
    """The regions a robot in ``region`` with Büchi set ``buchi`` must keep out of.

    ``task.trap_regions(buchi)`` without ``region`` (see the module docstring); with
    ``region`` None (outside every region) every trap region.

    >>> from ltlfleet.automata.translate import translate
    >>> from ltlfleet.logic import parse
    >>> from ltlfleet.planning import compile_task
    >>> from ltlfleet.world import grid_workspace, transition_system
    >>> ts = transition_system(grid_workspace(1, 3, 1.0))
    >>> task = compile_task(ts, translate(parse("[]<> R3 && [](R1 -> X(!R1 U R3))")))
    >>> r1 = ts.index_of("R1")
    >>> b = task.advance(task.initial_buchi(ts.index_of("R2")), r1)
    >>> r1 in task.trap_regions(b), r1 in avoid_regions(task, b, r1)
    (True, False)
    """
    traps = task.trap_regions(buchi)
    if region is None or region not in traps:
        return traps
    return traps - {region}
