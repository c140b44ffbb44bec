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
from collections.abc import Sequence

from ltlfleet import __version__
from ltlfleet.errors import LtlfleetError

# Add a command by writing ltlfleet/cli/<name>.py with register() and listing it here.
COMMANDS: tuple[str, ...] = (
    "translate",
    "plan",
    "run",
    "demo",
    "agent",
    "sim",
    "eval",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ltlfleet",
        description="Plan and control multi-robot teams under LTL tasks.",
    )
    parser.add_argument("--version", action="version", version=f"ltlfleet {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"ltlfleet.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"ltlfleet.cli.{name}":
                raise
            continue  # command not built yet
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        status: int = args.func(args)
    except LtlfleetError as exc:
        print(f"ltlfleet {args.command}: error: {exc}", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (``ltlfleet plan ... | head``): stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    return status


if __name__ == "__main__":
    sys.exit(main())
