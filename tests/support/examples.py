"""One run of a shipped example under one strategy, summarised (tests and benchmarks)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import run_scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run_example(path: Path, strategy: str) -> dict[str, Any]:
    """Run ``path`` for its own ``duration_s`` under ``strategy``; the figures of issue 11's
    bar for examples/ (tasks satisfied, at-fault / obstacle contacts, trap entries)."""
    sc = load_scenario(path)
    t0 = time.process_time()
    res = run_scenario(sc, strategy=strategy, scenario_dir=path.parent)
    return {
        "example": path.name,
        "strategy": strategy,
        "duration_s": sc.duration_s,
        "robots": len(res.stats),
        "satisfied": sum(1 for s in res.stats if s.satisfied),
        "at_fault": res.collision_totals.at_fault,
        "obstacle": dict(res.collision_totals.by_kind).get("obstacle", 0),
        "trap_entries": sum(s.trap_entries for s in res.stats),
        "stalled_s": round(max(s.stalled_s for s in res.stats), 1),
        "cpu_s": round(time.process_time() - t0, 1),
    }


def meets_the_bar(row: dict[str, Any]) -> bool:
    """Every task satisfied, no at-fault contact, no obstacle contact, no trap entry."""
    clean = row["at_fault"] == 0 and row["obstacle"] == 0 and row["trap_entries"] == 0
    return clean and row["satisfied"] == row["robots"]
