"""benchmarks/pace.py: ratios, cycles and delays against nominal, read off hand-made records."""

from __future__ import annotations

import importlib.util
import json
import math
import statistics
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[2]


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("pace", ROOT / "benchmarks" / "pace.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _rec(scenario: str, variant: str, firsts: list[float | None], swap: bool) -> dict[str, Any]:
    return {"id": f"{scenario}-{variant}", "scenario": scenario, "variant": variant,
            "meta": {"family": scenario.split("-")[0], "swap": swap}, "error": None,
            "per_robot": [{"name": f"robot{i}", "first_cycle_s": f}
                          for i, f in enumerate(firsts)]}  # fmt: skip


def _write(path: Path, recs: list[dict[str, Any]]) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in recs))
    return path


def test_delays_count_a_miss_at_miss_s_and_swaps_apart(tmp_path: Path) -> None:
    pace = _script()
    base = "nominal+noshield+nopeople"
    recs = [
        _rec("corridor-0000", base, [100.0, 50.0, None], swap=True),
        _rec("corridor-0000", "comm-free", [110.0, None, 90.0], swap=True),
        _rec("corridor-0001", base, [40.0], swap=False),
        _rec("corridor-0001", "comm-free", [60.0], swap=False),
    ]
    path = _write(tmp_path / "e.jsonl", recs)
    rows = {r[1]: r for r in pace.table([path])}
    fam, _, med, n, cyc, tot, delay, swap = rows["comm-free"]
    # robot2 of corridor-0000 has no nominal cycle: not counted
    assert (fam, n, cyc, tot) == ("corridor", 2, 2, 3)
    assert math.isclose(med, statistics.median([110.0 / 100.0, 60.0 / 40.0]))
    assert math.isclose(delay, (10.0 + (pace.MISS_S - 50.0) + 20.0) / 3)
    assert math.isclose(swap, (10.0 + (pace.MISS_S - 50.0)) / 2)
    like = _write(tmp_path / "like.jsonl", [recs[3]])
    only = {r[1]: r for r in pace.table([path], like)}["comm-free"]
    assert only[5] == 1 and math.isclose(only[6], 20.0) and math.isnan(only[7])


def test_a_missing_file_is_named_and_exits_2(tmp_path: Path, capsys: Any) -> None:
    assert _script().main([str(tmp_path / "nope.jsonl")]) == 2
    assert "no such file" in capsys.readouterr().err
