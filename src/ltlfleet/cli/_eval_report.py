"""``ltlfleet eval --report DIR [--records FILE]``: the batch report's options and handling.

``--report DIR`` after a batch writes ``DIR/report.md`` and the PNG figures from the
batch's records; with ``--records FILE`` (an ``episodes.jsonl``, or the batch directory
holding one) it builds the report from that file alone and runs nothing. Kept apart
from :mod:`ltlfleet.cli.eval` so the batch runner and the report change independently.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ltlfleet.errors import ScenarioError

__all__ = ["add_report_arguments", "report_from_records", "write_batch_report"]


def add_report_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--report",
        type=Path,
        default=None,
        metavar="DIR",
        help="write DIR/report.md (a table per family x strategy) and PNG figures from "
        "the batch's records",
    )
    p.add_argument(
        "--records",
        type=Path,
        default=None,
        metavar="FILE",
        help="with --report: build the report from this episodes.jsonl (or batch "
        "directory) instead of running a batch",
    )


def write_batch_report(directory: Path, records: list[dict[str, Any]], source: str) -> Path:
    """Write the report of ``records`` into ``directory``; the path of its report.md."""
    from ltlfleet.eval.report_files import REPORT_MD, report_files, write_files

    write_files(directory, report_files(records, source))
    return directory / REPORT_MD


def report_from_records(args: argparse.Namespace) -> int | None:
    """Handle ``--records`` (the exit status), or None when the batch should run."""
    if args.records is None:
        if args.report is not None and args.replay is not None:
            raise ScenarioError("--report does not go with --replay; use --records FILE")
        return None
    if args.report is None:
        raise ScenarioError("--records FILE needs --report DIR (where to write the report)")
    if args.replay is not None:
        raise ScenarioError("--records does not go with --replay")
    from ltlfleet.eval.report_files import read_records, records_path

    records = read_records(args.records)
    source = str(records_path(args.records))
    print(f"report: {write_batch_report(args.report, records, source)}")
    return 0
