"""The records of a batch as Parquet tables: the one module that imports pyarrow.

``DIR/episodes.parquet`` has one row per episode, ``DIR/robots.parquet`` one row per
robot of each episode, for analysis in pandas or polars (``pd.read_parquet``,
``pl.read_parquet``). Nested fields are flattened into columns named by their path
with dots (``totals.collisions_by_kind.person``, ``spec.duration_s``,
``timing.cpu_s``); a field missing in some records is null there; a list, or a field
whose values do not share one type, is stored as its JSON text. The columns are
listed in docs/evaluation.md. pyarrow is the optional extra ``parquet``: without it
:func:`write_parquet` raises :class:`~ltlfleet.errors.MissingExtraError`.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from ltlfleet.errors import MissingExtraError, ScenarioError

__all__ = ["EPISODES_PARQUET", "ROBOTS_PARQUET", "episode_rows", "robot_rows", "write_parquet"]

EPISODES_PARQUET = "episodes.parquet"
ROBOTS_PARQUET = "robots.parquet"
_EPISODE_KEYS = ("id", "variant", "scenario", "robots", "people", "shield", "robot_hours",
                 "error", "scenario_file", "schema")  # fmt: skip
_NESTED = ("spec", "meta", "totals", "timing")
_ROBOT_KEYS = ("id", "family", "index", "variant")  # the episode columns repeated per robot


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for key, sub in value.items():
            _flatten(f"{prefix}.{key}" if prefix else str(key), sub, out)
    elif isinstance(value, list | tuple):
        out[prefix] = json.dumps(value, sort_keys=True)
    else:
        out[prefix] = value


def episode_rows(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One flat row per record: its scalar fields, then spec/meta/totals/timing by path.

    ``totals.event_counts`` gets one column per event kind of the batch, 0 where an
    episode that ran had none of that kind (null where it did not run).
    """
    recs = list(records)
    kinds = sorted({k for r in recs for k in (r.get("totals") or {}).get("event_counts", {})})
    rows = []
    for rec in recs:
        row: dict[str, Any] = {k: rec.get(k) for k in _EPISODE_KEYS}
        for key in _NESTED:
            value = dict(rec.get(key) or {})
            if key == "totals" and "event_counts" in value:
                value["event_counts"] = {k: value["event_counts"].get(k, 0) for k in kinds}
            _flatten(key, value, row)
        rows.append(row)
    return rows


def robot_rows(records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One flat row per robot of each record, led by the episode's id, family, index and
    variant (the key to join with ``episodes.parquet``)."""
    rows = []
    for rec in records:
        spec = rec.get("spec") or {}
        head = {"id": rec.get("id"), "family": spec.get("family"), "index": spec.get("index"),
                "variant": rec.get("variant")}  # fmt: skip
        for robot in rec.get("per_robot") or []:
            row = dict(head)
            _flatten("", robot, row)
            rows.append(row)
    return rows


def _columns(rows: Sequence[dict[str, Any]]) -> dict[str, list[Any]]:
    """The columns of ``rows``, grouped by their first path segment in the order the
    groups first occur (so ``meta.rooms`` sits with ``meta.family`` whatever the rows)."""
    names: dict[str, None] = {}
    for row in rows:
        names.update(dict.fromkeys(row))
    groups = list(dict.fromkeys(n.split(".", 1)[0] for n in names))
    ordered = sorted(names, key=lambda n: groups.index(n.split(".", 1)[0]))
    return {name: [row.get(name) for row in rows] for name in ordered}


def _table(pa: Any, rows: Sequence[dict[str, Any]]) -> Any:
    types = {"error": pa.string(), "scenario_file": pa.string(), "shield": pa.bool_(),
             "spec.shield": pa.bool_()}  # fmt: skip  (null-only columns keep their type)
    arrays = {}
    for name, values in _columns(rows).items():
        try:
            arrays[name] = pa.array(values, type=types.get(name))
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed types: keep the JSON text
            arrays[name] = pa.array([None if v is None else json.dumps(v) for v in values])
    return pa.table(arrays) if arrays else pa.table({"id": pa.array([], pa.string())})


def write_parquet(records: Sequence[dict[str, Any]], out: Path) -> tuple[Path, Path]:
    """Write ``out/episodes.parquet`` and ``out/robots.parquet``; return their paths."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise MissingExtraError("pyarrow", "parquet") from None
    paths = (out / EPISODES_PARQUET, out / ROBOTS_PARQUET)
    for path, rows in zip(paths, (episode_rows(records), robot_rows(records)), strict=True):
        try:
            pq.write_table(_table(pa, rows), path)
        except OSError as exc:
            raise ScenarioError(f"cannot write {path}: {exc}") from None
    return paths
