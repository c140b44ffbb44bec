"""The files of ``ltlfleet eval --report DIR``: report.md and the PNG figures, all or none.

:func:`report_files` builds every file in memory from the records alone (the table of
:mod:`ltlfleet.eval.report`, the figures of :mod:`ltlfleet.eval.figures`);
:func:`write_files` writes them to temporary names and renames each into place only
once all were written, so a failure leaves no half-written report behind.
"""

from __future__ import annotations

import gzip
import os
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ltlfleet.errors import FormatError
from ltlfleet.eval.figures import FIGURES, render_figures
from ltlfleet.eval.report import parse_records, report_markdown, report_rows

__all__ = ["REPORT_MD", "read_records", "records_path", "report_files", "write_files"]

REPORT_MD = "report.md"
_DOCS = "docs/evaluation.md"


def _intro(records: Sequence[dict[str, Any]], source: str) -> str:
    ran = [r for r in records if not r.get("error")]
    durations = sorted({float(r["spec"]["duration_s"]) for r in records})
    seeds = sorted({int(r["spec"].get("seed", 0)) for r in records})
    dur = ", ".join(f"{d:g}" for d in durations)
    return (f"{len(records)} episodes ({len(records) - len(ran)} failed) from `{source}`, "
            f"{dur} s each, base seed {', '.join(map(str, seeds))}. One row per family x "
            f"strategy and an `all` row per strategy; /rh: per robot-hour; what each column "
            f"means: {_DOCS} (the report table).")  # fmt: skip


def report_files(records: Sequence[dict[str, Any]], source: str) -> dict[str, bytes]:
    """File name -> content of the report of ``records`` (``source``: named in report.md)."""
    rows = report_rows(records)
    md = report_markdown(rows, title="ltlfleet eval report", intro=_intro(records, source),
                         figures=FIGURES)  # fmt: skip
    return {REPORT_MD: md.encode("utf-8"), **render_figures(records, rows)}


def records_path(path: Path) -> Path:
    """``path`` itself, or the ``episodes.jsonl`` in it when it is a batch directory."""
    return path / "episodes.jsonl" if path.is_dir() else path


def read_records(path: Path) -> list[dict[str, Any]]:
    """The records of ``path``: an ``episodes.jsonl`` file (gzip-compressed if its name ends
    in ``.gz``, as the records behind docs/evaluation.md are kept) or a batch directory."""
    path = records_path(path)
    try:
        raw = path.read_bytes()
        text = (gzip.decompress(raw) if path.suffix == ".gz" else raw).decode("utf-8")
    except (OSError, EOFError, zlib.error, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise FormatError(f"--records {path}: cannot read it ({why}); give the "
                          "episodes.jsonl of an ltlfleet eval batch") from None  # fmt: skip
    return parse_records(text, str(path))


def write_files(directory: Path, files: dict[str, bytes]) -> list[Path]:
    """Write ``files`` into ``directory`` (created): all of them or, on error, none."""
    tmp: list[tuple[Path, Path]] = []
    try:
        directory.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            final = directory / name
            part = directory / f".{name}.part"
            part.write_bytes(data)
            tmp.append((part, final))
        for part, final in tmp:
            os.replace(part, final)
    except OSError as exc:
        for part, _ in tmp:
            part.unlink(missing_ok=True)
        raise FormatError(f"--report {directory}: cannot write the report ({exc})") from None
    return [final for _, final in tmp]
