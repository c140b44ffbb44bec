"""Benchmark: ltlcross-style self-check of the translator on many random formulas.

Draws ``--count`` seeded formulas (randltl-style, tree sizes 1..30, 3-6 atoms, see
``tests/support/crosscheck.py``) and for each checks that the products of the
automata of ``f`` and ``!f`` (with and without the simplifier) are empty and that all
four agree with the exact lasso evaluator on ``--words`` random words. Every
counterexample is minimised and printed (add it to tests/automata/test_crosscheck.py).
Prints progress every 500 formulas and a summary; ``--max-seconds`` stops early (the
summary says how many were checked). ``--symbolic`` forces every translation onto
the BDD letter sets of :mod:`ltlfleet.automata.symbolic` (by default formulas of 3-6
atoms are translated over enumerated letters).

    python benchmarks/crosscheck.py [--count 20000] [--seed 1] [--words 10]
        [--max-seconds S] [--json PATH] [--progress N] [--symbolic]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from support.crosscheck import check, formula_stream, shrink


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=20_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--words", type=int, default=10)
    ap.add_argument("--max-seconds", type=float, default=0.0, help="stop after this long")
    ap.add_argument("--json", type=Path, help="write the summary as JSON here")
    ap.add_argument(
        "--progress", type=int, default=500, help="print (and write --json) every N formulas"
    )
    ap.add_argument(
        "--symbolic", action="store_true", help="force BDD letter sets in every translation"
    )
    args = ap.parse_args(argv)
    sym = True if args.symbolic else None
    start = time.perf_counter()
    failures: list[dict[str, str]] = []
    slowest = (0.0, "")
    checked = 0
    for i, f in enumerate(formula_stream(args.seed, args.count)):
        t0 = time.perf_counter()
        found = check(f, words=args.words, seed=i, symbolic=sym)
        dt = time.perf_counter() - t0
        slowest = max(slowest, (dt, str(f)))
        checked += 1
        if found is not None:
            small = shrink(
                f,
                lambda g, i=i: check(g, words=4 * args.words, seed=i, symbolic=sym) is not None,
            )
            again = check(small, words=4 * args.words, seed=i, symbolic=sym)
            reason = again.reason if again else found.reason
            failures.append({"formula": str(f), "minimised": str(small), "reason": reason})
            print(f"COUNTEREXAMPLE #{i}: {small}  ({reason})", flush=True)
        if checked % args.progress == 0:
            elapsed = time.perf_counter() - start
            print(
                f"{checked} checked, {len(failures)} counterexamples, {elapsed:.0f} s", flush=True
            )
            _write(args, checked, failures, elapsed, slowest)
        if args.max_seconds and time.perf_counter() - start > args.max_seconds:
            break
    elapsed = time.perf_counter() - start
    print(
        f"checked {checked} of {args.count} formulas (seed {args.seed}): "
        f"{len(failures)} counterexamples, {elapsed:.0f} s, slowest {slowest[0]:.1f} s"
    )
    _write(args, checked, failures, elapsed, slowest)
    return 1 if failures else 0


def _write(
    args: argparse.Namespace,
    checked: int,
    failures: list[dict[str, str]],
    elapsed: float,
    slowest: tuple[float, str],
) -> None:
    """The summary so far as JSON (written at every progress line, so a stopped run
    still leaves its figures)."""
    if not args.json:
        return
    summary = {
        "seed": args.seed,
        "requested": args.count,
        "checked": checked,
        "words_per_formula": args.words,
        "symbolic": bool(args.symbolic),
        "counterexamples": len(failures),
        "failures": failures,
        "seconds": round(elapsed, 1),
        "cpu_seconds": round(time.process_time(), 1),
        "slowest_s": round(slowest[0], 2),
        "slowest_formula": slowest[1],
    }
    args.json.write_text(json.dumps(summary, indent=2) + "\n")


if __name__ == "__main__":
    sys.exit(main())
