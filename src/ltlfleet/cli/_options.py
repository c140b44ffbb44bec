"""Option types and budget options shared by the commands.

Every number on the command line is checked where argparse reads it: finite (``nan``,
``inf`` are refused), in range, with a message naming the option; a bad value is a usage
error (exit 2). ``--budget NAME=N`` (repeatable) raises or lowers one resource budget
(docs/limits.md) on top of the scenario's ``budgets:`` section.
"""

from __future__ import annotations

import argparse
import math

from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets, parse_budget_option

__all__ = [
    "add_budget_argument",
    "budget_overrides",
    "finite_float",
    "nonnegative_int",
    "nonnegative_seconds",
    "positive_int",
    "positive_seconds",
    "unit_fraction",
]

MAX_SECONDS = 1e7  # the longest duration or timeout an option accepts (about 115 days)


def _number(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return x


def finite_float(text: str) -> float:
    """Any finite number."""
    return _number(text)


def positive_seconds(text: str) -> float:
    """A duration in seconds: finite, > 0 and at most MAX_SECONDS."""
    x = _number(text)
    if not 0 < x <= MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"expected seconds in (0, {MAX_SECONDS:g}], got {text}")
    return x


def nonnegative_seconds(text: str) -> float:
    """A time in seconds: finite, >= 0 and at most MAX_SECONDS."""
    x = _number(text)
    if not 0 <= x <= MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"expected seconds in [0, {MAX_SECONDS:g}], got {text}")
    return x


def unit_fraction(text: str) -> float:
    """A share in [0, 1]."""
    x = _number(text)
    if not 0 <= x <= 1:
        raise argparse.ArgumentTypeError(f"expected a fraction in [0, 1], got {text}")
    return x


def _integer(text: str, lo: int, hi: int, span: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not lo <= n < hi:
        raise argparse.ArgumentTypeError(f"expected an integer in {span}, got {text}")
    return n


def nonnegative_int(text: str) -> int:
    """A seed or an index: an integer in [0, 2**63)."""
    return _integer(text, 0, 2**63, "[0, 2**63)")


def positive_int(text: str) -> int:
    """A count: an integer in [1, 2**31)."""
    return _integer(text, 1, 2**31, "[1, 2**31)")


def _budget(text: str) -> tuple[str, int]:
    try:
        return parse_budget_option(text)
    except BudgetExceededError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix(f"--budget {text!r}: ")) from None


def add_budget_argument(p: argparse.ArgumentParser) -> None:
    """The repeatable ``--budget NAME=N`` option."""
    p.add_argument(
        "--budget", action="append", default=[], type=_budget, metavar="NAME=N",
        help="raise or lower a resource budget (repeatable; names: "
        + ", ".join(Budgets.names()) + "; see docs/limits.md)",
    )  # fmt: skip


def budget_overrides(args: argparse.Namespace) -> dict[str, int]:
    """The ``--budget`` options as a mapping (a later repeat of a name wins)."""
    items: list[tuple[str, int]] = getattr(args, "budget", None) or []
    return dict(items)

