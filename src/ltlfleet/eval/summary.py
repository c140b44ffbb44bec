"""The summary table of a batch: one row per family x strategy variant.

Every figure is computed from the episode records alone (docs/evaluation.md says
what each column means), so the table of a batch can be rebuilt from its
``episodes.jsonl`` at any time: :func:`summarise` is pure.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

__all__ = ["COLUMNS", "summarise"]

# (column heading, row key); the rows hold numbers or None ("not measured")
COLUMNS: tuple[tuple[str, str], ...] = (
    ("family", "family"),
    ("strategy", "variant"),
    ("ep", "episodes"),
    ("err", "errors"),
    ("robots", "robots"),
    ("cyc%", "cycle_pct"),
    ("cyc%|base", "cycle_pct_vs_baseline"),
    ("sat%", "satisfied_pct"),
    ("traps", "trap_entries"),
    ("hits", "collisions"),
    ("fault", "at_fault"),
    ("obst", "obstacle"),
    ("r-r", "robot"),
    ("r-p", "person"),
    ("r-p/rh", "person_per_robot_h"),
    ("stall s", "max_stalled_s"),
    ("repl/r", "replans_per_robot"),
)


def _add(acc: dict[str, Any], key: str, value: Any) -> None:
    if value is None or acc.get(key, 0) is None:
        acc[key] = None
    else:
        acc[key] = acc.get(key, 0) + value


def _fold(row: dict[str, Any], rec: dict[str, Any]) -> None:
    row["episodes"] += 1
    if rec.get("error"):
        row["errors"] += 1
        return
    tot = rec["totals"]
    robots = rec["per_robot"]
    row["robots"] += len(robots)
    row["robot_hours"] += rec["robot_hours"]
    row["_cycle"] += sum(1 for r in robots if r["suffix_cycles"] >= 1)
    row["_sat"] += sum(1 for r in robots if r["satisfied"])
    row["trap_entries"] += tot["trap_entries"]
    row["collisions"] += tot["collisions"]
    row["_replans"] += tot["replans_total"]
    by_kind = tot.get("collisions_by_kind")
    for kind in ("obstacle", "robot", "person"):
        _add(row, kind, None if by_kind is None else by_kind.get(kind, 0))
    _add(row, "at_fault", tot.get("collisions_at_fault"))
    stalls = [r.get("stalled_s") for r in robots]
    if any(s is None for s in stalls):
        row["max_stalled_s"] = None
    elif row.get("max_stalled_s", 0.0) is not None:
        row["max_stalled_s"] = max([row.get("max_stalled_s", 0.0), *stalls])


def _finish(row: dict[str, Any]) -> dict[str, Any]:
    n = row["robots"]
    row["cycle_pct"] = round(100.0 * row.pop("_cycle") / n, 1) if n else None
    row["satisfied_pct"] = round(100.0 * row.pop("_sat") / n, 1) if n else None
    bn, bk = row.pop("_bn"), row.pop("_bk")
    row["cycle_pct_vs_baseline"] = round(100.0 * bk / bn, 1) if bn else None
    row["replans_per_robot"] = round(row.pop("_replans") / n, 2) if n else None
    person, hours = row.get("person"), row["robot_hours"]
    row["person_per_robot_h"] = round(person / hours, 2) if person is not None and hours else None
    row["robot_hours"] = round(hours, 4)
    return row


def _baseline(records: list[dict[str, Any]]) -> dict[tuple[str, int], set[str]]:
    """Per (family, index): the robots that completed a cycle under the baseline variant.

    The baseline is the first ``nominal...+nopeople`` variant of the batch (nominal
    control without people); none, no baseline column.
    """
    names = [r["variant"] for r in records]
    base = next((v for v in names if v.startswith("nominal") and v.endswith("+nopeople")), None)
    out: dict[tuple[str, int], set[str]] = {}
    for rec in records:
        if rec["variant"] == base and not rec.get("error"):
            key = (rec["spec"]["family"], rec["spec"]["index"])
            out[key] = {r["name"] for r in rec["per_robot"] if r["suffix_cycles"] >= 1}
    return out


def _vs_baseline(row: dict[str, Any], rec: dict[str, Any], base: dict[Any, set[str]]) -> None:
    done = base.get((rec["spec"]["family"], rec["spec"]["index"]))
    if done is None or rec.get("error"):
        return
    row["_bn"] += len(done)
    row["_bk"] += sum(1 for r in rec["per_robot"] if r["name"] in done and r["suffix_cycles"] >= 1)


def summarise(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (family, variant), in the order the pairs first occur.

    ``cycle_pct_vs_baseline``: of the robots that completed a cycle in the same scenario
    under the baseline (see :func:`_baseline`), the % that completed one here.
    """
    recs = list(records)
    base = _baseline(recs)
    rows: dict[tuple[str, str], dict[str, Any]] = {}
    for rec in recs:
        key = (rec["spec"]["family"], rec["variant"])
        row = rows.get(key)
        if row is None:
            row = rows[key] = {
                "family": key[0], "variant": key[1], "episodes": 0, "errors": 0, "robots": 0,
                "robot_hours": 0.0, "_cycle": 0, "_sat": 0, "trap_entries": 0, "collisions": 0,
                "_replans": 0, "max_stalled_s": 0.0, "_bn": 0, "_bk": 0,
            }  # fmt: skip
        _fold(row, rec)
        _vs_baseline(row, rec, base)
    return [_finish(r) for r in rows.values()]
