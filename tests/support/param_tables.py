"""Render the controller-parameter tables of docs/scenarios.md from the pydantic models.

The models in ``ltlfleet.world.config`` are the source of truth; tests/world/test_param_docs.py
fails when a table in the docs drifts from them. To refresh the docs after changing a model::

    python tests/support/param_tables.py --write docs/scenarios.md
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Any

import annotated_types as at
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from ltlfleet.world import config

SECTIONS: tuple[tuple[str, type[BaseModel]], ...] = (
    ("nominal", config.NominalParams),
    ("mpc", config.MpcParams),
    ("local_comm", config.LocalCommParams),
    ("mic", config.MicParams),
    ("shield", config.ShieldParams),
    ("cbf", config.CbfParams),
    ("orca", config.OrcaParams),
    ("runtime", config.RuntimeParams),
    ("human_inputs[i]", config.HumanInputSpec),
)

_BOUNDS = (
    (at.Gt, "> {}", "gt"),
    (at.Ge, ">= {}", "ge"),
    (at.Lt, "< {}", "lt"),
    (at.Le, "<= {}", "le"),
)


def _type_name(annotation: Any) -> str:
    text = repr(annotation) if not isinstance(annotation, type) else annotation.__name__
    return text.replace("typing.", "").replace("ltlfleet.world.config.", "")


def _constraint(metadata: list[Any]) -> str:
    parts = []
    for item in metadata:
        for kind, fmt, attr in _BOUNDS:
            if isinstance(item, kind):
                parts.append(fmt.format(getattr(item, attr)))
    return ", ".join(parts)


def render(heading: str, model: type[BaseModel]) -> str:
    """One section: heading, the model's docstring summary, and the key table."""
    doc = (model.__doc__ or "").strip().splitlines()[0]
    rows = [
        f"### `{heading}` ({model.__name__})",
        "",
        doc,
        "",
        "| key | type | default | constraint | meaning |",
        "|---|---|---|---|---|",
    ]
    for name, field in model.model_fields.items():
        default = "required" if field.default is PydanticUndefined else f"`{field.default!r}`"
        kind = _type_name(field.annotation).replace("|", "\\|")
        meaning = (field.description or "").replace("|", "\\|")
        rows.append(
            f"| `{name}` | `{kind}` | {default} | {_constraint(field.metadata)} | {meaning} |"
        )
    return "\n".join(rows) + "\n"


def rewrite(text: str) -> str:
    """``text`` with every section of SECTIONS replaced by its rendering."""
    for heading, model in SECTIONS:
        # the heading, its one-line summary and the table rows; prose after the table stays
        pattern = re.compile(
            rf"^### `{re.escape(heading)}` \(.*?\n\|---[^\n]*\n(?:\|[^\n]*\n)*", re.M | re.S
        )
        if not pattern.search(text):
            raise ValueError(f"docs have no section for {heading}")
        text = pattern.sub(lambda _m, h=heading, m=model: render(h, m), text, count=1)
    return text


if __name__ == "__main__":
    if sys.argv[1:2] != ["--write"] or len(sys.argv) != 3:
        sys.exit("usage: python tests/support/param_tables.py --write docs/scenarios.md")
    path = Path(sys.argv[2])
    path.write_text(rewrite(path.read_text()))
