"""The ``orca`` baseline's sanity sweep: robots swapping places across a circle.

For n = 4..8 robots (0.15 m footprints, 0.35 m/s, 0.35 rad/s, 0.8 m sensing, 10 Hz) on a
2 m circle (random rotation, headings within 0.5 rad of the centre), each driving to its
antipode with the ORCA core and the unicycle conversion in closed loop
(tests/support/orca_circle.py), count the runs in which every robot arrived (within
0.2 m, in 90 s), the smallest centre distance between two robots over all runs (contact
below 0.30 m), the mean arrival time and the CPU time per ORCA decision. ``--no-deadlock``
turns the right-hand deadlock rule off, ``--perturbation`` sets its size.

    python benchmarks/orca_circle.py [--seeds 10] [--no-deadlock] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from ltlfleet.world.config import OrcaParams

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support.orca_circle import circle_swap


def sweep(seeds: int, params: OrcaParams) -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for n in range(4, 9):
        arrived, gaps, cpu, decisions = [], [], 0.0, 0
        for seed in range(seeds):
            t0 = time.process_time()
            res = circle_swap(n, seed, params)
            cpu += time.process_time() - t0
            decisions += n * len(res.poses)
            gaps.append(res.min_gap_m)
            if res.arrived_s is not None:
                arrived.append(res.arrived_s)
        rows.append({
            "robots": n, "runs": seeds, "all_arrived": len(arrived),
            "min_gap_m": round(min(gaps), 3), "contacts": sum(g < 0.30 for g in gaps),
            "mean_arrival_s": round(statistics.mean(arrived), 1) if arrived else None,
            "us_per_decision": round(cpu / decisions * 1e6),
        })  # fmt: skip
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--no-deadlock", action="store_true")
    ap.add_argument("--perturbation", type=float, default=OrcaParams().perturbation_mps)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    params = OrcaParams(perturbation_mps=args.perturbation,
                        deadlock_speed_mps=0.0 if args.no_deadlock else 0.01)  # fmt: skip
    rows = sweep(args.seeds, params)
    print("| robots | runs | all arrived | contacts | min gap (m) | mean arrival (s) "
          "| us/decision |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['robots']} | {r['runs']} | {r['all_arrived']} | {r['contacts']} | "
              f"{r['min_gap_m']} | {r['mean_arrival_s']} | {r['us_per_decision']} |")  # fmt: skip
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
