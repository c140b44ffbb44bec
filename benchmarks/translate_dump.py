"""Dump the HOA of the cross-check's random formulas, to compare translator versions.

For the first ``--count`` formulas of ``formula_stream(--seed)`` (the generator of
``benchmarks/crosscheck.py``, so seed 3 gives the first formulas of the recorded
seed-3 cross-check run) writes, for ``f`` and ``!f``, with and without the formula
simplifier, the automaton in HOA; for every 5th formula also ``f`` with its first three
atoms as an exclusive group (as ``tests/automata/test_crosscheck.py`` checks). A
speed-up that leaves every automaton byte-identical leaves the recorded cross-check
valid: run this before and after a change and compare the files (``cmp``).

    python benchmarks/translate_dump.py --count 3000 --seed 3 -o before.hoa
    python benchmarks/translate_dump.py --count 3000 --seed 3 -o after.hoa
    cmp before.hoa after.hoa
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ltlfleet.automata import to_hoa, translate
from ltlfleet.logic import Formula, Not
from support.crosscheck import formula_stream


def dump(f: Formula, i: int) -> list[str]:
    """The HOA texts of the variants of formula number ``i``."""
    out = []
    for tag, g in (("f", f), ("!f", Not(f))):
        for simp in (True, False):
            name = f"#{i} {tag}{'' if simp else ' nosimp'}"
            out.append(to_hoa(translate(g, simplify=simp), name=name))
    atoms = sorted(f.atoms())
    if i % 5 == 0 and len(atoms) >= 2:
        out.append(to_hoa(translate(f, exclusive=[atoms[:3]]), name=f"#{i} f exclusive"))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("-o", "--output", type=Path, required=True)
    ap.add_argument("--progress", type=int, default=500)
    args = ap.parse_args(argv)
    start = time.perf_counter()
    with args.output.open("w", encoding="utf-8") as fh:
        for i, f in enumerate(formula_stream(args.seed, args.count)):
            fh.write("".join(dump(f, i)))
            if (i + 1) % args.progress == 0:
                print(f"{i + 1} formulas, {time.perf_counter() - start:.0f} s", flush=True)
    wall = time.perf_counter() - start
    print(f"{args.count} formulas (seed {args.seed}): {wall:.1f} s wall, "
          f"{time.process_time():.1f} s CPU -> {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
