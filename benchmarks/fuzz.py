"""The seeded fuzz campaign: many more hostile cases than CI runs, with their figures.

Each case (tests/fuzz/cases.py: mutated example scenarios given to ``plan`` or a short
``run``, mutated formulas given to ``translate``) runs in a forked child with an
address-space limit (tests/fuzz/harness.py); mutated HOA texts are parsed in-process.
Prints the outcomes per kind and exit status, the worst peak RSS and wall time, and
every case that broke the contract (status outside docs/exit-codes.md, a traceback, no
message, over the memory budget, killed).

    python benchmarks/fuzz.py [--cases 1000] [--hoa 1000] [--seed 0] [--json fuzz.json]

The figures in docs/benchmarks.md ("Fuzzing") come from this script.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "fuzz"))

from cases import RandomChooser, any_case, hoa_text, mutate_hoa
from harness import run_forked

from ltlfleet.automata import parse_hoa_many
from ltlfleet.errors import LtlfleetError


def campaign(cases: int, hoa: int, seed: int) -> dict[str, Any]:
    outcomes: Counter[tuple[str, str]] = Counter()
    failures: list[dict[str, Any]] = []
    worst_rss, worst_wall, worst_cpu, slowest = 0.0, 0.0, 0.0, ""
    for k in range(cases):
        case = any_case(RandomChooser(random.Random(f"{seed}-{k}")))
        t0 = time.perf_counter()
        o = run_forked(case)
        wall = time.perf_counter() - t0
        worst_rss, worst_cpu = max(worst_rss, o.peak_rss_mib), max(worst_cpu, o.cpu_s)
        if wall > worst_wall:
            worst_wall, slowest = wall, f"{case.kind} {' '.join(case.argv)[:120]}"
        status = f"signal {o.signal}" if o.signal is not None else str(o.status)
        outcomes[(case.kind, status)] += 1
        if o.problems():
            failures.append({"case": k, "kind": case.kind, "argv": list(case.argv),
                             "problems": o.problems(), "stderr": o.stderr[-500:]})  # fmt: skip
    hoa_outcomes: Counter[str] = Counter()
    base = hoa_text()
    for k in range(hoa):
        text = mutate_hoa(base, RandomChooser(random.Random(f"hoa-{seed}-{k}")))
        try:
            parse_hoa_many(text)
            hoa_outcomes["read"] += 1
        except LtlfleetError as exc:
            hoa_outcomes[f"refused (exit {exc.exit_status})"] += 1
        except Exception as exc:  # a bug: recorded, not hidden
            hoa_outcomes["traceback"] += 1
            failures.append({"case": k, "kind": "hoa", "problems": [repr(exc)]})
    return {"cases": cases, "hoa_cases": hoa, "seed": seed,
            "outcomes": {f"{kind} -> {st}": n for (kind, st), n in sorted(outcomes.items())},
            "hoa_outcomes": dict(hoa_outcomes), "worst_peak_rss_mib": worst_rss,
            "worst_wall_s": worst_wall, "worst_cpu_s": worst_cpu, "slowest": slowest,
            "failures": failures}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--hoa", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    out = campaign(args.cases, args.hoa, args.seed)
    out["wall_s"] = time.perf_counter() - t0
    print(f"{out['cases']} command cases + {out['hoa_cases']} HOA texts, seed {out['seed']}, "
          f"{out['wall_s']:.0f} s")
    print("| case kind -> exit status | cases |\n|---|---|")
    for key, n in out["outcomes"].items():
        print(f"| {key} | {n} |")
    print(f"HOA: {out['hoa_outcomes']}")
    print(f"worst peak RSS {out['worst_peak_rss_mib']:.0f} MiB, worst CPU "
          f"{out['worst_cpu_s']:.1f} s, "
          f"worst wall {out['worst_wall_s']:.1f} s ({out['slowest']})")
    print(f"cases breaking the contract: {len(out['failures'])}")
    for f in out["failures"][:20]:
        print(f"  {f}")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 1 if out["failures"] else 0


if __name__ == "__main__":
    sys.exit(main())
