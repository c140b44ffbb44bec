"""Hostile inputs for ltlfleet, made by mutating the example scenarios, formulas and HOA.

A case is a command line (``argv``) plus the files it reads. Every random choice goes
through a :class:`Chooser`, so the same generator serves hypothesis (``DrawChooser``:
shrinking works) and the seeded campaign of ``benchmarks/fuzz.py`` (``RandomChooser``).

Mutations of a scenario's parsed YAML: a value replaced by a wrong type, NaN, inf,
huge, negative or zero number, empty or unicode text, an unknown name; a key removed
or an unknown one added; a subtree nested deeply; a list blown up; sizes over their
budgets. Mutations of its text: truncated, bytes inserted, tabs, invalid UTF-8, an
alias bomb. Formulas: bench formulas and tasks with characters inserted, deleted,
swapped, or nested. HOA: a translated automaton's text mutated line- and byte-wise.
"""

from __future__ import annotations

import copy
import math
import random
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, TypeVar

import yaml

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = tuple(sorted((ROOT / "examples").glob("*.yaml"))) + tuple(
    sorted((ROOT / "examples" / "paper").glob("*.yaml"))
)
BENCH = ROOT / "benchmarks" / "data" / "bench.ltl"

T = TypeVar("T")


class Chooser(Protocol):
    def choice(self, options: Sequence[T]) -> T: ...
    def integer(self, lo: int, hi: int) -> int: ...


@dataclass
class RandomChooser:
    rng: random.Random

    def choice(self, options: Sequence[T]) -> T:
        return options[self.rng.randrange(len(options))]

    def integer(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)


@dataclass
class DrawChooser:
    """Choices drawn by hypothesis (``st.data()``), so failing cases shrink."""

    data: Any

    def choice(self, options: Sequence[T]) -> T:
        from hypothesis import strategies as st

        return options[self.data.draw(st.integers(0, len(options) - 1))]

    def integer(self, lo: int, hi: int) -> int:
        from hypothesis import strategies as st

        return int(self.data.draw(st.integers(lo, hi)))


@dataclass(frozen=True)
class Case:
    """A command line; ``files`` (name -> content) are written to a fresh directory first and
    ``{dir}`` in argv is replaced by it. ``kind`` names the generator (for the figures)."""

    kind: str
    argv: tuple[str, ...]
    files: tuple[tuple[str, bytes], ...] = ()


HOSTILE_VALUES: tuple[Any, ...] = (
    math.nan, math.inf, -math.inf, 1e308, -1e308, 1e12, -1.0, 0, -0.0, 10**30, -(10**30),
    2**63, "", "ünïcødé ☃ \U0001d518", "R99999", "nobody", "\x00", "[]<>", None, True, [], {},
    [1, 2, 3], {"x": 1}, "1e400", "nan", 3.5, 100000,
)  # fmt: skip
UNKNOWN_NAMES = ("R0", "R31", "R1000000", "r1", "rosie9", "Ω", "charger2", "a b", "1abc")


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _get(node: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        node = node[p]
    return node


def _set(root: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    _get(root, path[:-1])[path[-1]] = value
    return root


def _nest(value: Any, depth: int) -> Any:
    for _ in range(depth):
        value = [value]
    return value


def mutate_tree(data: Any, c: Chooser) -> Any:
    """One to three structural mutations of a parsed scenario."""
    data = copy.deepcopy(data)
    for _ in range(c.integer(1, 3)):
        paths = _paths(data)
        path = c.choice(paths)
        target = _get(data, path)
        op = c.choice(("value", "value", "value", "delete", "extra", "nest", "name",
                       "blowup", "size"))  # fmt: skip
        if op == "value":
            data = _set(data, path, c.choice(HOSTILE_VALUES))
        elif op == "delete" and path:
            parent = _get(data, path[:-1])
            del parent[path[-1]]
        elif op == "extra" and isinstance(target, dict):
            target[c.choice(("colour", "x", "budgets", "seed_", "ünï"))] = c.choice(HOSTILE_VALUES)
        elif op == "nest":
            data = _set(data, path, _nest(target, c.choice((3, 40, 200))))
        elif op == "name" and isinstance(target, str):
            data = _set(data, path, c.choice(UNKNOWN_NAMES))
        elif op == "blowup" and isinstance(target, list) and target:
            data = _set(data, path, target * c.choice((2, 50, 300)))
        elif op == "size" and isinstance(data, dict):
            _oversize(data, c)
    return data


def _oversize(data: dict[str, Any], c: Chooser) -> None:
    which = c.choice(("grid", "duration", "samples", "budgets", "dt"))
    if which == "grid" and isinstance(data.get("workspace"), dict):
        n = c.choice((1000, 100_000, 10**9))
        data["workspace"]["grid"] = {"rows": n, "cols": n, "cell_m": 1.0}
    elif which == "duration":
        data["duration_s"] = c.choice((1e6, 1e7, 1e9, 86400.0))
    elif which == "samples":
        data["local_comm"] = {"max_samples": c.choice((10**6, 10**8, 10**12))}
    elif which == "budgets":
        data["budgets"] = c.choice(({"grid_cells": 1}, {"ticks": 0}, {"nope": 5},
                                    {"robots": -3}, {"people": "many"}))  # fmt: skip
    else:
        data["dt_s"] = c.choice((1e-9, 1e-4, 0.0, 100.0))


def mutate_text(text: str, c: Chooser) -> bytes:
    """Byte-level damage to YAML text."""
    raw = text.encode()
    op = c.choice(("truncate", "insert", "tab", "utf8", "bomb", "colon", "empty"))
    at = c.integer(0, max(0, len(raw) - 1))
    if op == "truncate":
        return raw[:at]
    if op == "insert":
        return raw[:at] + c.choice((b"{", b"]", b"&a", b"*b", b"!!python/object", b"\n  - ",
                                    b": :", b"\"", b"%YAML 9")) + raw[at:]  # fmt: skip
    if op == "tab":
        return raw.replace(b"  ", b"\t", 1 + at % 5)
    if op == "utf8":
        return raw[:at] + b"\xff\xfe\xc3" + raw[at:]
    if op == "bomb":
        lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
        lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
        return ("\n".join(lines) + "\n").encode() + raw
    if op == "colon":
        return raw.replace(b":", b"", 1 + at % 3)
    return b""


def formula_texts() -> list[str]:
    lines = [s.strip() for s in BENCH.read_text(encoding="utf-8").splitlines()]
    return [s for s in lines if s and not s.startswith("#")]


def mutate_formula(text: str, c: Chooser) -> str:
    alphabet = "()!&|-><[]XFGURWM ap01☃\x00\t"
    for _ in range(c.integer(1, 3)):
        op = c.choice(("insert", "delete", "swap", "nest", "unicode"))
        at = c.integer(0, max(0, len(text) - 1))
        if op == "insert":
            text = text[:at] + c.choice(alphabet) + text[at:]
        elif op == "delete" and text:
            text = text[:at] + text[at + 1 :]
        elif op == "swap" and len(text) > 1:
            text = text[:at] + text[at + 1 : at + 2] + text[at : at + 1] + text[at + 2 :]
        elif op == "nest":
            k = c.choice((5, 50, 2000))
            text = "(" * k + text + ")" * k
        else:
            text = text[:at] + c.choice(("é", "∧", "□", "\u202e", "\ufeff")) + text[at:]
    return text


_HOA_CACHE: list[str] = []


def hoa_text() -> str:
    """A translated automaton's HOA text (the seed of the HOA mutations)."""
    if not _HOA_CACHE:
        from ltlfleet.automata import to_hoa, translate
        from ltlfleet.logic import parse

        _HOA_CACHE.append(to_hoa(translate(parse("[]<> a && [] (b -> X !a)")), name="x"))
    return _HOA_CACHE[0]


def mutate_hoa(text: str, c: Chooser) -> str:
    lines = text.splitlines()
    for _ in range(c.integer(1, 3)):
        i = c.integer(0, len(lines) - 1)
        op = c.choice(("drop", "dup", "edit", "num", "swap"))
        if op == "drop":
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "edit" and lines[i]:
            j = c.integer(0, len(lines[i]) - 1)
            lines[i] = lines[i][:j] + c.choice("[]{}!&|\"0123456789 -:tf") + lines[i][j + 1 :]
        elif op == "num":
            lines[i] = lines[i].replace(c.choice("0123"), c.choice(("99", "-1", "1e9",
                                                                    "18446744073709551616")))
        elif len(lines) > 1:
            j = c.integer(0, len(lines) - 1)
            lines[i], lines[j] = lines[j], lines[i]
        if not lines:
            break
    return "\n".join(lines) + "\n"


def _dump(data: Any) -> bytes:
    try:
        return yaml.safe_dump(data, allow_unicode=True, sort_keys=False).encode()
    except (yaml.YAMLError, RecursionError):
        return b"{}"


def _options(c: Chooser) -> list[str]:
    """Hostile command-line options for run/plan."""
    opt = c.choice(("--duration", "--seed", "--budget", "--strategy", "--robot", "none"))
    value = c.choice(("nan", "-5", "0", "inf", "1e400", "abc", "", "3", "grid_cells=0",
                      "ticks=1", "x=1", "rosie9", "comm-free", "☃"))  # fmt: skip
    return [] if opt == "none" else [opt, value]


def scenario_case(c: Chooser, commands: Sequence[str] = ("plan", "plan", "plan", "run")) -> Case:
    """A mutated example scenario given to plan (mostly) or a short run."""
    src = c.choice(EXAMPLES)
    text = src.read_text(encoding="utf-8")
    how = c.choice(("tree", "tree", "tree", "text", "options"))
    if how == "tree":
        body = _dump(mutate_tree(yaml.safe_load(text), c))
    elif how == "text":
        body = mutate_text(text, c)
    else:
        body = text.encode()
    command = c.choice(commands)
    argv = [command, "{dir}/scenario.yaml", "--quiet"]
    if command == "run":
        argv += ["--duration", "0.5", "--out", "{dir}/out"]
    if how == "options":
        argv += _options(c)
    return Case(f"scenario-{how}", tuple(argv), (("scenario.yaml", body),))


def formula_case(c: Chooser) -> Case:
    text = mutate_formula(c.choice(formula_texts()), c)
    if c.choice((True, False)):
        return Case("formula", ("translate", "--", text))
    return Case("formula-file", ("translate", "-F", "{dir}/f.ltl"),
                (("f.ltl", text.encode("utf-8", "surrogatepass")),))  # fmt: skip


def any_case(c: Chooser, commands: Sequence[str] = ("plan", "plan", "plan", "run")) -> Case:
    """A scenario case (3 in 4) or a formula case."""
    if c.integer(0, 3) == 0:
        return formula_case(c)
    return scenario_case(c, commands)
