"""docs/limits.md lists every budget with its default (and nothing else)."""

from __future__ import annotations

import re
from dataclasses import fields
from pathlib import Path

from ltlfleet.limits import Budgets

DOC = Path(__file__).resolve().parents[1] / "docs" / "limits.md"


def test_every_budget_is_documented_with_its_default() -> None:
    text = DOC.read_text(encoding="utf-8")
    table = text.split("<!-- budgets -->")[1].split("<!-- /budgets -->")[0]
    rows = dict(re.findall(r"^\| `(\w+)` \| (\d+) \|", table, re.M))
    assert rows == {f.name: str(f.default) for f in fields(Budgets)}
