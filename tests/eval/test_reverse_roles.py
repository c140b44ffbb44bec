"""benchmarks/reverse_roles.py: the role of a reversing robot, and bad input."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType, SimpleNamespace
from typing import Any

from ltlfleet.runtime.strategies.comm_free_meeting import Meeting
from ltlfleet.runtime.strategies.comm_free_standoff import Standoff

ROOT = Path(__file__).resolve().parents[2]


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("reverse_roles",
                                                  ROOT / "benchmarks" / "reverse_roles.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _decision(standoff: Standoff, active: bool) -> Any:
    return SimpleNamespace(memory=SimpleNamespace(standoff=standoff, active=active))


def test_the_role_follows_the_latest_meeting_and_its_verdict_at_that_tick() -> None:
    role = _script()._role
    gives_first = Meeting("b", start_s=0.0, seen_s=9.0, even=True, odd=False)
    assert role(_decision(Standoff(meetings=(gives_first,)), True), 10.0) == "giver:mpc"
    later = Meeting("b", start_s=0.0, seen_s=44.0, even=True, odd=False)  # the clock's 2nd turn
    assert role(_decision(Standoff(meetings=(later,)), False), 45.0) == "keeper:nominal"
    assert role(_decision(Standoff(meetings=(gives_first,)), True), 12.5) == "no-meeting:mpc"
    backing = Standoff(refuge=3, meetings=(gives_first,))
    assert role(_decision(backing, True), 10.0) == "retreat"


def test_a_missing_scenario_file_is_named_and_exits_2(tmp_path: Path, capsys: Any) -> None:
    assert _script().main([str(tmp_path / "nope.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err
