"""The sweep table and figures in docs/evaluation.md come from the records kept beside them.

docs/eval/episodes.jsonl.gz holds the records of the latest sweep (its command is in
docs/evaluation.md); docs/eval/report.md must be exactly what ``ltlfleet eval --report
docs/eval --records docs/eval/episodes.jsonl.gz`` writes from them, and the table quoted
in docs/evaluation.md must be that report's table.
"""

from __future__ import annotations

from pathlib import Path

from ltlfleet.eval.report_files import REPORT_MD, read_records, report_files

ROOT = Path(__file__).resolve().parents[2]
RECORDS = Path("docs/eval/episodes.jsonl.gz")


def _table(markdown: str) -> list[str]:
    return [line for line in markdown.splitlines() if line.startswith("|")]


def test_the_sweep_report_is_built_from_the_kept_records() -> None:
    records = read_records(ROOT / RECORDS)
    assert len(records) >= 500
    built = report_files(records, str(RECORDS))[REPORT_MD].decode("utf-8")
    kept = (ROOT / "docs" / "eval" / REPORT_MD).read_text(encoding="utf-8")
    assert built == kept, "regenerate: ltlfleet eval --report docs/eval --records " + str(RECORDS)
    doc = (ROOT / "docs" / "evaluation.md").read_text(encoding="utf-8")
    missing = [line for line in _table(built) if line not in doc]
    assert missing == [], "docs/evaluation.md does not quote docs/eval/report.md's table"
