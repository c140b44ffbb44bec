"""The ``ltlfleet`` command: one sub-command per module of this package.

Each command module defines ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed namespace and returning an exit status.
Errors derived from :class:`~ltlfleet.errors.LtlfleetError` are printed on stderr
without a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Collection, Sequence
from typing import NoReturn

from ltlfleet import __version__
from ltlfleet.errors import EXIT_BAD_INPUT, EXIT_BUDGET, EXIT_FAILURE, LtlfleetError

# Add a command by writing ltlfleet/cli/<name>.py with register() and listing it here
# with the one-line help its register() gives (tests/cli/test_main.py checks they agree).
# Only the module of the command being run is imported, so ``ltlfleet --help`` and
# ``ltlfleet translate`` do not pay for numpy, scipy, pydantic or matplotlib.
COMMANDS: dict[str, str] = {
    "translate": "translate LTL formulas to Büchi automata (HOA, DOT, JSON)",
    "plan": "optimal prefix-suffix plans of a scenario's robots",
    "run": "simulate a scenario and write report.json and trajectories.png",
    "demo": "run the paper's human-in-the-loop experiment and draw it",
    "agent": "run one robot's agent against a simulator over Zenoh",
    "sim": "run the simulator and clock of a distributed run (agents connect to it)",
    "eval": "run seeded random episodes per family x strategy and print a summary table",
}


class _Parser(argparse.ArgumentParser):
    """Usage errors on one line (status 2) with a pointer to --help, not the whole usage."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser(load: Collection[str] | None = None) -> argparse.ArgumentParser:
    """The ``ltlfleet`` parser; ``load`` lists the commands whose modules are imported.

    Commands not loaded get a placeholder parser carrying their help line only, which is
    all ``ltlfleet --help`` shows. ``None`` loads every command.
    """
    parser = _Parser(
        prog="ltlfleet",
        description="Plan and control multi-robot teams under LTL tasks.",
    )
    parser.add_argument("--version", action="version", version=f"ltlfleet {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_line in COMMANDS.items():
        if load is not None and name not in load:
            sub.add_parser(name, help=help_line)
            continue
        try:
            module = importlib.import_module(f"ltlfleet.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"ltlfleet.cli.{name}":
                raise
            continue  # command not built yet
        module.register(sub)
    return parser


def _command_of(argv: Sequence[str]) -> str | None:
    """The sub-command named in ``argv`` (its first non-option word), if any."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def main(argv: Sequence[str] | None = None) -> int:
    words = sys.argv[1:] if argv is None else list(argv)
    command = _command_of(words)
    parser = build_parser(() if command is None else (command,))
    args = parser.parse_args(words)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        status: int = args.func(args)
    except LtlfleetError as exc:
        print(f"ltlfleet {args.command}: error: {exc}", file=sys.stderr)
        if isinstance(exc.__cause__, OSError | UnicodeError) and exc.exit_status == EXIT_FAILURE:
            return EXIT_BAD_INPUT  # a file that cannot be read or written is bad input
        return exc.exit_status
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (``ltlfleet plan ... | head``): stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except OSError as exc:  # a path given on the command line that cannot be read or written
        print(f"ltlfleet {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print(f"ltlfleet {args.command}: error: out of memory; lower the sizes of the input "
              "or the budgets (docs/limits.md)", file=sys.stderr)  # fmt: skip
        return EXIT_BUDGET
    return status


if __name__ == "__main__":
    sys.exit(main())
