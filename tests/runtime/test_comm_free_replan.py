"""comm-free replans after a deviation keep heading where the robot was heading, among
equally good plans (runtime/strategies/comm_free_replan.py)."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

import numpy as np

from ltlfleet.control.nominal import start_progress
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Pose
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.planning import optimal_plan
from ltlfleet.runtime.setup import Prepared, prepare
from ltlfleet.runtime.strategies import Observation
from ltlfleet.runtime.strategies.comm_free import CommFreeStrategy
from ltlfleet.runtime.strategies.comm_free_replan import steady_plan
from ltlfleet.runtime.strategies.nominal import NominalStrategy

GRID = """
name: replan-unit
workspace:
  grid: {{rows: {rows}, cols: {cols}, cell_m: 1.0}}
  obstacles: [{blocked}]
connectivity: {conn}
robots:
  - name: a
    start: {{x_m: 0.5, y_m: 0.5, theta_rad: 0.0}}
    task: "{task}"
strategy: nominal
seed: 0
"""


@cache
def _prep(rows: int = 3, cols: int = 3, blocked: str = "", task: str = "[]<> R9 && []<> R1",
          conn: int = 4) -> Prepared:
    text = GRID.format(rows=rows, cols=cols, blocked=blocked, task=task, conn=conn)
    return prepare(parse_scenario_text(text))


def _first(plan_prefix: tuple[int, ...], suffix: tuple[int, ...]) -> int:
    return plan_prefix[1] if len(plan_prefix) > 1 else suffix[1 % len(suffix)]


def test_of_two_equally_short_routes_the_one_ahead_is_taken() -> None:
    ctx = _prep().contexts[0]
    ts, task = ctx.ts, ctx.task
    r5, r6, r8 = (ts.index_of(n) for n in ("R5", "R6", "R8"))
    buchi = task.advance(task.initial_buchi(ts.index_of("R1")), r5)
    fresh = optimal_plan(task, r5, buchi, gamma=ctx.gamma)
    for heading, want in ((0.0, r6), (math.pi / 2, r8)):  # facing R6, facing R8
        got = steady_plan(ctx, Pose(1.5, 1.5, heading), r5, buchi, fresh, None)
        assert _first(got.prefix, got.suffix) == want
        assert got.prefix[0] == r5 and math.isclose(got.cost, fresh.cost, abs_tol=1e-9)
    # the old target wins over the heading when it is as good
    got = steady_plan(ctx, Pose(1.5, 1.5, 0.0), r5, buchi, fresh, r8)
    assert _first(got.prefix, got.suffix) == r8


def test_the_strategy_replans_after_a_deviation_towards_the_way_it_faces() -> None:
    prep = _prep()
    ctx = prep.contexts[0]
    ts, task = ctx.ts, ctx.task
    r1, r5 = ts.index_of("R1"), ts.index_of("R5")
    buchi = task.advance(task.initial_buchi(r1), r5)
    strategy = CommFreeStrategy((), NominalStrategy())  # nothing sensed: no MPC needed
    for heading, want in ((0.0, "R6"), (math.pi / 2, "R8")):
        old = replace(start_progress(prep.plans[0], r1), deviated=True, here=r5)
        obs = Observation(5.0, Pose(1.5, 1.5, heading), Command(), r5, buchi, old, (), ())
        d = strategy.decide(ctx, obs, strategy.initial_memory())
        assert d.plan is not None
        assert ts.names[start_progress(d.plan, r5).target] == want


def test_a_steady_plan_is_optimal_on_random_grids() -> None:
    """Seeded random grids, tasks, regions, headings and old targets: the plan starts
    where the robot is, costs what the optimal plan costs, and takes the old target
    whenever some optimal plan's first move is the old target."""
    rng = np.random.default_rng(7)
    tasks = ("[]<> R{a} && []<> R{b}", "<> (R{a} && <> R{b})", "[]<> R{a} && [] !R{b}")
    checked = 0
    for _ in range(12):
        rows, cols = int(rng.integers(3, 6)), int(rng.integers(3, 6))
        n = rows * cols
        a, b, c = (int(x) + 1 for x in rng.choice(n, 3, replace=False))
        task_text = tasks[int(rng.integers(len(tasks)))].format(a=a, b=b)
        conn = int(rng.choice([4, 8]))
        prep = _prep(rows, cols, f"R{c}" if n > 9 else "", task_text, conn)
        ctx = prep.contexts[0]
        ts, task = ctx.ts, ctx.task
        for _ in range(6):
            region = int(rng.integers(n))
            if region in ctx.workspace.blocked:
                continue
            buchi = task.initial_buchi(region)
            if not task.potential(region, buchi) < math.inf:
                continue
            fresh = optimal_plan(task, region, buchi, gamma=ctx.gamma)
            nbrs = [int(i) for i in ts.neighbours(region) if int(i) != region]
            old = int(rng.choice(nbrs)) if nbrs else None
            cx, cy = ctx.centres[region].x_m, ctx.centres[region].y_m
            pose = Pose(cx, cy, float(rng.uniform(-math.pi, math.pi)))
            got = steady_plan(ctx, pose, region, buchi, fresh, old)
            assert got.prefix[0] == region
            assert math.isclose(got.cost, fresh.cost, rel_tol=1e-9, abs_tol=1e-9)
            via_old = optimal_plan(task, old, task.advance(buchi, old), gamma=ctx.gamma) \
                if old is not None and task.advance(buchi, old) and \
                task.potential(old, task.advance(buchi, old)) < math.inf else None
            ties = via_old is not None and math.isclose(
                ts.move_cost(region, old) + via_old.cost, fresh.cost, rel_tol=1e-9)
            if ties and len(fresh.prefix) + len(fresh.suffix) >= 3:
                assert _first(got.prefix, got.suffix) == old
            checked += 1
    assert checked >= 30
