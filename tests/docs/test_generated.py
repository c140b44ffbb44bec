"""Docs that cannot drift: every generated block equals what the current build produces.

The blocks (``<!-- gen:NAME -->``) quote the paper experiments, which are deterministic
in-process; when one fails, run ``python docs/gen/update.py`` and commit the docs.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

GEN = Path(__file__).resolve().parents[2] / "docs" / "gen"
sys.path.insert(0, str(GEN))

from blocks import BLOCKS, blocks_in, rewrite  # noqa: E402


@pytest.mark.parametrize("name", sorted(BLOCKS))
def test_generated_block_is_current(name: str, paper_runs: Any) -> None:
    doc, gen = BLOCKS[name]
    path = Path(__file__).resolve().parents[2] / doc
    committed = blocks_in(path.read_text(encoding="utf-8"))
    assert name in committed, f"{doc} has no <!-- gen:{name} --> block"
    assert committed[name] == gen(paper_runs), (
        f"the {name} block of {doc} is stale: run python docs/gen/update.py"
    )


def test_rewrite_replaces_only_the_named_block() -> None:
    text = "a\n<!-- gen:x -->\nold\n<!-- /gen:x -->\nb\n<!-- gen:y -->\nkeep\n<!-- /gen:y -->\n"
    out = rewrite(text, {"x": "new\n"})
    assert blocks_in(out) == {"x": "new\n", "y": "keep\n"}
    assert out.startswith("a\n") and "\nb\n" in out
