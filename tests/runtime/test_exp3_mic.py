"""exp3 (the paper's human-in-the-loop experiment) and its trap variant, in closed loop.

Zero collisions and trap entries in exp3; in the trap variant, zero at-fault, robot and
obstacle contacts and trap entries (its driver pushes rosie1 at the walking operator, who
may walk into it: docs/mic.md, assumption 3). The driven robot is marked human-driven
exactly while the person holds it; after the handback every robot still visits both regions of its
``[]<> a && []<> b`` task, i.e. completes a suffix cycle. Slow (the MPC drives): ~30 s.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ltlfleet.geometry import Point, distance_point_shape
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.runner import RunResult

ROOT = Path(__file__).resolve().parents[2]
EXP3 = ROOT / "examples" / "paper" / "exp3_human_in_the_loop.yaml"
TRAP_VARIANT = ROOT / "examples" / "human_in_the_loop_trap.yaml"


def _regions_after(res: RunResult, robot: int, t0_s: float) -> set[str]:
    ws = res.model.workspace
    times = res.trace.times_s
    out = set()
    for x, y in res.trace.robots[times > t0_s, robot, :2]:
        i = ws.region_index_at(Point(float(x), float(y)))
        if i is not None:
            out.add(ws.regions[i].name)
    return out


def goal_atoms(task: str, atoms: set[str]) -> set[str]:
    """The atoms of ``task`` that it never negates (its goals): ``!R1`` does not negate R16.

    >>> sorted(goal_atoms("[]<> R1 && []<> R16 && [] !R1", {"R1", "R16"}))
    ['R16']
    """
    return {a for a in atoms if not re.search(rf"!\s*{re.escape(a)}(?![A-Za-z0-9_])", task)}


def test_goal_filter_matches_whole_atoms() -> None:
    assert goal_atoms("[]<> R1 && [] !R16", {"R1", "R16"}) == {"R1"}
    assert goal_atoms("[]<> R16 && [] ! R1", {"R1", "R16"}) == {"R16"}


def _check(run: Any, *, passive_person_contacts: bool = False) -> RunResult:
    sc, res = run.scenario, run.result
    totals = res.collision_totals
    assert totals.at_fault == 0 and all(s.trap_entries == 0 for s in res.stats)
    if passive_person_contacts:
        assert dict(totals.by_kind)["robot"] == 0 and dict(totals.by_kind)["obstacle"] == 0
    else:
        assert res.collisions == 0 and all(s.collisions == 0 for s in res.stats)
    driven = res.trace.human_driven
    names = [r.name for r in sc.robots]
    i = names.index("rosie1")
    on = res.trace.times_s[driven[:, i]]
    assert on.min() == pytest.approx(60.0)
    handback = float(on.max())
    assert not driven[:, [j for j in range(len(names)) if j != i]].any()
    kinds = [e.kind for e in res.events if e.robot == "rosie1"]
    assert "takeover" in kinds and "handback" in kinds and "veto" in kinds
    for j, spec in enumerate(sc.robots):
        atoms = sc.task_formula(j).atoms()
        # the tasks say G F a & G F b (plus safety): a suffix cycle visits both
        assert atoms & {"R8", "R20", "R22", "R28", "R10", "R11"}
        goals = goal_atoms(spec.task, set(atoms))
        assert goals <= _regions_after(res, j, handback), spec.name
    return res


def test_exp3_leaves_time_for_suffix_cycles_after_the_handback() -> None:
    """The file's own duration (what ``ltlfleet run`` uses) must leave the robots time
    after the person lets go: at 150 s only ~47 s remained, too little for Rosie 0's long
    cycle with the MPC detours; 200 s leaves ~98 s."""
    sc = load_scenario(EXP3)
    let_go_s = max(row.time_s for h in sc.human_inputs for row in h.entries if not row.takeover)
    assert let_go_s == pytest.approx(102.0)
    assert sc.duration_s == 200.0
    assert sc.duration_s - let_go_s >= 90.0


@pytest.mark.slow
def test_exp3_is_safe_and_every_task_goes_on_after_the_takeover(paper_runs: Any) -> None:
    _check(paper_runs("exp3"))  # the file as `ltlfleet run` runs it (shared with the docs test)


@pytest.mark.slow
def test_exp3_trap_variant_never_enters_the_forbidden_cell(paper_runs: Any) -> None:
    assert load_scenario(TRAP_VARIANT).duration_s == 200.0
    res = _check(paper_runs("exp3_trap"), passive_person_contacts=True)
    r16 = res.model.workspace.regions[res.model.workspace.index_of("R16")].shape
    names = [r.name for r in res.model.robots]
    xy = res.trace.robots[:, names.index("rosie1"), :2]
    gaps = np.array([distance_point_shape(Point(float(x), float(y)), r16) for x, y in xy])
    assert gaps.min() > 0.0  # never in R16
    # d_s (0.15 m) off R16, except while the operator is within rosie1's sensing radius:
    # the shield may then use the margin to get out of their way (docs/mic.md)
    near = np.hypot(*(res.trace.people[:, 0, :] - xy).T) < 0.8
    assert (gaps[~near] >= 0.15 - 1e-6).all()
