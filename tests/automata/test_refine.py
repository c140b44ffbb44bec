"""The row-at-a-time simulation (``refine.refine_rows``) equals the pair-by-pair one.

``reduce`` switches to ``refine_rows`` above ``reduce.ROWS_STATES`` states; both must
compute the largest simulation (forward, and backward for reverse simulation), so the
translator's automata do not depend on which one ran. Random TGBAs and state-based
automata, of up to 24 states over 3 atoms, are checked both ways here, and against the
naive fixpoint in ``test_reduce``.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from contextlib import contextmanager

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.reduce import reverse_simulation, simulation
from ltlfleet.automata.tgba import Tgba

_reduce = importlib.import_module("ltlfleet.automata.reduce")
N_ATOMS = 3
FULL = LetterSpace(N_ATOMS).full


@contextmanager
def _rows_from(states: int) -> Iterator[None]:
    old = _reduce.ROWS_STATES
    _reduce.ROWS_STATES = states
    try:
        yield
    finally:
        _reduce.ROWS_STATES = old


@st.composite
def automata(draw: st.DrawFn) -> Tgba:
    n = draw(st.integers(1, 24))
    state_based = draw(st.booleans())
    k = 1 if state_based else draw(st.integers(0, 3))
    acc = frozenset(draw(st.sets(st.integers(0, n - 1)))) if state_based else frozenset()
    edges = []
    for q in range(n):
        es: dict[tuple[int, int], int] = {}
        for _ in range(draw(st.integers(0, 4))):
            marks = (1 if q in acc else 0) if state_based else draw(st.integers(0, (1 << k) - 1))
            # mostly nearby targets, so that there are SCCs of several states
            near = st.integers(max(0, q - 3), min(n - 1, q + 3))
            d = draw(st.one_of(near, st.integers(0, n - 1)))
            es[(d, marks)] = es.get((d, marks), 0) | draw(st.integers(1, FULL))
        edges.append(tuple((lt, m, d) for (d, m), lt in es.items()))
    return Tgba(N_ATOMS, k, 0, tuple(edges), state_based, acc)


@settings(max_examples=40, deadline=None)
@given(automata())
def test_rows_and_pairs_find_the_same_largest_simulation(aut: Tgba) -> None:
    with _rows_from(10**9):
        pairs = simulation(aut), reverse_simulation(aut)
    with _rows_from(0):
        rows = simulation(aut), reverse_simulation(aut)
    assert rows == pairs

