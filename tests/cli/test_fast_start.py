"""``ltlfleet --help`` and ``ltlfleet translate`` load only what they use."""

from __future__ import annotations

import argparse
import subprocess
import sys

import pytest

from ltlfleet.cli.main import COMMANDS, build_parser

HEAVY = ("numpy", "scipy", "pydantic", "matplotlib", "casadi", "ray", "pyarrow")

_PROBE = """
import contextlib, io, sys
from ltlfleet.cli.main import main
import ltlfleet.automata.translate, ltlfleet.cli.translate
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        status = main({argv!r})
    except SystemExit as exc:
        status = exc.code
print(status, ",".join(m for m in {heavy!r} if m in sys.modules))
"""


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["translate", "a"], ["translate", "--format", "dot", "G(a -> F b)"], []],
)
def test_translator_and_cli_import_no_heavy_module(argv: list[str]) -> None:
    code = _PROBE.format(argv=argv, heavy=HEAVY)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout.split()
    assert out[0] in ("0", "2"), out
    assert out[1:] == [], f"ltlfleet {' '.join(argv)} imported {out[1:]}"


def test_placeholder_help_lines_match_the_commands() -> None:
    full = build_parser()
    sub = next(a for a in full._actions if isinstance(a, argparse._SubParsersAction))
    helps = {c.dest: c.help for c in sub._choices_actions}
    assert helps == COMMANDS
