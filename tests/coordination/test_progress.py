"""The priority quantity of local-comm falls with every region entered along the plan.

docs/coordination.md's no-deadlock argument needs it: the robot on top of a conflict
keeps its plan, so its key can only fall until it reaches an accepting visit. V_P does
not have this property (the counterexample below); the remaining plan cost has, which
the seeded random property test checks on the plans the robots really follow.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ltlfleet.automata.translate import translate
from ltlfleet.control.nominal import PlanProgress, advance_progress, start_progress
from ltlfleet.coordination.progress import remaining_plan_cost_m
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.logic.parser import parse
from ltlfleet.planning import Plan, Task, compile_task, optimal_plan
from ltlfleet.world import grid_workspace, transition_system


def _task(rows: int, cols: int, formula: str, labels: dict[str, list[str]],
          blocked: tuple[str, ...] = (), connectivity: int = 4) -> Task:
    ws = grid_workspace(rows, cols, 1.0, labels=labels, obstacle_cells=blocked)
    ts = transition_system(ws, connectivity=connectivity)  # type: ignore[arg-type]
    return compile_task(ts, translate(parse(formula)))


def _walk(task: Task, plan: Plan, moves: int) -> list[tuple[PlanProgress, int, frozenset[int]]]:
    """(progress, region, Büchi set) after each of ``moves`` route moves, start first."""
    region = plan.start
    buchi = task.initial_buchi(region)
    prog = start_progress(plan, region)
    out = [(prog, region, buchi)]
    for _ in range(moves):
        region = prog.target
        buchi = task.advance(buchi, region)
        prog = advance_progress(prog, region)
        out.append((prog, region, buchi))
    return out


def test_v_p_rises_along_the_optimal_prefix_but_the_plan_cost_falls() -> None:
    """The issue's counterexample: 1x14 grid, GF a && GF b, a on R3/R13, b on R1/R14."""
    task = _task(1, 14, "GF a && GF b", {"a": ["R3", "R13"], "b": ["R1", "R14"]})
    plan = optimal_plan(task, 5)  # start R6
    steps = _walk(task, plan, len(plan.prefix) - 1)
    v_p = [task.potential(r, b) for _, r, b in steps]
    assert any(b > a for a, b in itertools.pairwise(v_p))  # V_P is not monotone
    cost = [remaining_plan_cost_m(p, task.ts) for p, _, _ in steps]
    assert all(b < a for a, b in itertools.pairwise(cost[:-1]))
    assert cost[-2] == pytest.approx(task.ts.move_cost(steps[-2][1], steps[-1][1]))


FORMULAS = ("GF a && GF b", "GF a && GF b && G !c", "F (a && F b) && G !c",
            "GF a && G (a -> X (!a U b))", "GF (a && F c)")


def _random_case(rng: np.random.Generator) -> tuple[Task, int] | None:
    rows, cols = int(rng.integers(3, 9)), int(rng.integers(3, 9))
    n = rows * cols
    cells = [f"R{k}" for k in range(1, n + 1)]
    picks = rng.permutation(n)
    blocked = tuple(cells[i] for i in picks[: int(rng.integers(0, n // 6 + 1))])
    rest = [cells[i] for i in picks[len(blocked):]]
    labels = {atom: [str(c) for c in rng.choice(rest, size=int(rng.integers(1, 3)),
                                                  replace=False)] for atom in "abc"}
    formula = FORMULAS[int(rng.integers(len(FORMULAS)))]
    task = _task(rows, cols, formula, labels, blocked, int(rng.choice([4, 8])))
    start = task.ts.index_of(rest[-1])
    try:
        optimal_plan(task, start)
    except InfeasibleTaskError:
        return None
    return task, start


def test_plan_cost_falls_with_every_region_entered_on_random_grids() -> None:
    """Seeded random grids, tasks and starts: between accepting visits the remaining plan
    cost falls by exactly the cost of each move (so strictly); it only rises on arrival
    at the plan's accepting region, and never exceeds prefix + one lap."""
    rng = np.random.default_rng(20261217)
    checked = 0
    while checked < 40:
        case = _random_case(rng)
        if case is None:
            continue
        task, start = case
        plan = optimal_plan(task, start)
        steps = _walk(task, plan, len(plan.prefix) + 2 * len(plan.suffix))
        bound = plan.prefix_cost + plan.suffix_cost + 1e-9
        for (p0, r0, _), (p1, r1, b1) in itertools.pairwise(steps):
            c0 = remaining_plan_cost_m(p0, task.ts)
            c1 = remaining_plan_cost_m(p1, task.ts)
            assert c1 <= bound
            if r0 == r1:  # a one-region cycle: the robot stays, nothing to fall
                assert c0 == c1 == 0.0
            elif r1 == plan.suffix[0] and (p1.laps > p0.laps or p1.in_suffix != p0.in_suffix):
                assert task.potential(r1, b1) == 0.0  # an accepting visit: task progress
            else:
                assert c1 == pytest.approx(c0 - task.ts.move_cost(r0, r1))
                assert c1 < c0
        checked += 1
