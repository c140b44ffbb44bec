"""The shipped examples complete their tasks under the paper's reactive strategies.

Issue 11's bar for examples/: every robot's task satisfied within the example's own
``duration_s``, no at-fault contact, no obstacle contact, no trap entry, under
``local-comm`` and ``comm-free``. The five examples below run here (about 40 s of CPU);
``python benchmarks/examples.py`` runs all of them (docs/evaluation.md has its table).
"""

from __future__ import annotations

import pytest

from support.examples import EXAMPLES, meets_the_bar, run_example

CHEAP = ("ordered_visits", "patrol_avoid_r15", "patrol_r8_r20", "rooms_polygons",
         "warehouse_obstacles")  # fmt: skip


@pytest.mark.parametrize("strategy", ["local-comm", "comm-free"])
@pytest.mark.parametrize("name", CHEAP)
def test_example_meets_the_bar(name: str, strategy: str) -> None:
    row = run_example(EXAMPLES / f"{name}.yaml", strategy)
    assert meets_the_bar(row), row
