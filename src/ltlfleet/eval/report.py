"""The report of a batch (``ltlfleet eval --report DIR``): table rows from the records alone.

:func:`report_rows` turns episode records (docs/evaluation.md) into one row per family x
strategy variant plus an ``all`` row per variant: success rate with a 95% Wilson
interval, at-fault and passive contacts per robot-hour, trap entries, time to the first
suffix cycle, replans and solver failures. It is pure, like
:func:`~ltlfleet.eval.summary.summarise`, so a report can be rebuilt from any
``episodes.jsonl`` (:func:`parse_records`) without running anything;
:func:`report_markdown` renders the rows as a plain GitHub table that can be pasted
into other documents. Figures: :mod:`ltlfleet.eval.figures`.

Records written before a key existed give ``None`` ("-" in the table) for what they
cannot tell: ``first_cycle_s`` and ``tree_failures`` came later than schema 2's first
keys; at-fault contacts by kind are derived from older records where they are
determined (no contact at fault, or none passive).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ltlfleet.errors import FormatError

__all__ = [
    "ALL_FAMILIES",
    "REPORT_COLUMNS",
    "Z95",
    "contact_counts",
    "parse_records",
    "report_markdown",
    "report_rows",
    "success_by_people",
    "wilson_interval",
]

ALL_FAMILIES = "all"  # the family of the rows over every family of a variant
Z95 = 1.959963984540054  # the standard normal quantile of 0.975
_PARTIES = ("person", "robot")  # contacts counted in the per-robot-hour columns

# (heading, row keys, number format): the markdown table; documented in docs/evaluation.md
REPORT_COLUMNS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("family", ("family",), "s"),
    ("strategy", ("variant",), "s"),
    ("episodes", ("episodes",), "d"),
    ("failed", ("errors",), "d"),
    ("robots", ("robots",), "d"),
    ("success % [95% CI]", ("success_pct", "success_lo_pct", "success_hi_pct"), ".1f"),
    ("at-fault people /rh", ("fault_person_per_rh",), ".2f"),
    ("at-fault robots /rh", ("fault_robot_per_rh",), ".2f"),
    ("passive people /rh", ("passive_person_per_rh",), ".2f"),
    ("passive robots /rh", ("passive_robot_per_rh",), ".2f"),
    ("trap entries", ("trap_entries",), "d"),
    ("first cycle s (median)", ("first_cycle_median_s",), ".1f"),
    ("first cycle s (p90)", ("first_cycle_p90_s",), ".1f"),
    ("replans /robot", ("replans_per_robot",), ".2f"),
    ("solver failures", ("solver_failures",), "d"),
    ("tree failures", ("tree_failures",), "d"),
)


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion ``successes / n`` (fractions).

    >>> lo, hi = wilson_interval(5, 10)
    >>> round(lo, 4), round(hi, 4)
    (0.2366, 0.7634)
    """
    if n <= 0 or not 0 <= successes <= n:
        raise ValueError(f"wilson_interval needs 0 <= successes <= n and n > 0, "
                         f"got {successes} of {n}")  # fmt: skip
    p = successes / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    lo = 0.0 if successes == 0 else max(0.0, centre - half)  # exact at the ends, where
    hi = 1.0 if successes == n else min(1.0, centre + half)  # rounding left p outside
    return lo, hi


def _count(value: Any) -> int:
    """``value`` if it is a count (a non-negative int), else a ValueError."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"expected a count, got {value!r}")
    return value


def _at_fault_by_kind(robot: dict[str, Any]) -> dict[str, int] | None:
    """A robot entry's at-fault contacts by kind; derived for records from before the key
    when they are determined (none at fault: all 0; none passive: all of them), else None."""
    known = robot.get("collisions_at_fault_by_kind")
    if known is not None:
        return {k: _count(known.get(k, 0)) for k in (*_PARTIES, "obstacle")}
    by_kind = robot.get("collisions_by_kind")
    if by_kind is None:
        return None
    if robot.get("collisions_at_fault") == 0:
        return {k: 0 for k in by_kind}
    if robot.get("collisions_passive") == 0:
        return {k: _count(v) for k, v in by_kind.items()}
    return None


def contact_counts(robot: dict[str, Any]) -> dict[str, int | None]:
    """``fault_person``, ``fault_robot``, ``passive_person``, ``passive_robot`` of one robot
    entry (its own contacts; a robot-robot contact counts once for each robot in it)."""
    fault = _at_fault_by_kind(robot)
    by_kind = robot.get("collisions_by_kind")
    out: dict[str, int | None] = {}
    for kind in _PARTIES:
        f = None if fault is None else fault.get(kind, 0)
        total = None if by_kind is None else _count(by_kind.get(kind, 0))
        out[f"fault_{kind}"] = f
        out[f"passive_{kind}"] = None if f is None or total is None else total - f
    return out


def _add(acc: dict[str, Any], key: str, value: int | float | None) -> None:
    """Sum into ``acc[key]``; one unknown (None) makes the sum unknown."""
    acc[key] = None if value is None or acc[key] is None else acc[key] + value


def _failures(totals: dict[str, Any]) -> tuple[int | None, int | None]:
    """(MPC solver failures, Algorithm 1 trees without a leaf) of a record's totals."""
    mpc = totals.get("solver_failures")
    if mpc is None:  # older records: the MPC's solver_failure events say the same
        counts = totals.get("event_counts")
        mpc = None if counts is None else _count(counts.get("solver_failure", 0))
    tree = totals.get("tree_failures")
    return _count(mpc) if mpc is not None else None, _count(tree) if tree is not None else None


def _new_row(family: str, variant: str) -> dict[str, Any]:
    row: dict[str, Any] = {"family": family, "variant": variant, "episodes": 0, "errors": 0,
                           "robots": 0, "robot_hours": 0.0, "_sat": 0, "trap_entries": 0,
                           "_replans": 0, "solver_failures": 0, "tree_failures": 0,
                           "_cycles": [], "_cycles_known": True}  # fmt: skip
    for kind in _PARTIES:
        row[f"_fault_{kind}"] = row[f"_passive_{kind}"] = 0
    return row


def _fold(row: dict[str, Any], rec: dict[str, Any]) -> None:
    row["episodes"] += 1
    if rec.get("error"):
        row["errors"] += 1
        return
    robots, totals = rec["per_robot"], rec["totals"]
    row["robots"] += len(robots)
    row["robot_hours"] += float(rec["robot_hours"])
    row["trap_entries"] += _count(totals["trap_entries"])
    row["_replans"] += _count(totals["replans_total"])
    mpc, tree = _failures(totals)
    _add(row, "solver_failures", mpc)
    _add(row, "tree_failures", tree)
    for r in robots:
        row["_sat"] += 1 if r["satisfied"] else 0
        for key, value in contact_counts(r).items():
            _add(row, f"_{key}", value)
        if "first_cycle_s" not in r:
            row["_cycles_known"] = False
        elif r["first_cycle_s"] is not None:
            row["_cycles"].append(float(r["first_cycle_s"]))


def _rate(count: int | None, hours: float) -> float | None:
    return None if count is None or hours <= 0 else round(count / hours, 2)


def _finish(row: dict[str, Any]) -> dict[str, Any]:
    n, hours = row["robots"], row["robot_hours"]
    sat = row.pop("_sat")
    row["satisfied"] = sat
    row["success_pct"] = row["success_lo_pct"] = row["success_hi_pct"] = None
    if n:
        lo, hi = wilson_interval(sat, n)
        row["success_pct"] = round(100.0 * sat / n, 1)
        row["success_lo_pct"], row["success_hi_pct"] = round(100 * lo, 1), round(100 * hi, 1)
    for key in ("fault_person", "fault_robot", "passive_person", "passive_robot"):
        count = row.pop(f"_{key}")
        row[key] = count
        row[f"{key}_per_rh"] = _rate(count, hours)
    cycles, known = row.pop("_cycles"), row.pop("_cycles_known")
    row["first_cycle_robots"] = len(cycles) if known else None
    median = p90 = None
    if known and cycles:
        median, p90 = (round(float(v), 1) for v in np.percentile(cycles, [50.0, 90.0]))
    row["first_cycle_median_s"], row["first_cycle_p90_s"] = median, p90
    replans = row.pop("_replans")
    row["replans_per_robot"] = round(replans / n, 2) if n else None
    row["robot_hours"] = round(hours, 4)
    return row


def _order(records: Sequence[dict[str, Any]]) -> tuple[list[str], list[str]]:
    families = list(dict.fromkeys(r["spec"]["family"] for r in records))
    variants = list(dict.fromkeys(r["variant"] for r in records))
    return families, variants


def report_rows(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (family, variant), families and variants in the order they first occur,
    then one ``family == "all"`` row per variant over every family."""
    recs = list(records)
    families, variants = _order(recs)
    rows = {(f, v): _new_row(f, v) for f in [*families, ALL_FAMILIES] for v in variants}
    for rec in recs:
        _fold(rows[(rec["spec"]["family"], rec["variant"])], rec)
        _fold(rows[(ALL_FAMILIES, rec["variant"])], rec)
    return [_finish(row) for row in rows.values() if row["episodes"]]


def success_by_people(
    records: Iterable[dict[str, Any]],
) -> dict[str, dict[int, tuple[int, int]]]:
    """Variant -> number of people in the episode -> (robots satisfied, robots)."""
    out: dict[str, dict[int, tuple[int, int]]] = {}
    for rec in records:
        if rec.get("error"):
            continue
        by_people = out.setdefault(rec["variant"], {})
        k, n = by_people.get(int(rec["people"]), (0, 0))
        robots = rec["per_robot"]
        by_people[int(rec["people"])] = (k + sum(1 for r in robots if r["satisfied"]),
                                         n + len(robots))  # fmt: skip
    return {v: dict(sorted(d.items())) for v, d in out.items()}


def _cell(row: dict[str, Any], keys: tuple[str, ...], fmt: str) -> str:
    values = [row.get(k) for k in keys]
    if any(v is None for v in values):
        return "-"
    if len(keys) == 3:  # a rate with its interval
        return f"{values[0]:{fmt}} [{values[1]:{fmt}}, {values[2]:{fmt}}]"
    return format(values[0], fmt)


def report_markdown(rows: Sequence[dict[str, Any]], *, title: str, intro: str,
                    figures: Sequence[tuple[str, str]] = ()) -> str:  # fmt: skip
    """report.md: a heading, ``intro``, the table (plain GitHub markdown) and the figures
    (``(file name, caption)`` pairs, linked relative to the report)."""
    heads = [h for h, _, _ in REPORT_COLUMNS]
    align = ["---" if h in ("family", "strategy") else "---:" for h in heads]
    lines = [f"# {title}", "", intro, "", "| " + " | ".join(heads) + " |",
             "|" + "|".join(align) + "|"]  # fmt: skip
    for row in rows:
        cells = (_cell(row, keys, fmt) for _, keys, fmt in REPORT_COLUMNS)
        lines.append("| " + " | ".join(cells) + " |")
    for name, caption in figures:
        lines += ["", f"![{caption}]({name})"]
    return "\n".join(lines) + "\n"


def _check(rec: Any, where: str) -> dict[str, Any]:
    """``rec`` if it has what the report reads, else a FormatError naming ``where``."""
    if not isinstance(rec, dict) or not str(rec.get("schema", "")).startswith("ltlfleet.eval/"):
        raise FormatError(f"{where}: not an ltlfleet eval record (no \"schema\": "
                          "\"ltlfleet.eval/...\"); give the episodes.jsonl of a batch")  # fmt: skip
    spec = rec.get("spec")
    if not isinstance(spec, dict) or not isinstance(spec.get("family"), str):
        raise FormatError(f"{where}: record without spec.family")
    if not isinstance(spec.get("duration_s"), int | float):
        raise FormatError(f"{where}: record without spec.duration_s")
    if not isinstance(rec.get("variant"), str):
        raise FormatError(f"{where}: record without a variant")
    if rec.get("error"):
        return rec
    need: dict[str, type | tuple[type, ...]] = {
        "per_robot": list, "totals": dict, "robot_hours": (int, float), "people": int,
    }  # fmt: skip
    for key, kind in need.items():
        if not isinstance(rec.get(key), kind):
            raise FormatError(f"{where}: record without a valid {key!r}")
    for r in rec["per_robot"]:
        if not isinstance(r, dict) or "satisfied" not in r:
            raise FormatError(f"{where}: per_robot entry without 'satisfied'")
    for key in ("trap_entries", "replans_total"):
        if not isinstance(rec["totals"].get(key), int):
            raise FormatError(f"{where}: totals without {key!r}")
    return rec


def _readable(rec: dict[str, Any], where: str) -> dict[str, Any]:
    """``rec`` if the report can read every field it uses (tried on the record alone)."""
    try:
        report_rows([rec])
        success_by_people([rec])
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise FormatError(f"{where}: a field of the record is missing or of the wrong type "
                          f"({type(exc).__name__}: {exc})") from None  # fmt: skip
    return rec


def parse_records(text: str, source: str) -> list[dict[str, Any]]:
    """The records of an ``episodes.jsonl`` text (``source`` names it in errors).

    Blank lines are skipped; a line that is not JSON or not an episode record, or a file
    without records, is a :class:`~ltlfleet.errors.FormatError` naming the line.
    """
    out = []
    for no, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            raise FormatError(f"{source}:{no}: not JSON ({exc.msg}); the records file is "
                              "corrupt or truncated") from None  # fmt: skip
        out.append(_readable(_check(rec, f"{source}:{no}"), f"{source}:{no}"))
    if not out:
        raise FormatError(f"{source}: no episode records in it")
    return out
