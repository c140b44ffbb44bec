"""report.json: what a run measured, in the schema of docs/report.md.

:func:`build_report` turns a :class:`~ltlfleet.runtime.runner.RunResult` into plain
JSON data; :func:`report_json` serialises it deterministically (fixed key order,
floats rounded to 6 decimals, infinities as ``null``), so the same seed gives the
same file byte for byte; :func:`write_report` writes it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ltlfleet.runtime.runner import RunResult
from ltlfleet.sim.events import TREE_NO_LEAF, TimedEvent
from ltlfleet.world.scenario import Scenario

__all__ = ["SCHEMA", "build_report", "report_json", "write_report"]

SCHEMA = "ltlfleet.report/2"


def _num(x: float) -> float | None:
    """A finite float rounded to 6 decimals, or None for inf/nan."""
    if not math.isfinite(x):
        return None
    r = round(float(x), 6)
    return 0.0 if r == 0 else r


def _failures(events: Sequence[TimedEvent], robot: str | None = None) -> tuple[int, int]:
    """(MPC solves that failed, Algorithm 1 trees with no leaf) among ``events`` (of ``robot``)."""
    mine = [e for e in events if robot is None or e.robot == robot]
    mpc = sum(1 for e in mine if e.kind == "solver_failure")
    tree = sum(1 for e in mine if e.kind == "hold" and e.detail.startswith(TREE_NO_LEAF))
    return mpc, tree


def build_report(result: RunResult, scenario: Scenario) -> dict[str, Any]:
    """The report of a run as JSON-ready data (see docs/report.md)."""
    names = result.model.workspace.names
    robots = []
    for i, (stats, spec) in enumerate(zip(result.stats, scenario.robots, strict=True)):
        plan = result.plans[i]
        mpc_fail, tree_fail = _failures(result.events, stats.name)
        robots.append(
            {
                "name": stats.name,
                "task": spec.task,
                "strategy": result.strategies[i],
                "satisfied": stats.satisfied,
                "suffix_cycles": stats.suffix_cycles,
                "accepting_visits": stats.accepting_visits,
                "plan_laps": stats.plan_laps,
                "visits": dict(stats.visits),
                "replans": stats.replans,
                "min_dist_robot_m": _num(stats.min_dist_robot_m),
                "min_dist_human_m": _num(stats.min_dist_human_m),
                "min_dist_obstacle_m": _num(stats.min_dist_obstacle_m),
                "max_abs_v": _num(stats.max_abs_v),
                "max_abs_w": _num(stats.max_abs_w),
                "trap_entries": stats.trap_entries,
                "collisions": stats.collisions,
                "collisions_by_kind": dict(stats.collisions_by_kind),
                "collisions_at_fault": stats.collisions_at_fault,
                "collisions_passive": stats.collisions_passive,
                "stalled_s": _num(stats.stalled_s),
                "collisions_at_fault_by_kind": dict(stats.collisions_at_fault_by_kind),
                "first_cycle_s": None if stats.first_cycle_s is None else _num(stats.first_cycle_s),
                "solver_failures": mpc_fail,
                "tree_failures": tree_fail,
                "event_counts": dict(stats.event_counts),
                "initial_plan": {
                    "prefix": [names[r] for r in plan.prefix],
                    "suffix": [names[r] for r in plan.suffix],
                    "cost": _num(plan.cost),
                },
                "visit_word": [names[r] for r in stats.visit_word],
            }
        )
    mpc_total, tree_total = _failures(result.events)
    kinds: dict[str, int] = {}
    for e in result.events:
        kinds[e.kind] = kinds.get(e.kind, 0) + 1
    return {
        "schema": SCHEMA,
        "scenario": scenario.name,
        "seed": result.seed,
        "duration_s": _num(result.duration_s),
        "dt_s": _num(result.model.dt_s),
        "robots": robots,
        "people": [p.name for p in result.model.people],
        "totals": {
            "collisions": result.collisions,
            "collisions_by_kind": dict(result.collision_totals.by_kind),
            "collisions_at_fault": result.collision_totals.at_fault,
            "collisions_at_fault_parties": result.collision_totals.at_fault_parties,
            "stalled_s_max": _num(max((s.stalled_s for s in result.stats), default=0.0)),
            "replans_total": sum(s.replans for s in result.stats),
            "trap_entries": sum(s.trap_entries for s in result.stats),
            "all_satisfied": all(s.satisfied for s in result.stats),
            "solver_failures": mpc_total,
            "tree_failures": tree_total,
            "event_counts": dict(sorted(kinds.items())),
        },
        "events": [
            {"time_s": _num(e.time_s), "robot": e.robot, "kind": e.kind, "detail": e.detail}
            for e in result.events
        ],
    }


def report_json(report: dict[str, Any]) -> str:
    """Deterministic JSON text of a report (2-space indent, trailing newline)."""
    return json.dumps(report, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def write_report(report: dict[str, Any], path: str | Path) -> Path:
    """Write ``report`` as JSON to ``path`` (parent directories created)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(report_json(report), encoding="utf-8")
    return p
