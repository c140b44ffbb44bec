"""Running a batch into a results directory: backends, resuming, the sorted results file.

:func:`run_batch` runs the episodes of a batch on a backend (``local`` processes or
``ray``, :data:`BACKENDS`) and writes ``DIR/episodes.jsonl`` and ``DIR/scenarios/``.
Each finished episode is appended to ``episodes.jsonl`` at once (a killed run keeps
what it finished); at the end the file is rewritten sorted by episode id
(:attr:`~ltlfleet.eval.spec.EpisodeSpec.sort_key`), atomically (a temporary file,
then a rename), so the file is the same whichever backend ran it, with any number of
workers, in one go or resumed -- timing fields aside (``record["timing"]``).

Resuming: the episodes whose id is already in ``episodes.jsonl`` are skipped. A
truncated last line (a run killed while writing it) is dropped and its episode rerun;
any other line that is not a record is an error naming the line, never overwritten.
An episode in the file with the same id but another spec (say another ``--duration``)
is an error too: its record would not be this batch's.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ltlfleet.errors import ScenarioError
from ltlfleet.eval.local import Outcome, iter_local
from ltlfleet.eval.spec import EpisodeSpec

__all__ = ["BACKENDS", "RESULTS_FILE", "BatchResult", "iter_backend", "read_records",
           "record_line", "run_batch", "write_records"]  # fmt: skip

BACKENDS: tuple[str, ...] = ("local", "ray")
RESULTS_FILE = "episodes.jsonl"


@dataclass(frozen=True, slots=True)
class BatchResult:
    """What a batch left in its directory: every record of ``episodes.jsonl`` (sorted),
    the ones run now (in the order they finished), and what resuming found."""

    records: tuple[dict[str, Any], ...]
    ran: tuple[dict[str, Any], ...]
    skipped: int  # episodes of this batch already in the file
    dropped_tail: bool  # a truncated last line was dropped (its episode was rerun)
    others: int  # records in the file that are not episodes of this batch (kept)


def iter_backend(name: str, specs: Sequence[EpisodeSpec], *, workers: int) -> Iterator[Outcome]:
    """The timed outcomes of ``specs`` on backend ``name``, in the order they finish."""
    if name == "local":
        return iter_local(specs, workers=workers)
    if name == "ray":
        from ltlfleet.eval.ray_backend import iter_ray  # Ray is imported only when chosen

        return iter_ray(specs, workers=workers)
    raise ScenarioError(f"unknown backend {name!r}; choose from {', '.join(BACKENDS)}")


def record_line(record: dict[str, Any]) -> str:
    """One record as its JSON line (without the newline)."""
    return json.dumps(record, ensure_ascii=False, allow_nan=False)


def _spec_of(record: dict[str, Any], where: str) -> EpisodeSpec:
    spec = record.get("spec")
    if not isinstance(spec, dict):
        raise ScenarioError(f"{where}: not an episode record (no spec); delete the line, "
                            "or start over with --fresh or another --out")  # fmt: skip
    try:
        return EpisodeSpec.from_dict(spec)
    except ScenarioError as exc:
        raise ScenarioError(f"{where}: {exc}; start over with --fresh or another --out") from None


def read_records(path: Path) -> tuple[list[dict[str, Any]], bool]:
    """The records of ``path`` (none if it does not exist) and whether a truncated last
    line was dropped. Any other bad line is a :class:`ScenarioError` naming it."""
    try:
        text = path.read_text(encoding="utf-8") if path.exists() else ""
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read {path}: {exc}") from None
    lines = text.split("\n")  # a complete file ends with "\n": its last item is ""
    records: list[dict[str, Any]] = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            if n == len(lines):  # no newline after it: the write was cut short
                return records, True
            raise ScenarioError(f"{path}:{n}: not a JSON record; delete the line, or start "
                                "over with --fresh or another --out") from None  # fmt: skip
        if not isinstance(rec, dict):
            raise ScenarioError(f"{path}:{n}: not an episode record; delete the line, or "
                                "start over with --fresh or another --out")  # fmt: skip
        _spec_of(rec, f"{path}:{n}")
        records.append(rec)
    return records, False


def _key(record: dict[str, Any]) -> tuple[int, str, int, str]:
    return EpisodeSpec.from_dict(record["spec"]).sort_key


def write_records(path: Path, records: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """Write ``records`` sorted by episode id to ``path`` atomically; return them sorted."""
    ordered = sorted(records, key=_key)
    tmp = path.with_name(path.name + ".tmp")
    try:
        with tmp.open("w", encoding="utf-8") as fh:
            fh.writelines(record_line(r) + "\n" for r in ordered)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        raise ScenarioError(f"cannot write {path}: {exc}") from None
    return ordered


def _done_by_id(records: list[dict[str, Any]], path: Path) -> dict[str, dict[str, Any]]:
    done: dict[str, dict[str, Any]] = {}
    for rec in records:
        spec = _spec_of(rec, str(path))
        done.setdefault(rec.get("id") or spec.id, rec)
    return done


def _check_same_specs(specs: Sequence[EpisodeSpec], done: dict[str, Any], path: Path) -> None:
    for spec in specs:
        old = done.get(spec.id)
        if old is not None and old["spec"] != spec.to_dict():
            asked = spec.to_dict()
            diff = ", ".join(f"{k} {old['spec'].get(k)!r} (asked: {v!r})"
                             for k, v in asked.items() if old["spec"].get(k) != v)  # fmt: skip
            raise ScenarioError(
                f"{path} holds episode {spec.id} with {diff}: start over with --fresh, "
                "or use another --out"
            )


def _keep(record: dict[str, Any], text: str | None, scen_dir: Path) -> None:
    if text is None:
        return
    name = f"{record['id']}.yaml"
    try:
        (scen_dir / name).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"cannot write {scen_dir / name}: {exc}") from None
    record["scenario_file"] = f"scenarios/{name}"


def run_batch(
    specs: Sequence[EpisodeSpec],
    out: Path,
    *,
    backend: str = "local",
    workers: int = 1,
    fresh: bool = False,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    on_skip: Callable[[int], None] | None = None,
) -> BatchResult:
    """Run the episodes of ``specs`` not yet in ``out/episodes.jsonl`` (all with
    ``fresh``) on ``backend``; ``on_skip(n)`` once with the number skipped (before any
    runs), ``on_done(record)`` after each episode finishes."""
    ids = {s.id for s in specs}
    if len(ids) != len(specs):
        raise ScenarioError("the batch names an episode twice (a strategy given twice?)")
    path, scen_dir = out / RESULTS_FILE, out / "scenarios"
    try:
        scen_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ScenarioError(f"cannot write to {out}: {exc}") from None
    prior, dropped = ([], False) if fresh else read_records(path)
    done = _done_by_id(prior, path)
    _check_same_specs(specs, done, path)
    todo = [s for s in specs if s.id not in done]
    write_records(path, done.values())  # drops a truncated tail before appending
    if on_skip is not None:
        on_skip(len(specs) - len(todo))
    ran: list[dict[str, Any]] = []
    with path.open("a", encoding="utf-8") as fh:
        for record, text in iter_backend(backend, todo, workers=workers):
            _keep(record, text, scen_dir)
            fh.write(record_line(record) + "\n")
            fh.flush()
            ran.append(record)
            done[record["id"]] = record
            if on_done is not None:
                on_done(record)
    records = write_records(path, done.values())
    return BatchResult(tuple(records), tuple(ran), len(specs) - len(todo), dropped,
                       len(set(done) - ids))  # fmt: skip
