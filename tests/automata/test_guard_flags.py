"""The HOA property flags (``complete``, ``deterministic``) decided on truth tables equal
the cube-by-cube decision (``guard_io`` switches to tables up to ``_TABLE_ATOMS`` atoms)."""

from __future__ import annotations

import importlib
import random

from ltlfleet.automata.buchi import Buchi, Cube, Edge, Guard
from ltlfleet.automata.guard_io import is_complete, is_deterministic

_guard_io = importlib.import_module("ltlfleet.automata.guard_io")


def _random_buchi(rng: random.Random) -> Buchi:
    n_atoms = rng.randint(0, 4)
    n = rng.randint(1, 4)

    def cube() -> Cube:
        pos = neg = 0
        for i in range(n_atoms):
            r = rng.random()
            if r < 0.3:
                pos |= 1 << i
            elif r < 0.6:
                neg |= 1 << i
        return Cube(pos, neg)

    edges = tuple(
        tuple(
            Edge(Guard(tuple(cube() for _ in range(rng.randint(0, 3)))), rng.randrange(n))
            for _ in range(rng.randint(0, 4))
        )
        for _ in range(n)
    )
    initial = frozenset(rng.sample(range(n), rng.randint(0, min(2, n))))
    atoms = tuple(f"p{i}" for i in range(n_atoms))
    return Buchi(atoms, initial, frozenset(), edges, "")


def test_tables_and_cubes_give_the_same_flags() -> None:
    rng = random.Random(7)
    seen = set()
    for _ in range(1500):
        nba = _random_buchi(rng)
        tables = is_complete(nba), is_deterministic(nba)
        old, _guard_io._TABLE_ATOMS = _guard_io._TABLE_ATOMS, -1  # cubes only
        _guard_io._LAST.clear()  # the tables of the last automaton are kept
        try:
            cubes = is_complete(nba), is_deterministic(nba)
        finally:
            _guard_io._TABLE_ATOMS = old
            _guard_io._LAST.clear()
        assert tables == cubes, nba
        seen.add(tables)
    assert len(seen) == 4  # every combination of the two flags occurred
