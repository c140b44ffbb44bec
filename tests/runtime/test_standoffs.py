"""Closed-loop standoffs: two robots swap rooms through a one-cell corridor.

The geometry and tasks are seeded random (tests/support/corridors.py; the full seeded
batch is benchmarks/standoffs.py, figures in docs/benchmarks.md). Before the standoff
rule, comm-free robots stood off in front of each other in the corridor for the whole run.
"""

from __future__ import annotations

import pytest

from ltlfleet.runtime.setup import run_scenario
from support.corridors import corridor_swap, longest_still_s


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["comm-free", "local-comm"])
def test_corridor_swap_completes_without_standoff(strategy: str) -> None:
    sc = corridor_swap(34, strategy=strategy, duration_s=110.0)
    res = run_scenario(sc)
    assert res.collisions == 0
    for i, st in enumerate(res.stats):
        assert st.trap_entries == 0
        assert st.suffix_cycles >= 1, (st.name, st.visit_word)
        assert longest_still_s(res.trace.robots[:, i, :2], sc.dt_s) < 60.0
    if strategy == "comm-free":  # the swap was resolved by the rule, not by luck
        assert any(e.kind == "conflict" and "standoff" in e.detail for e in res.events)
