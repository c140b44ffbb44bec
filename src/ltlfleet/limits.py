"""Resource budgets: the one mechanism that refuses work too large for the machine.

Every size that can grow without bound on user input (automaton states, product
states, grid cells, tree samples, people, robots, ticks) has a named budget with a
default that fits a laptop. Work checks its size against the budget *before* it
allocates, and :func:`check` raises :class:`~ltlfleet.errors.BudgetExceededError`
naming the limit, the size asked for and how to raise it:

>>> check(Budgets(), "grid_cells", 10 * 10)            # within the default: no error
>>> check(Budgets(grid_cells=50), "grid_cells", 100)   # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ltlfleet.errors.BudgetExceededError: grid_cells: 100 exceeds the budget of 50; ...

Budgets are immutable; override some with :meth:`Budgets.with_overrides` (from the
scenario's ``budgets:`` section or the CLI's repeatable ``--budget NAME=N``):

>>> Budgets().with_overrides({"grid_cells": 2_000_000}).grid_cells
2000000
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

from ltlfleet.errors import BudgetExceededError

__all__ = ["DEFAULT_BUDGETS", "Budgets", "check", "parse_budget_option"]


@dataclass(frozen=True, slots=True)
class Budgets:
    """Upper bounds on the sizes of work; each field is a count (documented in docs/limits.md)."""

    automaton_states: int = 100_000  # states of a translated (generalized) Büchi automaton
    alphabet_letters: int = 65_536  # letters one translation enumerates (fewer if exclusive)
    product_states: int = 5_000_000  # reachable states of a product automaton
    grid_cells: int = 250_000  # cells of a grid workspace (rows * cols): ~20 s, ~0.6 GB
    tree_samples: int = 100_000  # samples of one local sampling tree (Algorithm 1)
    people: int = 1_000  # people in a scenario
    robots: int = 200  # robots in a scenario
    ticks: int = 100_000  # simulated ticks of a run (duration / dt): 2.8 h at 0.1 s

    @staticmethod
    def names() -> tuple[str, ...]:
        """The budget names, in declaration order."""
        return tuple(f.name for f in fields(Budgets))

    def with_overrides(self, overrides: Mapping[str, int]) -> Budgets:
        """A copy with some budgets replaced; unknown names or non-positive values raise."""
        known = set(self.names())
        for name, value in overrides.items():
            if name not in known:
                raise BudgetExceededError(
                    f"unknown budget {name!r} (known: {', '.join(self.names())})",
                    exit_status=2,
                )
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise BudgetExceededError(
                    f"budget {name} must be a positive integer, got {value!r}", exit_status=2
                )
        return replace(self, **dict(overrides))


DEFAULT_BUDGETS = Budgets()


def check(budgets: Budgets, name: str, size: int, *, what: str = "") -> None:
    """Raise :class:`BudgetExceededError` when ``size`` exceeds the budget ``name``.

    ``what`` says in words what was being built ("product of robot rosie0"); the message
    names the budget and both ways to raise it.
    """
    limit: int = getattr(budgets, name)
    if size <= limit:
        return
    subject = f"{what}: " if what else ""
    raise BudgetExceededError(
        f"{name}: {subject}{size} exceeds the budget of {limit}; raise it with "
        f"--budget {name}=N on the command line or 'budgets: {{{name}: N}}' in the scenario"
    )


def parse_budget_option(text: str) -> tuple[str, int]:
    """``"grid_cells=2000000"`` -> ``("grid_cells", 2000000)``; a bad option raises (exit 2)."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or name not in Budgets.names():
        raise BudgetExceededError(
            f"--budget {text!r}: expected NAME=N with NAME one of {', '.join(Budgets.names())}",
            exit_status=2,
        )
    try:
        number = int(value.replace("_", ""))
    except ValueError:
        number = 0
    if number < 1:
        raise BudgetExceededError(
            f"--budget {text!r}: N must be a positive integer", exit_status=2
        )
    return name, number
