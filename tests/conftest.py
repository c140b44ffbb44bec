"""Session-wide fixtures shared across test directories."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

GEN = Path(__file__).resolve().parents[1] / "docs" / "gen"


@pytest.fixture(scope="session")
def paper_runs() -> Any:
    """The paper experiments run in-process, each at most once per test session
    (docs/gen/paper_runs.py): ``paper_runs("exp3")`` -> scenario, result, report."""
    if str(GEN) not in sys.path:
        sys.path.insert(0, str(GEN))
    from paper_runs import PaperRuns

    return PaperRuns()
