"""Largest direct simulation: the starting relation, and a row-at-a-time refinement.

:func:`initial_relation` is the relation every refinement of
:mod:`ltlfleet.automata.reduce` starts from.

:func:`refine_rows` computes what :func:`ltlfleet.automata.reduce._refine` computes
(the largest simulation contained in a starting relation, see there), for automata
over few letters (at most ``MAX_LETTERS``), with the candidate simulators ``r`` of a
state ``q`` handled together as one bit set instead of pair by pair:

``r`` matches the edge ``q --L,M--> d`` when, on every letter ``l`` of ``L``, ``r``
has an edge with marks ``M' >= M`` to some ``d'`` in ``rel[d]``. For a letter ``l``
and marks ``M``, ``sources(l, M)[d']`` is the bit set of the states with such an edge
to ``d'``; the states matching the edge are then the intersection over ``l`` in
``L`` of the union over ``d'`` in ``rel[d]`` of those bit sets, and the row of ``q``
is its row intersected with the states matching each of its edges. Rows are
recomputed SCC by SCC, bottom-up, until stable (a row only depends on its
successors' rows); the greatest fixpoint below the starting relation is unique, so
the result is the same relation as the pairwise refinement's.
"""

from __future__ import annotations

from ltlfleet.automata.tgba import EdgeT, sccs

#: Letters (bits of the letter sets) up to which :func:`refine_rows` applies.
MAX_LETTERS = 64


def initial_relation(enabled: list[int], acc: frozenset[int], initial: int | None) -> list[int]:
    """Per state ``q``, the states ``r`` with ``enabled[q]`` included in ``enabled[r]``
    and ``q`` accepting only if ``r`` is (and, with ``initial``, ``q`` initial only if
    ``r`` is ``q``): the relation the refinement starts from.

    States are grouped by their letter set, so the inclusions are tested once per pair
    of distinct sets rather than per pair of states.
    """
    by_letters: dict[int, int] = {}
    acc_bits = 0
    for r, e in enumerate(enabled):
        by_letters[e] = by_letters.get(e, 0) | 1 << r
        if r in acc:
            acc_bits |= 1 << r
    above: dict[int, int] = {}
    rel = []
    for q, e in enumerate(enabled):
        bits = above.get(e)
        if bits is None:
            bits = 0
            for e2, b2 in by_letters.items():
                if not e & ~e2:
                    bits |= b2
            above[e] = bits
        if q in acc:
            bits &= acc_bits
        if q == initial:
            bits &= 1 << q
        rel.append(bits)
    return rel


class _Matcher:
    """Which states match an edge, per (letters, marks, simulators of the target)."""

    def __init__(self, edges: tuple[tuple[EdgeT, ...], ...]) -> None:
        self.by_letter: dict[int, list[EdgeT]] = {}  # letter -> (source, marks, target)
        for r, es in enumerate(edges):
            for letters, m, d in es:
                bits = letters
                while bits:
                    low = bits & -bits
                    bits ^= low
                    self.by_letter.setdefault(low.bit_length() - 1, []).append((r, m, d))
        self.tables: dict[tuple[int, int], dict[int, int]] = {}
        self.unions: dict[tuple[int, int, int], int] = {}
        self.matches: dict[tuple[int, int, int], int] = {}

    def sources(self, letter: int, m: int) -> dict[int, int]:
        """Per target ``d'``, the states with an edge on ``letter``, marks ``>= m``, to ``d'``."""
        table = self.tables.get((letter, m))
        if table is None:
            table = self.tables[(letter, m)] = {}
            for r, m2, d2 in self.by_letter.get(letter, ()):
                if not m & ~m2:
                    table[d2] = table.get(d2, 0) | 1 << r
        return table

    def matching(self, letters: int, m: int, dsim: int) -> int:
        """The states matching an edge on ``letters`` with marks ``m`` to a target
        simulated by the states ``dsim`` (-1: every state, for no letters)."""
        key = (letters, m, dsim)
        out = self.matches.get(key)
        if out is None:
            out = -1
            bits = letters
            while bits and out:
                low = bits & -bits
                bits ^= low
                ukey = (low.bit_length() - 1, m, dsim)
                u = self.unions.get(ukey)
                if u is None:
                    u = 0
                    for d2, srcs in self.sources(ukey[0], m).items():
                        if dsim >> d2 & 1:
                            u |= srcs
                    self.unions[ukey] = u
                out &= u
            self.matches[key] = out
        return out


def refine_rows(edges: tuple[tuple[EdgeT, ...], ...], rel: list[int]) -> list[int]:
    """Largest simulation contained in ``rel`` (rows are bit sets of simulators)."""
    n = len(edges)
    pred: list[set[int]] = [set() for _ in range(n)]
    for r, es in enumerate(edges):
        for _, _, d in es:
            pred[d].add(r)
    match = _Matcher(edges).matching
    comp = sccs(n, [[d for _, _, d in es] for es in edges])
    members: list[list[int]] = [[] for _ in range(max(comp, default=-1) + 1)]
    for q in range(n):
        if rel[q] & ~(1 << q):
            members[comp[q]].append(q)
    # a row already lies within the matches of every edge whose target's row has not
    # shrunk since: after the first pass only the edges to shrunk targets are redone
    dirty: dict[int, set[int]] = {}
    for todo in members:  # successors' SCCs have smaller indices
        for q in todo:
            row = rel[q]
            for letters, m, d in edges[q]:
                row &= match(letters, m, rel[d])
                if row == 1 << q:
                    break
            _update(q, row, rel, pred, comp, dirty)
        while dirty:
            q, targets = dirty.popitem()
            row = rel[q]
            for letters, m, d in edges[q]:
                if d in targets:
                    row &= match(letters, m, rel[d])
            _update(q, row, rel, pred, comp, dirty)
    return rel


def _update(
    q: int,
    row: int,
    rel: list[int],
    pred: list[set[int]],
    comp: list[int],
    dirty: dict[int, set[int]],
) -> None:
    """Store the row of ``q``; if it shrank, its predecessors in its SCC must redo their
    edges to ``q`` (those in SCCs above have not had their first pass yet)."""
    if row == rel[q]:
        return
    rel[q] = row
    c = comp[q]
    for p in pred[q]:
        if comp[p] == c and rel[p] & ~(1 << p):
            dirty.setdefault(p, set()).add(q)
