"""exp2 (the paper's VI-A): two robots and a walking person under the comm-free MPC.

In closed loop at the file's own duration: no collision, both tasks satisfied, every
footprint clear of the person's, the MPC engaged by both the other robot and the person,
inputs within the robots' bounds. Shares its run with the docs test (paper_runs fixture).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest


@pytest.mark.slow
def test_exp2_is_collision_free_and_satisfies_both_tasks(paper_runs: Any) -> None:
    run = paper_runs("exp2")
    sc, res, rep = run.scenario, run.result, run.report
    assert sc.strategy == "comm-free" and len(sc.robots) == 2 and len(sc.people) == 1
    assert res.duration_s == pytest.approx(sc.duration_s)
    assert res.collisions == 0 and rep["totals"]["collisions"] == 0
    assert rep["totals"]["all_satisfied"]
    assert all(s.suffix_cycles >= 1 and s.trap_entries == 0 for s in res.stats)
    person = res.trace.people[:, 0]
    for i, spec in enumerate(sc.robots):
        gap = np.hypot(*(res.trace.robots[:, i, :2] - person).T).min()
        assert gap > spec.footprint_radius_m + sc.people[0].radius_m
        assert np.abs(res.trace.robots[:, i, 3]).max() <= spec.v_max_mps + 1e-9
        assert np.abs(res.trace.robots[:, i, 4]).max() <= spec.w_max_radps + 1e-9
    sensed = {e.detail.split("sensed ")[-1] for e in res.events if e.kind == "mpc_activation"}
    assert {"walker", "rosie0", "rosie1"} <= sensed
