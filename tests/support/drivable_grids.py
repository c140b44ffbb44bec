"""Seeded random grid scenarios for the drivable-plan checks (one robot, no people).

``random_grid_scenario(seed)`` draws a grid (4x4 to ``max_side`` square-ish), a few
blocked cells, labels ``a``, ``b``, ``c`` on random free cells, a task from the issue's
families, 4- or 8-connectivity and a start pose at a random free cell with a random
heading and offset. The scenario is feasible (checked by planning: the first draw that
plans is returned). Used by tests/runtime/test_drivable.py and benchmarks/drivable.py.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.world.scenario import Scenario, scenario_from_dict

TASKS = (
    "[]<> a && []<> b && [] !c",
    "<> (a && <> b) && [] !c",
    "[]<> a && [](a -> X(!a U b))",
    "<> a && [] !c",
    "[]<> a && []<> b && [](a -> X(!a U b)) && [] !c",
)


def _draw(rng: np.random.Generator, max_side: int, connectivity: int | None) -> dict[str, Any]:
    rows = int(rng.integers(4, max_side + 1))
    cols = int(rng.integers(4, max_side + 1))
    n = rows * cols
    cells = rng.permutation(n) + 1
    k_blocked = int(rng.integers(0, max(1, n // 8) + 1))
    blocked = [f"R{c}" for c in cells[:k_blocked]]
    free = [int(c) for c in cells[k_blocked:]]
    na, nb, nc = (int(x) for x in rng.integers(1, 3, size=3))
    a = free[0:na]
    b = free[na : na + nb]
    c = free[na + nb : na + nb + nc]
    start = free[na + nb + nc]
    r, q = divmod(start - 1, cols)
    off = rng.uniform(-0.25, 0.25, size=2)
    conn = int(rng.choice([4, 8])) if connectivity is None else connectivity
    return {
        "name": "drivable",
        "workspace": {
            "grid": {"rows": rows, "cols": cols, "cell_m": 1.0},
            "labels": {
                "a": [f"R{x}" for x in a],
                "b": [f"R{x}" for x in b],
                "c": [f"R{x}" for x in c],
            },
            "obstacles": blocked,
        },
        "robots": [
            {
                "name": "r0",
                "start": {
                    "x_m": q + 0.5 + float(off[0]),
                    "y_m": r + 0.5 + float(off[1]),
                    "theta_rad": float(rng.uniform(-np.pi, np.pi)),
                },
                "task": str(rng.choice(TASKS)),
            }
        ],
        "strategy": "nominal",
        "connectivity": conn,
        "duration_s": 60,
        "dt_s": 0.1,
        "seed": 0,
    }


def random_grid_scenario(
    seed: int, *, max_side: int = 7, connectivity: int | None = None
) -> Scenario:
    """A feasible random one-robot grid scenario for ``seed`` (see the module docstring)."""
    from ltlfleet.runtime.setup import prepare

    rng = np.random.default_rng([seed, 11])
    for _ in range(100):
        data = _draw(rng, max_side, connectivity)
        sc = scenario_from_dict(data)
        try:
            prepare(sc)
        except InfeasibleTaskError:
            continue
        return sc
    raise AssertionError(f"no feasible scenario drawn for seed {seed}")
