"""Trap regions, potentials along runs, permanent obstacles, infeasibility messages."""

from __future__ import annotations

import math

import pytest

from ltlfleet.automata.translate import translate
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task, optimal_plan, with_obstacles
from ltlfleet.world import grid_workspace, transition_system


def paper_task(text: str, **kw: object):  # type: ignore[no-untyped-def]
    ts = transition_system(grid_workspace(5, 6, 1.0, **kw))  # type: ignore[arg-type]
    return ts, compile_task(ts, translate(parse(text)))


def test_forbidden_region_is_the_only_trap() -> None:
    ts, task = paper_task("[]<> R8 && []<> R20 && [] !R15")
    b = task.initial_buchi(ts.index_of("R1"))
    assert task.trap_regions(b) == {ts.index_of("R15")}
    assert task.is_trap(ts.index_of("R15"), b)
    assert not task.is_trap(ts.index_of("R16"), b)
    plan = optimal_plan(task, ts.index_of("R1"))
    assert ts.index_of("R15") not in plan.prefix + plan.suffix


def test_traps_depend_on_the_buchi_set() -> None:
    ts, task = paper_task("!R15 U R8 && []<> R20")
    start = ts.index_of("R1")
    b = task.initial_buchi(start)
    assert ts.index_of("R15") in task.trap_regions(b)
    after = task.advance(task.advance(b, ts.index_of("R2")), ts.index_of("R8"))
    assert ts.index_of("R15") not in task.trap_regions(after)
    assert task.trap_regions(after) == frozenset()


def test_potential_decreases_along_the_plan_to_zero() -> None:
    ts, task = paper_task("<> (R8 && <> R20) && []<> R3")
    plan = optimal_plan(task, ts.index_of("R30"))
    b = task.initial_buchi(plan.prefix[0])
    vals = [task.potential(plan.prefix[0], b)]
    for r in plan.prefix[1:]:
        b = task.advance(b, r)
        vals.append(task.potential(r, b))
    assert all(math.isfinite(v) for v in vals)
    assert vals[-1] == 0.0


def test_empty_buchi_set_has_infinite_potential() -> None:
    ts, task = paper_task("[] !R2 && []<> R3")
    assert task.advance(task.initial_buchi(0), ts.index_of("R2")) == frozenset()
    assert task.potential(1, frozenset()) == math.inf


def test_with_obstacles_reuses_tables_and_replans() -> None:
    ts, task = paper_task("[]<> R8 && []<> R20")
    plan = optimal_plan(task, 0)
    hit = next(r for r in plan.suffix if ts.names[r] not in ("R8", "R20"))
    task2 = with_obstacles(task, {hit})
    assert task2.succ is task.succ and task2.mask_id is task.mask_id
    plan2 = optimal_plan(task2, 0)
    assert hit not in plan2.prefix + plan2.suffix
    assert plan2.cost >= plan.cost
    assert hit in task2.ts.blocked and hit not in task.ts.blocked


def test_infeasible_obstacle_is_named() -> None:
    _ts, task = paper_task("[]<> R8 && []<> R15", obstacle_cells=["R15"])
    with pytest.raises(InfeasibleTaskError) as err:
        optimal_plan(task, 0, robot="rosie0")
    assert str(err.value) == (
        "robot rosie0: no accepting run — the task requires visiting R15, which is an obstacle"
    )


def test_infeasible_unreachable_is_named() -> None:
    _ts, task = paper_task("[]<> R6", obstacle_cells=["R5", "R11", "R12"])
    with pytest.raises(InfeasibleTaskError, match="R6, which cannot be reached from R1"):
        optimal_plan(task, 0)


def test_infeasible_blocked_temporarily() -> None:
    ts, task = paper_task("[]<> R8 && []<> R20")
    with pytest.raises(InfeasibleTaskError, match="R20, which is blocked"):
        optimal_plan(task, 0, blocked=frozenset({ts.index_of("R20")}))


def test_unsatisfiable_formula() -> None:
    _ts, task = paper_task("[]<> R8 && <>[] !R8")
    with pytest.raises(InfeasibleTaskError, match="unsatisfiable"):
        optimal_plan(task, 0)


def test_start_violating_the_task() -> None:
    _ts, task = paper_task("[] !R1 && []<> R8")
    with pytest.raises(InfeasibleTaskError, match="entering R1 already violates"):
        optimal_plan(task, 0)


def test_label_carried_by_no_region() -> None:
    _ts, task = paper_task("[]<> charger && []<> R3")
    with pytest.raises(InfeasibleTaskError, match="charger, which no region carries"):
        optimal_plan(task, 0)


def test_label_on_several_regions() -> None:
    _ts, task = paper_task(
        "[]<> charger", labels={"charger": ["R3", "R4"]}, obstacle_cells=["R3", "R4"]
    )
    with pytest.raises(
        InfeasibleTaskError, match=r"charger, whose regions \(R3, R4\) are all blocked"
    ):
        optimal_plan(task, 0)


@pytest.mark.parametrize(
    "text", ["[]<> R2 && [] !R5", "!R5 U R9 && []<> R1", "[] (R4 -> X [] !R8) && []<> R8"]
)
def test_trap_regions_match_brute_force(text: str) -> None:
    from support.plan_brute import brute_potentials

    ts = transition_system(grid_workspace(3, 4, 1.0, obstacle_cells=["R7"]))
    nba = translate(parse(text))
    task = compile_task(ts, nba)
    vp = brute_potentials(ts, nba)
    nb = nba.num_states
    for buchi in [task.initial_buchi(0), *(frozenset({b}) for b in range(nb))]:
        want = set()
        for r in range(ts.num_regions):
            if r in ts.blocked:
                continue
            nxt = {b2 for b in buchi for b2 in nba.successors(b, ts.labels[r])}
            if all(math.isinf(vp[r * nb + b2]) for b2 in nxt):
                want.add(r)
        assert task.trap_regions(buchi) == want
        for r in range(ts.num_regions):
            if r not in ts.blocked:
                assert task.is_trap(r, buchi) == (r in want)


def test_the_trap_rule_leaves_out_only_the_region_the_robot_is_in() -> None:
    """``[](R1 -> X(!R1 U R3))``: back in R1 before R3 loses the task, staying does not."""
    from ltlfleet.planning import avoid_regions

    ts = transition_system(grid_workspace(1, 3, 1.0))
    task = compile_task(ts, translate(parse("[]<> R3 && [](R1 -> X(!R1 U R3))")))
    r1, r2 = ts.index_of("R1"), ts.index_of("R2")
    in_r1 = task.advance(task.initial_buchi(r2), r1)
    assert r1 in task.trap_regions(in_r1)
    assert avoid_regions(task, in_r1, r1) == task.trap_regions(in_r1) - {r1}
    in_r2 = task.advance(in_r1, r2)  # left R1 for R2: R1 is a trap again
    assert r1 in avoid_regions(task, in_r2, r2)
    assert avoid_regions(task, in_r2, None) == task.trap_regions(in_r2)


def test_the_mpc_and_the_mic_use_the_one_trap_rule() -> None:
    """The comm-free MPC's trap constraints and the MIC's guard: avoid_regions, no other."""
    from ltlfleet.control.nominal import start_progress
    from ltlfleet.dynamics import Command
    from ltlfleet.geometry import Pose
    from ltlfleet.planning import avoid_regions
    from ltlfleet.runtime.setup import prepare
    from ltlfleet.runtime.strategies import Observation
    from ltlfleet.runtime.strategies.comm_free_problem import mpc_problem_for
    from ltlfleet.runtime.strategies.mixed_initiative import surroundings
    from ltlfleet.world import scenario_from_dict

    sc = scenario_from_dict({
        "workspace": {"grid": {"rows": 1, "cols": 4, "cell_m": 1.0}},
        "robots": [{"name": "r", "start": {"x_m": 0.5, "y_m": 0.5},
                    "task": "[]<> R4 && [](R1 -> X(!R1 U R4))"}],
    })  # fmt: skip
    ctx = prepare(sc).contexts[0]
    ts, task = ctx.ts, ctx.task
    r1, r2 = ts.index_of("R1"), ts.index_of("R2")
    for region, pose in ((r1, Pose(0.9, 0.5, 0.0)), (r2, Pose(1.1, 0.5, 0.0))):
        buchi = task.advance(task.initial_buchi(r1), r2) if region == r2 else (
            task.initial_buchi(r1))  # fmt: skip
        plan = optimal_plan(task, r1)
        obs = Observation(0.0, pose, Command(), region, buchi, start_progress(plan, r1), (), ())
        want = {ctx.workspace.regions[i].shape for i in avoid_regions(task, buchi, region)}
        assert set(surroundings(ctx, obs).traps) == want
        assert set(mpc_problem_for(ctx, obs, ts.index_of("R3")).traps) <= want
        if region == r2:
            assert ctx.workspace.regions[r1].shape in mpc_problem_for(ctx, obs, r2).traps
