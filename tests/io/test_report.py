"""report.json: the documented schema, nulls for missing distances, deterministic text."""

from __future__ import annotations

import json
from pathlib import Path

from ltlfleet.io.report import SCHEMA, build_report, report_json, write_report
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.scenario import scenario_from_dict

ROBOT_KEYS = {
    "name", "task", "strategy", "satisfied", "suffix_cycles", "accepting_visits", "plan_laps",
    "visits", "replans",
    "min_dist_robot_m", "min_dist_human_m", "min_dist_obstacle_m", "max_abs_v", "max_abs_w",
    "trap_entries", "collisions", "collisions_by_kind", "collisions_at_fault",
    "collisions_passive", "stalled_s", "collisions_at_fault_by_kind", "first_cycle_s",
    "solver_failures", "tree_failures", "event_counts", "initial_plan", "visit_word",
}  # fmt: skip


def small() -> object:
    return scenario_from_dict(
        {
            "name": "small",
            "workspace": {"grid": {"rows": 3, "cols": 3, "cell_m": 1.0}, "obstacles": ["R5"]},
            "robots": [
                {"name": "a", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R3 && []<> R7"}
            ],
            "duration_s": 60,
        }
    )


def test_report_has_the_documented_keys_and_values(tmp_path: Path) -> None:
    sc = small()
    res = run_scenario(sc)  # type: ignore[arg-type]
    rep = build_report(res, sc)  # type: ignore[arg-type]
    assert rep["schema"] == SCHEMA and rep["scenario"] == "small"
    assert set(rep) == {"schema", "scenario", "seed", "duration_s", "dt_s", "robots", "people",
                        "totals", "events"}  # fmt: skip
    (r,) = rep["robots"]
    assert set(r) == ROBOT_KEYS
    assert r["min_dist_robot_m"] is None and r["min_dist_human_m"] is None  # nobody else
    assert 0.2 < r["min_dist_obstacle_m"] <= 0.5  # R5 is blocked: the robot goes round it
    assert r["visits"]["R1"] >= 1 and "R5" not in r["visits"]
    assert r["initial_plan"]["prefix"][0] == "R1"
    assert r["satisfied"] is True and r["suffix_cycles"] >= 1
    # one accepting visit per completed cycle, plus the one that ends the prefix
    assert r["suffix_cycles"] == r["accepting_visits"] - 1 == r["plan_laps"]
    assert set(rep["totals"]) == {"collisions", "collisions_by_kind", "collisions_at_fault",
                                  "collisions_at_fault_parties", "stalled_s_max",
                                  "replans_total", "trap_entries", "all_satisfied",
                                  "solver_failures", "tree_failures",
                                  "event_counts"}  # fmt: skip
    assert rep["totals"]["collisions_by_kind"] == {"robot": 0, "person": 0, "obstacle": 0}
    assert r["collisions_at_fault_by_kind"] == {"robot": 0, "person": 0, "obstacle": 0}
    assert r["solver_failures"] == r["tree_failures"] == 0  # nominal: no MPC, no tree
    _check_first_cycle(res, r)
    assert r["stalled_s"] < 20  # it drives its cycle: never long without progress
    path = write_report(rep, tmp_path / "deep" / "report.json")
    text = path.read_text()
    assert json.loads(text) == rep and text == report_json(rep) and text.endswith("}\n")


def _check_first_cycle(res: object, r: dict[str, object]) -> None:
    """At first_cycle_s the robot has just entered R3 or R7 (its accepting regions), with
    both visited before: the 3x3 grid's cells read off the trace, independently of metrics."""
    t = r["first_cycle_s"]
    assert isinstance(t, float) and 0 < t <= 60
    trace = res.trace  # type: ignore[attr-defined]
    cells = [int(y) * 3 + int(x) + 1 for x, y in trace.robots[:, 0, :2]]  # R1..R9, row by row
    k = int(abs(trace.times_s - t).argmin())
    assert cells[k] in (3, 7) and cells[k - 2] != cells[k]  # it entered it at about t
    assert {3, 7} <= set(cells[:k])  # both targets visited before: a whole cycle done


def test_infinite_and_tiny_numbers_are_written_safely() -> None:
    from ltlfleet.io.report import _num

    assert _num(float("inf")) is None and _num(float("nan")) is None
    assert _num(-1e-9) == 0.0 and str(_num(-1e-9)) == "0.0"
    assert _num(0.1234567891) == 0.123457


def test_solver_and_tree_failures_are_counted_from_events() -> None:
    from ltlfleet.io.report import _failures
    from ltlfleet.sim.events import TREE_NO_LEAF, TimedEvent

    events = (
        TimedEvent(1.0, "a", "solver_failure", "failed: ipopt: Infeasible_Problem_Detected"),
        TimedEvent(1.1, "a", "solver_failure", "failed: x"),
        TimedEvent(2.0, "b", "hold", f"{TREE_NO_LEAF} in 1 samples (...)"),
        TimedEvent(2.5, "b", "hold", "plan around the conflict infeasible: waiting"),
        TimedEvent(3.0, "b", "mpc_activation", "#1"),
    )
    assert _failures(events, "a") == (2, 0)
    assert _failures(events, "b") == (0, 1)
    assert _failures(events) == (2, 1)
