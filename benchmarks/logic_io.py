"""Benchmark: LTL syntax and automaton I/O over benchmarks/data/bench.ltl.

For every formula: parse, print (Spot syntax), NNF, simplify (first call; the
simplifier memoises, so later calls on the same formula are free), and, for the
translated automaton, HOA write and HOA read. Prints one row per stage with the
median and maximum microseconds per formula, plus the total formula size before
and after simplification, and writes the same as JSON with ``--json PATH``.

    python benchmarks/logic_io.py [--file PATH] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

from ltlfleet.automata import parse_hoa, to_hoa, translate
from ltlfleet.logic import Formula, nnf, parse, simplify, to_spot

DEFAULT_FILE = Path(__file__).resolve().parent / "data" / "bench.ltl"


def _tree_size(f: Formula) -> int:
    return 1 + sum(_tree_size(c) for c in f.children)


T = TypeVar("T")


def _timed(fn: Callable[[], T]) -> tuple[T, float]:
    """``fn()`` and the microseconds it took."""
    t0 = time.perf_counter()
    out = fn()
    return out, (time.perf_counter() - t0) * 1e6


def run(path: Path) -> dict[str, Any]:
    lines = [s.strip() for s in path.read_text().splitlines()]
    texts = [s for s in lines if s and not s.startswith("#")]
    stages: dict[str, list[float]] = {k: [] for k in ("parse", "print", "nnf", "simplify")}
    stages |= {"hoa_write": [], "hoa_read": []}
    size_in = size_out = 0
    for text in texts:
        f, us = _timed(partial(parse, text))
        stages["parse"].append(us)
        stages["print"].append(_timed(partial(to_spot, f))[1])
        stages["nnf"].append(_timed(partial(nnf, f))[1])
        s, us = _timed(partial(simplify, f))
        stages["simplify"].append(us)
        size_in += _tree_size(f)
        size_out += _tree_size(s)
        nba = translate(f)
        hoa, us = _timed(partial(to_hoa, nba))
        stages["hoa_write"].append(us)
        stages["hoa_read"].append(_timed(partial(parse_hoa, hoa))[1])
    return {
        "formulas": len(texts),
        "tree_size_before_simplify": size_in,
        "tree_size_after_simplify": size_out,
        "stages_us": {
            k: {"median": statistics.median(v), "max": max(v)} for k, v in stages.items()
        },
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", type=Path, default=DEFAULT_FILE)
    ap.add_argument("--json", type=Path, help="write the figures as JSON here")
    args = ap.parse_args()
    result = run(args.file)
    print(f"{result['formulas']} formulas from {args.file.name}")
    print(f"{'stage':<10} {'median us':>10} {'max us':>10}")
    for name, st in result["stages_us"].items():
        print(f"{name:<10} {st['median']:>10.1f} {st['max']:>10.1f}")
    print(
        "tree size before/after simplify: "
        f"{result['tree_size_before_simplify']} / {result['tree_size_after_simplify']}"
    )
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
