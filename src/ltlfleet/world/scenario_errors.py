"""Scenario problems as lines ``<source>: <key path>: <reason>`` (the ScenarioError text).

:func:`pydantic_problems` turns a pydantic ValidationError into (key path, reason) pairs
in the user's terms (``robots[1].task``, "unknown key", "required key is missing");
:func:`raise_problems` raises them as one ScenarioError, at most MAX_PROBLEMS lines.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from pydantic import ValidationError

from ltlfleet.errors import ScenarioError

__all__ = ["MAX_PROBLEMS", "pydantic_problems", "raise_problems"]


def _path(loc: Sequence[int | str]) -> str:
    """``('robots', 1, 'task')`` -> ``robots[1].task``, without pydantic's own markers."""
    out = ""
    prev: int | str | None = None
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif (
            "[" in part
            or (prev, part) in _UNION_MEMBERS
            or (isinstance(prev, int) and part in _OBSTACLE_MEMBERS)
        ):
            pass  # pydantic names the union member it tried; the user did not write it
        else:
            out += ("." if out else "") + part
        prev = part
    return out or "<top>"


_UNION_MEMBERS = frozenset(
    {("motion", "scripted"), ("motion", "random-walk"), ("motion", "goal-seeking")}
)
_OBSTACLE_MEMBERS = frozenset({"str", "ShapeSpec"})


_NESTED = re.compile(r"^((?:\[\d+\])+) (.*)$", re.S)


def pydantic_problems(exc: ValidationError) -> list[tuple[str, str]]:
    problems: list[tuple[str, str]] = []
    seen: set[tuple[str, str]] = set()
    for err in exc.errors(include_url=False):
        path = _path(err["loc"])
        msg = str(err["msg"])
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "missing":
            msg = "required key is missing"
        elif err["type"] == "string_pattern_mismatch":
            msg = f"{err['input']!r} is not a name (letters, digits, _; not starting with a digit)"
        msg = msg.removeprefix("Value error, ")
        nested = _NESTED.match(msg)  # "[0][1] 1e+300 is out of range": indices to the path
        if nested:
            path, msg = path + nested[1], nested[2]
        if (path, msg) not in seen:
            seen.add((path, msg))
            problems.append((path, msg))
    # A union of str | shape fails once per member; drop the "not a string" echo when the
    # shape member says something more specific about the same key.
    paths = [p for p, _ in problems]
    return [
        (p, m)
        for p, m in problems
        if not (m == "Input should be a valid string" and paths.count(p) > 1)
    ]


MAX_PROBLEMS = 20  # lines of one error message; the rest are counted


def raise_problems(problems: list[tuple[str, str]], source: str) -> None:
    lines = [f"{source}: {path}: {reason}" for path, reason in problems[:MAX_PROBLEMS]]
    if len(problems) > MAX_PROBLEMS:
        lines.append(f"{source}: ... and {len(problems) - MAX_PROBLEMS} more problems")
    raise ScenarioError("\n".join(lines))
