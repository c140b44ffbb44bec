"""One table of exit statuses (docs/exit-codes.md), the same for every command."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ltlfleet import errors
from ltlfleet.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "exit-codes.md"
PATROL = ROOT / "examples" / "patrol_r8_r20.yaml"
NET = {"sim": ["--listen", "tcp/127.0.0.1:1"], "agent": ["--robot", "r", "--connect",
                                                         "tcp/127.0.0.1:1"]}  # fmt: skip


def _documented() -> set[int]:
    table = DOC.read_text(encoding="utf-8").split("<!-- exit-codes -->")[1]
    table = table.split("<!-- /exit-codes -->")[0]
    return {int(s) for s in re.findall(r"^\| (\d+) \|", table, re.M)}


def _subclasses(cls: type) -> list[type]:
    return [cls, *(s for c in cls.__subclasses__() for s in _subclasses(c))]


def test_the_table_lists_exactly_the_constants() -> None:
    constants = {v for k, v in vars(errors).items() if k.startswith("EXIT_")}
    assert _documented() == constants


def test_every_error_class_exits_with_a_documented_status() -> None:
    for cls in _subclasses(errors.LtlfleetError):
        assert cls.exit_status in _documented(), cls


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse usage errors
        status = int(exc.code or 0)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return status, err


def _file_argv(command: str, target: Path) -> list[str]:
    if command == "translate":
        return ["translate", "-F", str(target)]
    if command == "eval":
        return ["eval", "--replay", str(target), "--quiet"]
    return [command, str(target), *NET.get(command, [])]


@pytest.mark.parametrize("command", ["plan", "run", "sim", "agent", "translate", "eval"])
def test_a_missing_file_or_a_directory_is_bad_input(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for target in (tmp_path / "nope.yaml", tmp_path):
        argv = _file_argv(command, target)
        status, err = _run(argv, capsys)
        assert status == errors.EXIT_BAD_INPUT, (argv, err)
        assert len(err.strip().splitlines()) == 1 and str(target) in err


@pytest.mark.parametrize("command", ["plan", "run", "sim", "agent", "eval"])
def test_budgets_and_bad_options_give_the_same_status_everywhere(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    base = _file_argv(command, PATROL)
    status, err = _run([*base, "--budget", "grid_cells=10"], capsys)
    assert status == errors.EXIT_BUDGET and "--budget grid_cells=N" in err
    status, err = _run([*base, "--budget", "nonsense=3"], capsys)
    assert status == errors.EXIT_BAD_INPUT and len(err.strip().splitlines()) == 1
    status, err = _run([*base, "--seed", "-1"], capsys)
    assert status == errors.EXIT_BAD_INPUT and "--seed" in err


@pytest.mark.parametrize("command", ["run", "sim"])
@pytest.mark.parametrize("duration", ["-5", "0", "nan", "inf", "1e300"])
def test_durations_outside_their_range_are_refused(
    command: str, duration: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status, err = _run([command, str(PATROL), *NET.get(command, []), "--duration", duration],
                       capsys)  # fmt: skip
    assert status == errors.EXIT_BAD_INPUT and "--duration" in err


def test_a_run_longer_than_the_tick_budget_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    status, err = _run(["run", str(PATROL), "--duration", "1e6", "--quiet"], capsys)
    assert status == errors.EXIT_BUDGET and "ticks" in err and "--budget ticks=N" in err


def test_an_infeasible_task_is_status_3_in_plan_and_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sc = tmp_path / "infeasible.yaml"
    sc.write_text(PATROL.read_text().replace('"[]<> R8 && []<> R20"', '"<> R8 && [] !R8"'))
    for command in ("plan", "run"):
        status, err = _run([command, str(sc), "--quiet", *(["--out", str(tmp_path)]
                            if command == "run" else [])], capsys)  # fmt: skip
        assert status == errors.EXIT_INFEASIBLE, err
