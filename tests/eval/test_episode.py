"""The pure episode function, parallel runs and replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ltlfleet.cli.main import main
from ltlfleet.errors import ScenarioError
from ltlfleet.eval import EpisodeSpec, episode, parse_strategy, run_local, summarise

SPECS = [
    EpisodeSpec("grid", 0, 7, "nominal", 4.0),
    EpisodeSpec("corridor", 1, 7, "local-comm", 4.0),
    EpisodeSpec("rooms", 0, 7, "local-comm", 4.0, people=False),
]


def test_episode_is_a_function_of_its_spec() -> None:
    rec = episode(SPECS[0])
    assert rec["error"] is None
    assert rec == episode(SPECS[0])
    json.dumps(rec, allow_nan=False)  # JSON-able
    assert rec["robots"] == len(rec["per_robot"]) >= 2
    assert rec["spec"] == SPECS[0].to_dict()
    assert EpisodeSpec.from_dict(rec["spec"]) == SPECS[0]


def test_results_do_not_depend_on_the_number_of_workers() -> None:
    one = list(run_local(SPECS, workers=1))
    two = list(run_local(SPECS, workers=2))
    assert one == two
    assert [r["spec"]["family"] for r, _ in two] == ["grid", "corridor", "rooms"]
    assert two[2][0]["people"] == 0


def test_strategy_modifiers() -> None:
    assert parse_strategy("nominal+noshield+nopeople") == (
        "nominal", {"shield": False, "people": False})  # fmt: skip
    with pytest.raises(ScenarioError, match="unknown modifier"):
        parse_strategy("nominal+fast")
    with pytest.raises(ScenarioError, match="unknown strategy"):
        parse_strategy("orca")


def test_cli_batch_then_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ev"
    args = ["--episodes", "1", "--duration", "3", "--workers", "1", "--out", str(out), "--quiet"]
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
