"""Conjunctions of ``G F`` literals built directly, without enumerating letters.

``G F b1 & ... & G F bn`` (each ``bi`` an atom or a negated atom, atoms distinct) is
the task of a robot patrolling ``n`` places. Its state-based Büchi automaton is the
counter construction: state ``W_i`` has seen ``b1 .. bi`` in the current round and
waits for ``b(i+1)``; on a letter it advances past every consecutive ``b`` that holds,
and entering the accepting state ``A`` closes a round (``A`` starts the next one,
like ``W_0``). That is ``n + 1`` states and ``O(n^2)`` edges whose guards are single
cubes, built in time polynomial in ``n`` where the tableau works over ``2**n``
letters (20 atoms: 21 states in milliseconds).

>>> from ltlfleet.logic import And, F, G, ap
>>> nba = gf_conjunction(And(*(G(F(ap(f"p{i}"))) for i in range(1, 21))))
>>> nba.num_states, len(nba.accepting)
(21, 1)
"""

from __future__ import annotations

import re

from ltlfleet.automata.buchi import Buchi, Cube, Edge, Guard
from ltlfleet.logic.formula import Formula, Op


def _natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    parts = re.split(r"(\d+)", name)
    return tuple((1, int(p)) if p.isdigit() else (0, p) for p in parts if p)


def _gf_literals(f: Formula) -> list[tuple[str, bool]] | None:
    """``[(atom, positive), ...]`` when ``f`` is a conjunction of G F literals."""
    parts = f.children if f.op is Op.AND else (f,)
    out: list[tuple[str, bool]] = []
    for p in parts:
        if p.op is not Op.G or p.children[0].op is not Op.F:
            return None
        lit = p.children[0].children[0]
        if lit.op is Op.AP:
            out.append((lit.name or "", True))
        elif lit.op is Op.NOT and lit.children[0].op is Op.AP:
            out.append((lit.children[0].name or "", False))
        else:
            return None
    if len({a for a, _ in out}) != len(out):
        return None
    return out


#: Below this many conjuncts the tableau builds the same number of states quickly, and
#: its automaton (and so every plan computed from it) is kept as it was.
MIN_CONJUNCTS = 11


def gf_conjunction(
    f: Formula,
    exclusive: tuple[tuple[str, ...], ...] = (),
    *,
    min_conjuncts: int = MIN_CONJUNCTS,
) -> Buchi | None:
    """The counter automaton of ``f`` if it is a conjunction of at least ``min_conjuncts``
    G F literals, else None.

    With ``exclusive`` groups, at most one atom of a group holds at a time; the counter
    automaton is exact on those words too (they are a subset of all words), so the
    groups do not change it.
    """
    del exclusive  # the construction is exact on every word
    lits = _gf_literals(f)
    if lits is None or len(lits) < min_conjuncts:
        return None
    lits.sort(key=lambda x: (_natural_key(x[0]), x[0]))
    atoms = tuple(a for a, _ in lits)
    n = len(lits)

    def holds(k: int, yes: bool) -> tuple[int, int]:
        bit = 1 << k
        return (bit, 0) if lits[k][1] == yes else (0, bit)

    def row(i: int) -> tuple[Edge, ...]:
        """Edges of a state that has seen b1..bi: to W_j (j < n) or to A (index 0)."""
        edges = []
        for j in range(i, n + 1):
            pos = neg = 0
            for k in range(i, j):
                p, q = holds(k, True)
                pos, neg = pos | p, neg | q
            if j < n:
                p, q = holds(j, False)
                pos, neg = pos | p, neg | q
            edges.append(Edge(Guard((Cube(pos, neg),)), 0 if j == n else j + 1))
        return tuple(edges)

    # state 0 is A (initial, accepting); state j + 1 is W_j
    edges = (row(0), *(row(i) for i in range(n)))
    return Buchi(atoms, frozenset({0}), frozenset({0}), edges, str(f))


def gf_small(f: Formula) -> Buchi | None:
    """The automaton the tableau pipeline builds for a conjunction of fewer than
    ``MIN_CONJUNCTS`` G F literals, built directly (None for any other formula).

    The tableau gives the same counter automaton, numbered its own way: the round goes
    through the conjuncts in the order of their keys (the order in which the tableau
    numbers their acceptance sets), state 0 is ``A`` (initial, accepting), state ``k``
    is ``W_(n-k)`` for ``k = 1..n``, each state's edges by target, and atoms (bits) in
    natural order. ``tests/automata/test_fairness_small.py`` checks that the HOA is
    byte for byte that of the pipeline on every polarity pattern of up to 5 conjuncts
    and on sampled ones up to 10 (and ``benchmarks/data/bench.ltl`` prints the same).
    """
    parts = f.children if f.op is Op.AND else (f,)
    if len(parts) >= MIN_CONJUNCTS:
        return None
    lits = _gf_literals(f)
    if lits is None:
        return None
    chain = [lit for _, lit in sorted(zip((p.key for p in parts), lits, strict=True))]
    natural = sorted((a for a, _ in lits), key=lambda a: (_natural_key(a), a))
    bit = {a: 1 << i for i, a in enumerate(natural)}
    n = len(chain)

    def row(i: int) -> tuple[Edge, ...]:
        """Edges of ``W_i`` (seen the first ``i`` of the chain): to A, then W_(n-1)..W_i."""
        edges = []
        pos = neg = 0
        cubes: list[tuple[int, int, int]] = []  # (dst, pos, neg)
        for j in range(i, n):
            a, yes = chain[j]
            fail = (pos, neg | bit[a]) if yes else (pos | bit[a], neg)
            cubes.append((n - j, *fail))
            pos, neg = (pos | bit[a], neg) if yes else (pos, neg | bit[a])
        cubes.append((0, pos, neg))
        for dst, p, q in sorted(cubes):
            edges.append(Edge(Guard((Cube(p, q),)), dst))
        return tuple(edges)

    edges = (row(0), *(row(n - k) for k in range(1, n + 1)))
    return Buchi(tuple(natural), frozenset({0}), frozenset({0}), edges, str(f))
