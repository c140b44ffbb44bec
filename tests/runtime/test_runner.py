"""The in-process runner, nominal strategy: tasks done, deterministic, bounded, exact routes."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ltlfleet.control.nominal import start_progress
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.io.report import build_report, report_json
from ltlfleet.logic import parse
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.world.scenario import Scenario, scenario_from_dict
from support.lasso import holds


def scenario(robots: list[dict[str, Any]], **extra: Any) -> Scenario:
    data: dict[str, Any] = {
        "name": "t",
        "workspace": {"grid": {"rows": 5, "cols": 6, "cell_m": 1.0}},
        "robots": robots,
        "duration_s": 150,
        "dt_s": 0.1,
    }
    data.update(extra)
    return scenario_from_dict(data)


APART = [  # routes that never come within 1 m of each other
    {"name": "rosie0", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R8 && []<> R20"},
    {"name": "rosie1", "start": {"x_m": 5.5, "y_m": 4.5, "theta_rad": 3.1},
     "task": "[]<> R17 && []<> R21 && [] !R16"},
    {"name": "rosie2", "start": {"x_m": 5.5, "y_m": 0.5, "theta_rad": 1.5},
     "task": "[]<> (R6 && X (!R6 U R12)) && []<> R5"},
]  # fmt: skip


@pytest.fixture(scope="module")
def apart_run() -> tuple[Scenario, Any]:
    sc = scenario(APART)
    return sc, run_scenario(sc)


def lasso_of(word: tuple[int, ...], cycle: tuple[int, ...]) -> tuple[int, int]:
    """The first m from which word[m:] runs around ``cycle`` at least twice, and len(cycle)."""
    n = len(cycle)
    for m in range(len(word)):
        tail = word[m:]
        if len(tail) >= 2 * n and all(r == cycle[k % n] for k, r in enumerate(tail)):
            return m, n
    raise AssertionError(f"visits {word} never settle on the cycle {cycle}")


def test_every_robot_completes_cycles_and_its_visits_satisfy_its_task(apart_run: Any) -> None:
    sc, res = apart_run
    ws = sc.workspace_model()
    assert res.collisions == 0
    for i, stats in enumerate(res.stats):
        assert stats.satisfied and stats.suffix_cycles >= 2 and stats.trap_entries == 0
        assert stats.replans == 0
        # following its plan exactly, ground-truth cycles and plan laps agree
        assert stats.suffix_cycles == stats.plan_laps == stats.accepting_visits - 1
        prog = start_progress(res.plans[i], stats.visit_word[0])
        m, _ = lasso_of(stats.visit_word, prog.cycle)
        labels = [ws.regions[r].labels for r in stats.visit_word]
        loop = [ws.regions[r].labels for r in prog.cycle]
        f = parse(sc.robots[i].task)
        assert holds(f, labels[:m], loop), (stats.name, stats.visit_word)


def test_robots_visit_exactly_the_planned_regions_in_order(apart_run: Any) -> None:
    """No region is ever cut through: the region sequence is the plan's route."""
    _, res = apart_run
    for i, stats in enumerate(res.stats):
        prog = start_progress(res.plans[i], stats.visit_word[0])
        route = [stats.visit_word[0], *prog.prefix]
        while len(route) < len(stats.visit_word):
            route += prog.cycle
        assert list(stats.visit_word) == route[: len(stats.visit_word)]


def test_inputs_never_exceed_the_bounds(apart_run: Any) -> None:
    sc, res = apart_run
    for i, spec in enumerate(sc.robots):
        v = res.trace.robots[:, i, 3]
        w = res.trace.robots[:, i, 4]
        assert abs(v).max() <= spec.v_max_mps and abs(w).max() <= spec.w_max_radps
        assert res.stats[i].max_abs_v <= spec.v_max_mps
        assert res.stats[i].max_abs_w <= spec.w_max_radps
        assert res.stats[i].max_abs_v > 0.3  # it did drive


def test_the_trace_moves_at_most_v_max_per_tick(apart_run: Any) -> None:
    _, res = apart_run
    xy = res.trace.robots[:, :, 0:2]
    step = (xy[1:] - xy[:-1]) ** 2
    assert math.sqrt(step.sum(axis=2).max()) <= 0.35 * 0.1 + 1e-12


WALKER = {
    "name": "walker",
    "motion": {"kind": "random-walk", "start": [3.0, 2.5], "speed_mps": 0.4},
}


def test_same_seed_same_report_byte_for_byte() -> None:
    sc = scenario(APART[:2], people=[WALKER], duration_s=40)
    a = report_json(build_report(run_scenario(sc, seed=5), sc))
    b = report_json(build_report(run_scenario(sc, seed=5), sc))
    c = report_json(build_report(run_scenario(sc, seed=6), sc))
    assert a == b
    assert a != c  # the walker walks differently


def test_head_on_robots_collide_under_the_nominal_controller_and_it_is_counted() -> None:
    sc = scenario(
        [
            {"name": "a", "start": {"x_m": 0.5, "y_m": 2.5}, "task": "[]<> R18 && []<> R13"},
            {"name": "b", "start": {"x_m": 5.5, "y_m": 2.5, "theta_rad": 3.14159},
             "task": "[]<> R13 && []<> R18"},
        ],
        duration_s=30,
        shield={"enabled": False},  # the unshielded controller (the shield stops them)
    )
    res = run_scenario(sc)
    hits = [e for e in res.events if e.kind == "collision"]
    assert res.collisions == len(hits) >= 1
    assert res.stats[0].min_dist_robot_m < 0.4  # footprints of 0.15 m overlap
    # one contact episode is one collision, not one per tick
    assert res.collisions < 10


def test_strategy_override_and_unknown_strategy() -> None:
    sc = scenario(APART[:1], duration_s=5)
    prep = prepare(sc, strategy="nominal")
    assert prep.strategy_names == ("nominal",)
    from ltlfleet.errors import ScenarioError

    with pytest.raises(ScenarioError, match="unknown strategy"):
        prepare(sc, strategy="teleport")


def test_a_pushed_robot_replans_from_where_it_is() -> None:
    sc = scenario(APART[:1], duration_s=120)
    prep = prepare(sc)
    res0 = run_scenario(sc, prepared=prep)
    # Start the robot two cells off its planned first move: the plan from R1 is kept,
    # but the robot stands in R3, so the strategy sees a deviation and replans.
    from ltlfleet.geometry import Pose

    moved = replace(prep.model.robots[0], start=Pose(2.5, 0.5, 0.0))
    model = replace(prep.model, robots=(moved,))
    from ltlfleet.runtime.runner import run

    res = run(model, prep.contexts, prep.plans, prep.strategies, duration_s=120, seed=0)
    assert res0.stats[0].replans == 0
    assert res.stats[0].replans >= 1
    assert any(e.kind == "deviation" for e in res.events)
    assert res.stats[0].satisfied and res.stats[0].suffix_cycles >= 1


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    st.lists(st.integers(1, 16), min_size=4, max_size=4, unique=True),
    st.floats(-3.1, 3.1),
    st.booleans(),
)
def test_random_patrols_on_a_small_grid_satisfy_their_tasks(
    cells: list[int], heading: float, ordered: bool
) -> None:
    start, a, b, avoid = cells
    x, y = (start - 1) % 4 + 0.5, (start - 1) // 4 + 0.5
    task = (
        f"[]<> (R{a} && X (!R{a} U R{b})) && [] !R{avoid}"
        if ordered
        else f"[]<> R{a} && []<> R{b} && [] !R{avoid}"
    )
    sc = scenario_from_dict(
        {
            "workspace": {"grid": {"rows": 4, "cols": 4, "cell_m": 1.0}},
            "robots": [
                {"name": "r", "start": {"x_m": x, "y_m": y, "theta_rad": heading}, "task": task}
            ],
            "duration_s": 240,
        }
    )
    try:
        res = run_scenario(sc)
    except InfeasibleTaskError:
        assume(False)
        return
    (stats,) = res.stats
    assert stats.trap_entries == 0 and res.collisions == 0 and stats.suffix_cycles >= 2
    prog = start_progress(res.plans[0], stats.visit_word[0])
    m, _ = lasso_of(stats.visit_word, prog.cycle)
    ws = sc.workspace_model()
    labels = [ws.regions[r].labels for r in stats.visit_word]
    loop = [ws.regions[r].labels for r in prog.cycle]
    assert holds(parse(task), labels[:m], loop), (task, stats.visit_word)
    assert avoid - 1 not in stats.visit_word
