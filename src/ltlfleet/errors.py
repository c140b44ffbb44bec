"""The exception tree of ltlfleet.

Every error a user can cause derives from :class:`LtlfleetError`; the CLI prints
its message on one line and exits non-zero, without a traceback.
"""

from __future__ import annotations

# The exit statuses of every ltlfleet command (docs/exit-codes.md; tests/cli/test_exit_codes.py)
EXIT_OK = 0
EXIT_FAILURE = 1  # a solver failed, an optional extra is missing (or a bug: with traceback)
EXIT_BAD_INPUT = 2  # a bad file, option, formula, scenario; a usage error (argparse)
EXIT_INFEASIBLE = 3  # a task has no accepting run in its workspace
EXIT_BUDGET = 4  # work would exceed a resource budget (docs/limits.md)
EXIT_RUN_INCOMPLETE = 5  # ltlfleet agent: the run ended before the simulator said done
EXIT_INTERRUPTED = 130  # Ctrl-C (SIGINT)
EXIT_PIPE_CLOSED = 141  # the reader of stdout went away (128 + SIGPIPE)
EXIT_TERMINATED = 143  # SIGTERM (ltlfleet sim and agent close their sessions first)


class LtlfleetError(Exception):
    """Base class of every error ltlfleet raises on purpose."""

    exit_status: int = 1


class LtlSyntaxError(LtlfleetError):
    """An LTL formula could not be parsed.

    ``column`` is 1-based; ``text`` is the formula as given, so that a caret can be drawn.
    """

    exit_status = 2

    def __init__(self, message: str, *, text: str, column: int) -> None:
        self.reason = message
        self.text = text
        self.column = column
        caret = " " * (column - 1) + "^"
        super().__init__(f"column {column}: {message}\n  {text}\n  {caret}")


class FormatError(LtlfleetError):
    """A file in a standard format (HOA, JSON, YAML) is malformed."""

    exit_status = 2


class ScenarioError(LtlfleetError):
    """A scenario is invalid; the message names the key path, e.g. ``robots[1].task``."""

    exit_status = 2


class InfeasibleTaskError(LtlfleetError):
    """A robot's task has no accepting run in its workspace; the message says why."""

    exit_status = 3


class BudgetExceededError(LtlfleetError):
    """Work would exceed a resource budget (:mod:`ltlfleet.limits`).

    The message names the budget, the size asked for and how to raise it.

    Exit status 4, except for a malformed budget option or entry, which is bad input (2).
    """

    exit_status = 4

    def __init__(self, message: str, *, exit_status: int = 4) -> None:
        super().__init__(message)
        self.exit_status = exit_status


class SolverError(LtlfleetError):
    """A numerical solver failed in a way the caller must handle."""


class MissingExtraError(LtlfleetError):
    """An optional dependency is not installed; the message names the extra."""

    def __init__(self, module: str, extra: str) -> None:
        super().__init__(
            f"{module} is not installed; install it with: pip install 'ltlfleet[{extra}]'"
        )
