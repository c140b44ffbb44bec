"""Standoffs: seeded corridor swaps and two-room layouts under the live strategies.

Each episode is a scenario of ``tests/support/corridors.py``: ``corridor`` (two robots
swap rooms through a one-cell corridor of 2-4 cells; every episode forces a swap) or
``rooms`` (four robots patrol a cell in each of two rooms split by a wall with two
one-cell doors). Per robot: suffix cycles completed within the duration, collisions,
trap entries and the longest time it stood still (within 0.25 m of one point, a proxy
for ``stalled_s`` until report schema v2 lands). Prints a table and the share of robots
that completed at least one cycle; ``--json`` writes every row.

    python benchmarks/standoffs.py [--family corridor|rooms] [--seeds 0-9]
        [--strategies comm-free,local-comm] [--duration 180] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ltlfleet.runtime.setup import run_scenario
from support.corridors import corridor_swap, longest_still_s, two_rooms


def _seeds(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi) + 1)) if hi else [int(x) for x in text.split(",")]


def episode(family: str, seed: int, strategy: str, duration_s: float) -> list[dict[str, Any]]:
    """One episode; a row per robot."""
    make = corridor_swap if family == "corridor" else two_rooms
    sc = make(seed, strategy=strategy, duration_s=duration_s)
    t0 = time.perf_counter()
    res = run_scenario(sc)
    wall = time.perf_counter() - t0
    return [
        {"family": family, "seed": seed, "strategy": strategy, "robot": st.name,
         "suffix_cycles": st.suffix_cycles, "collisions": st.collisions,
         "trap_entries": st.trap_entries,
         "still_s": round(longest_still_s(res.trace.robots[:, i, :2], sc.dt_s), 1),
         "wall_s": round(wall, 1)}
        for i, st in enumerate(res.stats)
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="corridor", choices=["corridor", "rooms"])
    ap.add_argument("--seeds", default="0-9")
    ap.add_argument("--strategies", default="comm-free,local-comm")
    ap.add_argument("--duration", type=float, default=180.0)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    rows: list[dict[str, Any]] = []
    print(f"{'family':9} {'seed':>4} {'strategy':10} {'robot':7} {'cycles':>6} {'coll':>4} "
          f"{'trap':>4} {'still_s':>7}")
    for strategy in args.strategies.split(","):
        for seed in _seeds(args.seeds):
            for r in episode(args.family, seed, strategy, args.duration):
                rows.append(r)
                print(f"{r['family']:9} {r['seed']:>4} {r['strategy']:10} {r['robot']:7} "
                      f"{r['suffix_cycles']:>6} {r['collisions']:>4} {r['trap_entries']:>4} "
                      f"{r['still_s']:>7}", flush=True)
    for strategy in args.strategies.split(","):
        mine = [r for r in rows if r["strategy"] == strategy]
        done = sum(1 for r in mine if r["suffix_cycles"] >= 1)
        print(f"{strategy}: {done}/{len(mine)} robots completed a cycle, "
              f"{sum(r['collisions'] for r in mine)} collisions, "
              f"{sum(r['trap_entries'] for r in mine)} trap entries, longest still "
              f"{max((r['still_s'] for r in mine), default=0.0)} s")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
