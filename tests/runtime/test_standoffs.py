"""Closed-loop standoffs: two robots swap rooms through a one-cell corridor.

The geometry and tasks are seeded random (tests/support/corridors.py): each robot must
reach a cell in the other room, so they meet head-on in the corridor. Before the standoff
rule, comm-free robots stood off in front of each other there for the whole run. The
full seeded batch (cycles within 180 s) is benchmarks/standoffs.py, figures in
docs/benchmarks.md; CI runs one short episode per strategy.
"""

from __future__ import annotations

import pytest

from ltlfleet.runtime.setup import run_scenario
from support.corridors import corridor_swap, longest_still_s


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["comm-free", "local-comm"])
def test_corridor_swap_happens_without_standoff(strategy: str) -> None:
    sc = corridor_swap(34, strategy=strategy, duration_s=110.0)
    res = run_scenario(sc)
    assert res.collisions == 0
    for i, (robot, st) in enumerate(zip(sc.robots, res.stats, strict=True)):
        far = robot.task.split("[]<>")[1].split("&&")[0].strip()  # the cell across
        assert st.trap_entries == 0
        assert dict(st.visits).get(far, 0) >= 1, (st.name, far, st.visit_word)
        assert longest_still_s(res.trace.robots[:, i, :2], sc.dt_s) < 60.0
    if strategy == "comm-free":  # the swap was resolved by the rule, not by luck
        assert any(e.kind == "conflict" and "standoff" in e.detail for e in res.events)
