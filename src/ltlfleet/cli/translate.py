"""``ltlfleet translate``: LTL formulas to Büchi automata in HOA, DOT or JSON.

Usage::

    ltlfleet translate '[]<> R8 && []<> R20'            # HOA v1 on stdout
    ltlfleet translate 'G(a -> F b)' --format dot -o aut.dot
    ltlfleet translate -F formulas.ltl                  # one formula a line, like ltl2tgba -F
    ltlfleet translate -F - < formulas.ltl              # '-' reads stdin

With ``-F`` every formula of the file (blank lines and lines starting with ``#``
skipped) is translated in one process and the automata are printed one after the
other in input order (HOA: each ending in ``--END--``; DOT: one digraph each; JSON:
one array holding an object per formula). A line that fails is reported on stderr
with its line number and column, the others are still translated, and the exit
status is 2 at the end (4 if a formula exceeded a budget, see ``--budget``). With
``-o FILE`` the output is written to a temporary file in the same directory and
renamed into place, so an error never leaves a
half-written file.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any, cast

from ltlfleet.automata import Buchi, to_dot, to_hoa, to_json
from ltlfleet.errors import LtlfleetError, LtlSyntaxError
from ltlfleet.logic import Formula, parse, to_spot

FORMATS = ("hoa", "dot", "json")


def register(subparsers: Any) -> None:
    """Add the ``translate`` command to the ``ltlfleet`` dispatcher."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "translate",
        help="translate LTL formulas to Büchi automata (HOA, DOT, JSON)",
        description=(
            "Translate LTL (Spot or ltl2ba syntax) to a state-based Büchi automaton. "
            "HOA v1 on stdout by default."
        ),
    )
    p.add_argument("formula", nargs="?", help="the LTL formula, e.g. '[]<> R8 && []<> R20'")
    p.add_argument(
        "-F",
        "--file",
        metavar="FILE",
        help="translate every formula of FILE, one a line ('-' for stdin)",
    )
    p.add_argument("--format", choices=FORMATS, default="hoa", help="output format (default hoa)")
    p.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    p.add_argument(
        "--exclusive-ap",
        action="append",
        type=_exclusive_group,
        default=[],
        metavar="A,B,C",
        help="atoms of which at most one holds at a time (repeatable, as in Spot); "
        "the automaton is exact on such words",
    )
    p.add_argument(
        "--budget",
        action="append",
        default=[],
        metavar="NAME=N",
        help="raise a limit, e.g. --budget alphabet_letters=1000000 (exit status 4 when "
        "a translation exceeds one)",
    )
    p.set_defaults(func=run)


def _exclusive_group(text: str) -> list[str]:
    """``"a,b,c"`` -> ``["a", "b", "c"]`` (argparse type: a malformed group is exit 2)."""
    names = [n.strip().strip('"') for n in text.split(",")]
    if any(not n for n in names) or len(names) < 2:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected two or more atom names separated by commas"
        )
    return names


def _exclusive_groups(groups: list[list[str]]) -> list[list[str]]:
    """The groups, refused (exit 2) when an atom is in two of them."""
    seen: set[str] = set()
    for g in groups:
        twice = seen.intersection(g)
        if twice:
            err = LtlfleetError(f"--exclusive-ap: atom {sorted(twice)[0]!r} is in two groups")
            err.exit_status = 2  # a bad option
            raise err
        seen.update(g)
    return groups


def _configured(args: argparse.Namespace) -> Callable[[Formula], Buchi]:
    """The translator with the command line's exclusive groups and budgets."""
    from ltlfleet.limits import Budgets, parse_budget_option

    groups = _exclusive_groups(args.exclusive_ap)
    budgets = Budgets().with_overrides(dict(parse_budget_option(b) for b in args.budget))
    fn = cast(Callable[..., Buchi], _translator())

    def translate(formula: Formula) -> Buchi:
        return fn(formula, exclusive=groups, budgets=budgets)

    return translate


def _translator() -> Callable[[Formula], Buchi]:
    """``ltlfleet.automata.translate``, imported only when a formula is translated."""
    missing = LtlfleetError(
        "LTL to Büchi translation is not available: ltlfleet.automata.translate is missing"
    )
    import ltlfleet.automata as automata

    fn: object = getattr(automata, "translate", None)
    if fn is None or isinstance(fn, ModuleType):  # the package may not re-export it yet
        try:
            module = importlib.import_module("ltlfleet.automata.translate")
        except ModuleNotFoundError as exc:
            if exc.name != "ltlfleet.automata.translate":
                raise
            raise missing from exc
        fn = getattr(module, "translate", None)
    if not callable(fn):
        raise missing
    return cast(Callable[[Formula], Buchi], fn)


def _render(nba: Buchi, formula: Formula, fmt: str) -> str:
    name = to_spot(formula)
    if fmt == "hoa":
        return to_hoa(nba, name=name)
    if fmt == "dot":
        return to_dot(nba, name=name)
    return json.dumps({**to_json(nba), "name": name}, indent=2) + "\n"


def run(args: argparse.Namespace) -> int:
    """Handler of ``ltlfleet translate``; returns the exit status."""
    if (args.formula is None) == (args.file is None):
        raise LtlfleetError("give either one FORMULA or -F FILE (not both)")
    if args.file is None:
        translate = _configured(args)
        formula = parse(args.formula)  # LtlSyntaxError: main prints it with its caret, exit 2
        text = _render(translate(formula), formula, args.format)
        _emit([text], args.output)
        return 0
    return _run_file(args)


def _read_lines(path: str) -> list[str]:
    try:
        if path == "-":
            return sys.stdin.read().splitlines()
        return Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise LtlfleetError(f"cannot read {path}: {exc.strerror or exc}") from exc
    except UnicodeDecodeError as exc:
        raise LtlfleetError(f"cannot read {path}: not UTF-8 text ({exc.reason})") from exc


def _run_file(args: argparse.Namespace) -> int:
    translate = _configured(args)
    where = "<stdin>" if args.file == "-" else args.file
    stream = args.output is None and args.format != "json"
    chunks: list[str] = []
    objects: list[dict[str, Any]] = []
    failed = 0
    status = 0
    for number, line in enumerate(_read_lines(args.file), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        try:
            formula = parse(line)
            nba = translate(formula)
        except LtlSyntaxError as exc:
            failed += 1
            status = max(status, 2)
            caret = " " * (exc.column - 1) + "^"
            print(
                f"ltlfleet translate: {where}:{number}: column {exc.column}: {exc.reason}\n"
                f"  {line}\n  {caret}",
                file=sys.stderr,
            )
            continue
        except LtlfleetError as exc:
            failed += 1
            status = max(status, exc.exit_status)
            print(f"ltlfleet translate: {where}:{number}: {exc}", file=sys.stderr)
            continue
        if args.format == "json":
            objects.append({**to_json(nba), "name": to_spot(formula)})
        elif stream:
            sys.stdout.write(_render(nba, formula, args.format))
            sys.stdout.flush()
        else:
            chunks.append(_render(nba, formula, args.format))
    if args.format == "json":
        chunks = [json.dumps(objects, indent=2) + "\n"]
    if not stream:
        _emit(chunks, args.output)
    if failed:
        print(f"ltlfleet translate: {failed} formula(s) failed", file=sys.stderr)
        return status
    return 0


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _emit(chunks: list[str], output: str | None) -> None:
    """Write to stdout, or atomically to ``output`` (temporary file + rename)."""
    if output is None:
        sys.stdout.write("".join(chunks))
        sys.stdout.flush()
        return
    target = Path(output)
    directory = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    except OSError as exc:
        raise LtlfleetError(f"cannot write {output}: {exc.strerror or exc}") from exc
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write("".join(chunks))
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, target)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise LtlfleetError(f"cannot write {output}: {exc.strerror or exc}") from exc
        raise
