"""``ltlfleet plan``: JSON per robot, the table, the plot, errors as one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ltlfleet.cli.main import main
from ltlfleet.logic import parse
from support.lasso import holds

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, object]:
    assert main(["plan", *args, "--json"]) == 0
    doc: dict[str, object] = json.loads(capsys.readouterr().out)
    return doc


def test_json_for_the_four_paper_tasks(capsys: pytest.CaptureFixture[str]) -> None:
    doc = run_json(capsys, str(EXAMPLES / "paper_four_tasks.yaml"))
    robots = doc["robots"]
    assert isinstance(robots, list) and [r["robot"] for r in robots] == [
        "rosie0", "rosie1", "rosie2", "rosie3",
    ]  # fmt: skip
    tasks = {
        "rosie0": "[]<> R8 && []<> R20",
        "rosie1": "[]<> R17 && []<> R21",
        "rosie2": "[]<> R22 && []<> R28",
        "rosie3": "[]<> R10 && []<> R11",
    }
    for r in robots:
        assert r["prefix"][-1] == r["suffix"][0]
        assert r["cost"] == pytest.approx(r["prefix_cost"] + 10.0 * r["suffix_cost"])
        word_pre = [frozenset({n}) for n in r["prefix"][:-1]]
        word_loop = [frozenset({n}) for n in r["suffix"]]
        assert holds(parse(tasks[r["robot"]]), word_pre, word_loop)
        assert r["trap_regions"] == []
    assert robots[0]["suffix_cost"] == pytest.approx(4.0)


def test_robot_filter_and_traps(capsys: pytest.CaptureFixture[str]) -> None:
    doc = run_json(capsys, str(EXAMPLES / "patrol_avoid_r15.yaml"), "--robot", "rosie0")
    robots = doc["robots"]
    assert isinstance(robots, list) and len(robots) == 1
    r = robots[0]
    assert r["trap_regions"] == ["R15"]
    assert "R15" not in r["prefix"] + r["suffix"]


def test_table_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "plan.png"
    assert main(["plan", str(EXAMPLES / "patrol_r8_r20.yaml"), "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "rosie0" in text and "46.00" in text
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_infeasible_task_exits_3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "s.yaml"
    p.write_text(
        "workspace: {grid: {rows: 5, cols: 6, cell_m: 1.0}, obstacles: [R15]}\n"
        "robots: [{name: rosie0, start: {x_m: 0.5, y_m: 0.5}, task: '[]<> R8 && []<> R15'}]\n"
    )
    assert main(["plan", str(p)]) == 3
    err = capsys.readouterr().err
    assert err.strip() == (
        "ltlfleet plan: error: robot rosie0: no accepting run — "
        "the task requires visiting R15, which is an obstacle"
    )


def test_bad_scenario_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "s.yaml"
    p.write_text("workspace: {grid: {rows: 5, cols: 6, cell_m: 1.0}}\nrobots: [{name: r}]\n")
    assert main(["plan", str(p)]) == 2
    assert "robots[0].start: required key is missing" in capsys.readouterr().err


def test_unknown_robot(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", str(EXAMPLES / "patrol_r8_r20.yaml"), "--robot", "nobody"]) == 2
    assert "no robot named 'nobody'" in capsys.readouterr().err
