"""Benchmark: LTL translation of formulas with many atoms, enumerated vs symbolic letters.

Families (issue 13, item 3):

* ``pairs k``: ``GF(a1 & !b1) & ... & GF(ak & !bk) & G(a1 -> X b2) & ... & G(ak -> X b1)``
  (2k atoms);
* ``resp k``: ``G(a1 -> F b1) & ... & G(ak -> F bk)`` (2k atoms);
* ``random``: 20-atom formulas with small automata (``support.crosscheck.many_atom_formula``:
  a random temporal skeleton whose places are Boolean formulas sharing atoms).

Each formula is translated in a fresh process (``--timeout`` seconds each) three ways:
enumerated letters with the default budget (``enum``), enumerated with the alphabet
budget raised to 2**20 (``enum-2^20``), and BDD letter sets (``sym``). Prints a table
(states, edges, seconds, or why there is none) and writes ``--json``.

    python benchmarks/translate_symbolic.py [--timeout 60] [--random 12] [--seed 1]
        [--pairs 6,8,9] [--resp 6,8] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ltlfleet.logic import parse
from support.crosscheck import many_atom_formula

MODES = ("enum", "enum-2^20", "sym")

_WORKER = """
import json, sys, time
from ltlfleet.automata import translate
from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets
from ltlfleet.logic import parse
text, mode = sys.argv[1], sys.argv[2]
budgets = Budgets(alphabet_letters=1 << 20) if mode == "enum-2^20" else Budgets()
f = parse(text)
t0 = time.perf_counter()
try:
    nba = translate(f, symbolic=(mode == "sym"), budgets=budgets)
    out = {"states": nba.num_states, "edges": nba.num_edges}
except BudgetExceededError as e:
    out = {"error": str(e).split(";")[0]}
out["seconds"] = round(time.perf_counter() - t0, 3)
print(json.dumps(out))
"""


def pairs(k: int) -> str:
    gf = [f"GF(a{i} & !b{i})" for i in range(1, k + 1)]
    nxt = [f"G(a{i} -> X b{i % k + 1})" for i in range(1, k + 1)]
    return " & ".join(gf + nxt)


def resp(k: int) -> str:
    return " & ".join(f"G(a{i} -> F b{i})" for i in range(1, k + 1))


def run(text: str, mode: str, timeout: float) -> dict[str, object]:
    try:
        done = subprocess.run(
            [sys.executable, "-c", _WORKER, text, mode],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {timeout:.0f} s"}
    if done.returncode != 0:
        return {"error": (done.stderr.strip().splitlines() or ["crashed"])[-1]}
    result: dict[str, object] = json.loads(done.stdout)
    return result


def _cell(r: dict[str, object]) -> str:
    if "error" in r:
        err = str(r["error"])
        return "budget" if err.startswith("alphabet_letters") else err
    return f"{r['states']}/{r['edges']} {r['seconds']:.2f}s"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--random", type=int, default=12, help="random 20-atom formulas")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pairs", default="6,8,9")
    ap.add_argument("--resp", default="6,8")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    items = [(f"pairs {k}", pairs(int(k))) for k in args.pairs.split(",") if k]
    items += [(f"resp {k}", resp(int(k))) for k in args.resp.split(",") if k]
    rng = random.Random(args.seed)
    items += [(f"random #{i}", str(many_atom_formula(rng))) for i in range(args.random)]
    rows = []
    print(f"{'formula':12} {'atoms':>5}  " + "  ".join(f"{m:>24}" for m in MODES), flush=True)
    for name, text in items:
        atoms = len(parse(text).atoms())
        results = {m: run(text, m, args.timeout) for m in MODES}
        rows.append({"name": name, "formula": text, "atoms": atoms, **results})
        cells = "  ".join(f"{_cell(results[m]):>24}" for m in MODES)
        print(f"{name:12} {atoms:>5}  {cells}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
