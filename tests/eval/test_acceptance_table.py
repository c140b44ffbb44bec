"""benchmarks/acceptance.py: issue 11's bars read off hand-made eval records."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[2]


def _script() -> ModuleType:
    path = ROOT / "benchmarks" / "acceptance.py"
    spec = importlib.util.spec_from_file_location("acceptance", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _rec(scenario: str, variant: str, cycles: list[int], *, person: int = 0, fault: int = 0,
         stall_s: float = 5.0, swap: bool | None = None) -> dict[str, Any]:
    meta: dict[str, Any] = {"family": scenario.split("-")[0]}
    if swap is not None:
        meta["swap"] = swap
    return {
        "scenario": scenario, "variant": variant, "meta": meta, "robots": len(cycles),
        "people": 1, "robot_hours": 0.05 * len(cycles), "error": None,
        "totals": {"collisions_by_kind": {"robot": 0, "person": person, "obstacle": 0},
                   "collisions_at_fault": fault, "trap_entries": 0, "stalled_s_max": stall_s},
        "per_robot": [{"name": f"robot{i}", "suffix_cycles": c, "stalled_s": stall_s,
                       "replans": 0, "first_cycle_s": 50.0 if c else None}
                      for i, c in enumerate(cycles)],
    }  # fmt: skip


def test_bars_are_read_on_the_scenarios_every_variant_ran(tmp_path: Path) -> None:
    acc = _script()
    recs = [
        _rec("corridor-0000", "nominal+noshield+nopeople", [2, 3]),
        _rec("corridor-0000", "nominal+noshield", [2, 3], person=10, fault=4),
        _rec("corridor-0000", "comm-free", [1, 0], person=1, stall_s=70.0, swap=True),
        _rec("corridor-0001", "nominal+noshield+nopeople", [0, 3]),  # robot0: no base cycle
        _rec("corridor-0001", "nominal+noshield", [0, 3], person=10),
        _rec("corridor-0001", "comm-free", [0, 2], person=1, swap=False),
        _rec("corridor-0002", "nominal+noshield+nopeople", [1]),  # comm-free did not run it
        _rec("corridor-0002", "nominal+noshield", [1], person=50),
    ]
    path = tmp_path / "episodes.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in recs))
    table = acc.markdown(acc.records(path))
    row = next(line for line in table.splitlines() if line.startswith("| corridor | comm-free"))
    # 2 of the 3 robots with a base cycle; 2 contacts in 0.2 robot-hours = 10/rh against
    # nominal's 100/rh on the same two scenarios (corridor-0002 left out): 10%
    assert row == ("| corridor | comm-free | 4 | 66.7% (2/3) | 10.0 (10.0%) | 0 | 0 | 0 "
                   "| 70.0 (70.0) |")
    assert acc.misses(acc.records(path)) == [
        "comm-free corridor-0000 robot1: stall 70.0 s, 0 replans; nominal's first cycle "
        "50.0 s; 2 robots, 1 people"]
    assert acc.main([str(tmp_path / "missing.jsonl")]) == 2
