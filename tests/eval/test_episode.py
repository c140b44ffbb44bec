"""The pure episode function, parallel runs and replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ltlfleet.cli.main import main
from ltlfleet.errors import ScenarioError
from ltlfleet.eval import EpisodeSpec, episode, parse_strategy, run_local, summarise

SPECS = [
    EpisodeSpec("grid", 0, 7, "nominal", 3.0),
    EpisodeSpec("corridor", 1, 7, "local-comm", 3.0),
    EpisodeSpec("rooms", 0, 7, "local-comm", 3.0, people=False),
]


def test_episode_is_a_function_of_its_spec() -> None:
    rec = episode(SPECS[0])
    assert rec["error"] is None
    assert rec == episode(SPECS[0])
    json.dumps(rec, allow_nan=False)  # JSON-able
    assert rec["robots"] == len(rec["per_robot"]) >= 2
    assert rec["spec"] == SPECS[0].to_dict()
    assert EpisodeSpec.from_dict(rec["spec"]) == SPECS[0]


def _consistent(rec: dict[str, object]) -> None:
    """The count identities docs/report.md states."""
    tot = rec["totals"]
    assert isinstance(tot, dict)
    assert sum(tot["collisions_by_kind"].values()) == tot["collisions"]
    assert tot["collisions_at_fault"] <= tot["collisions"]
    robots = rec["per_robot"]
    assert isinstance(robots, list)
    assert sum(r["collisions_at_fault"] for r in robots) == tot["collisions_at_fault_parties"]
    for r in robots:
        assert r["collisions_at_fault"] + r["collisions_passive"] == r["collisions"]
        assert sum(r["collisions_by_kind"].values()) == r["collisions"]
        fault = r["collisions_at_fault_by_kind"]
        assert sum(fault.values()) == r["collisions_at_fault"]
        assert all(fault[k] <= r["collisions_by_kind"][k] for k in fault)
        assert (r["first_cycle_s"] is None) == (r["suffix_cycles"] == 0)
        assert r["satisfied"] == (r["suffix_cycles"] >= 1 and r["trap_entries"] == 0)


def test_results_do_not_depend_on_the_number_of_workers() -> None:
    one = list(run_local(SPECS, workers=1))
    two = list(run_local(SPECS, workers=2))
    assert one == two
    for rec, _ in one:
        _consistent(rec)
    assert [r["spec"]["family"] for r, _ in two] == ["grid", "corridor", "rooms"]
    assert two[2][0]["people"] == 0


def test_strategy_modifiers() -> None:
    assert parse_strategy("nominal+noshield+nopeople") == (
        "nominal", {"shield": False, "people": False})  # fmt: skip
    with pytest.raises(ScenarioError, match="unknown modifier"):
        parse_strategy("nominal+fast")
    with pytest.raises(ScenarioError, match="unknown strategy"):
        parse_strategy("rvo")


def test_cli_batch_then_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ev"
    args = ["--episodes", "1", "--duration", "2", "--workers", "1", "--out", str(out), "--quiet"]
    status = main(["eval", "--families", "grid,hil", "--strategies", "nominal", *args])
    assert status == 0
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == 2
    first = json.loads(lines[0])
    rows = json.loads((out / "summary.json").read_text())["rows"]
    assert [r["family"] for r in rows] == ["grid", "hil"] and rows == summarise(
        json.loads(x) for x in lines
    )
    capsys.readouterr()
    assert main(["eval", "--replay", str(out / first["scenario_file"]), "--quiet"]) == 0
    replayed = json.loads(capsys.readouterr().out)
    replayed["scenario_file"] = first["scenario_file"]
    assert replayed == first
    # the kept file is an ordinary scenario too
    assert main(["run", str(out / first["scenario_file"]), "--quiet", "--duration", "1",
                 "--out", str(tmp_path / "run")]) == 0  # fmt: skip


def test_cli_rejects_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", "--families", "mazes", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "unknown family 'mazes'" in err and "Traceback" not in err
    assert main(["eval", "--strategies", "nominal+x", "--quiet"]) == 2
    assert main(["eval", "--replay", "/nonexistent.yaml", "--quiet"]) == 2
    for bad in (["--duration", "nan"], ["--episodes", "0"], ["--workers", "x"]):
        with pytest.raises(SystemExit) as exc:
            main(["eval", *bad, "--quiet"])
        assert exc.value.code == 2


def test_summary_compares_with_the_baseline_on_the_same_scenarios() -> None:
    def rec(variant: str, index: int, cycles: list[int]) -> dict[str, object]:
        robots = [{"name": f"r{i}", "suffix_cycles": c, "satisfied": c > 0, "stalled_s": 1.0}
                  for i, c in enumerate(cycles)]  # fmt: skip
        totals = {"trap_entries": 0, "collisions": 0, "replans_total": 0,
                  "collisions_by_kind": {"robot": 0, "person": 0, "obstacle": 0},
                  "collisions_at_fault": 0}  # fmt: skip
        return {"spec": {"family": "grid", "index": index}, "variant": variant, "error": None,
                "totals": totals, "per_robot": robots, "robot_hours": 0.1}  # fmt: skip

    records = [
        rec("local-comm", 0, [1, 0, 2]), rec("nominal+nopeople", 0, [1, 1, 0]),
        rec("local-comm", 1, [0, 0]), rec("nominal+nopeople", 1, [0, 3]),
    ]  # fmt: skip
    rows = {r["variant"]: r for r in summarise(records)}
    # baseline completions: r0, r1 in scenario 0, r1 in scenario 1; local-comm: only r0
    assert rows["local-comm"]["cycle_pct_vs_baseline"] == round(100 / 3, 1)
    assert rows["local-comm"]["cycle_pct"] == 40.0
    assert rows["nominal+nopeople"]["cycle_pct_vs_baseline"] == 100.0
