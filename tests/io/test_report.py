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
    "collisions_passive", "stalled_s", "event_counts", "initial_plan", "visit_word",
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
                                  "event_counts"}  # fmt: skip
    assert rep["totals"]["collisions_by_kind"] == {"robot": 0, "person": 0, "obstacle": 0}
    assert r["stalled_s"] < 20  # it drives its cycle: never long without progress
    path = write_report(rep, tmp_path / "deep" / "report.json")
    text = path.read_text()
    assert json.loads(text) == rep and text == report_json(rep) and text.endswith("}\n")


def test_infinite_and_tiny_numbers_are_written_safely() -> None:
    from ltlfleet.io.report import _num

    assert _num(float("inf")) is None and _num(float("nan")) is None
    assert _num(-1e-9) == 0.0 and str(_num(-1e-9)) == "0.0"
    assert _num(0.1234567891) == 0.123457
