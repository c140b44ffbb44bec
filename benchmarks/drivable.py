"""Nominal control without people on seeded random grids: trap entries and deviations.

Runs ``--episodes`` one-robot scenarios from tests/support/drivable_grids.py (4- and
8-connectivity, random start headings and offsets) under the ``nominal`` strategy and
counts trap entries, ``deviation`` events (and those whose detail says the tracked Büchi
set left the plan's), and robots that completed at least one suffix cycle.

    python benchmarks/drivable.py --episodes 200
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ltlfleet.runtime.setup import run_scenario
from support.drivable_grids import random_grid_scenario


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--max-side", type=int, default=7)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    totals: Counter[str] = Counter()
    bad: list[int] = []
    for seed in range(args.first_seed, args.first_seed + args.episodes):
        sc = random_grid_scenario(seed, max_side=args.max_side)
        res = run_scenario(sc)
        kinds = Counter(e.kind for e in res.events)
        off_plan = sum(
            1 for e in res.events if e.kind == "deviation" and "left the plan" in e.detail
        )
        traps = sum(s.trap_entries for s in res.stats)
        totals[f"episodes_c{sc.connectivity}"] += 1
        totals["trap_entries"] += traps
        totals["deviations"] += kinds["deviation"]
        totals["deviations_off_plan_buchi"] += off_plan
        totals["recoveries"] += kinds.get("recovery", 0)
        totals["robots_with_cycle"] += sum(1 for s in res.stats if s.plan_laps >= 1)
        if traps or off_plan:
            bad.append(seed)
    print("| quantity | value |\n|---|---|")
    for k in sorted(totals):
        print(f"| {k} | {totals[k]} |")
    print(f"| seeds with a trap entry or off-plan deviation | {bad[:20]} |")
    if args.json:
        args.json.write_text(json.dumps({"totals": dict(totals), "bad_seeds": bad}, indent=1))


if __name__ == "__main__":
    main()
