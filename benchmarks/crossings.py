"""Walkers crossing open space toward a robot: how often is the robot touched?

Seeded random crossings on an open 7 x 7 grid (docs/shield.md, "Getting out of the
way"): one robot starts at rest in the middle, with a task that makes it drive
(``[]<> A && []<> B`` with A and B random cells); one scripted walker, who does not
look at robots, walks a straight line through the robot's start point (offset
sideways by up to ``--offset`` m) from a random direction at a random speed in
``--speeds``, starting after a random delay. Each crossing runs under every strategy
given, shielded (and unshielded with ``--baseline``); the table counts the robot-person
contacts and the at-fault ones.

    nice -n 15 python benchmarks/crossings.py --n 24 --strategies local-comm,comm-free
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.scenario import Scenario, scenario_from_dict

SIDE = 7


def crossing(seed: int, strategy: str, *, shield: bool, speeds: tuple[float, float],
             offset_m: float, idle: bool = False) -> Scenario:  # fmt: skip
    """The seeded crossing ``seed`` under ``strategy`` (``idle``: the robot's task keeps
    it in its start cell, so the walker meets it there)."""
    rng = np.random.default_rng([11, seed])
    cx = cy = SIDE / 2
    a = float(rng.uniform(-math.pi, math.pi))
    speed = float(rng.uniform(*speeds))
    off = float(rng.uniform(-offset_m, offset_m))
    ox, oy = -off * math.sin(a), off * math.cos(a)
    dx, dy = 3.0 * math.cos(a), 3.0 * math.sin(a)
    walk = [[cx + ox - dx, cy + oy - dy], [cx + ox + dx, cy + oy + dy]]
    cells = rng.choice([c for c in range(1, SIDE * SIDE + 1) if c != 25], size=2, replace=False)
    task = "[]<> R25 && [] !R18" if idle else f"[]<> R{cells[0]} && []<> R{cells[1]}"
    return scenario_from_dict({
        "name": f"crossing-{seed}",
        "workspace": {"grid": {"rows": SIDE, "cols": SIDE, "cell_m": 1.0}},
        "robots": [{"name": "r", "task": task,
                    "start": {"x_m": cx, "y_m": cy,
                              "theta_rad": float(rng.uniform(-math.pi, math.pi))}}],
        "people": [{"name": "w", "motion": {"kind": "scripted", "waypoints": walk,
                                           "speed_mps": speed,
                                           "start_s": float(rng.uniform(0.0, 3.0)),
                                           "loop": True}}],
        "strategy": strategy, "duration_s": 14, "dt_s": 0.1, "seed": seed,
        "shield": {"enabled": shield},
    })  # fmt: skip


def random_walkers(seed: int, strategy: str, *, shield: bool, speeds: tuple[float, float],
                   side: int = 4, walkers: int = 2, duration_s: float = 40.0) -> Scenario:
    """A robot driving ``[]<> A && []<> B`` on a small open grid among random walkers."""
    rng = np.random.default_rng([12, seed])
    cells = rng.choice(side * side, size=2 + walkers, replace=False)

    def centre(c: int) -> list[float]:
        return [c % side + 0.5, c // side + 0.5]

    people = [{"name": f"w{k}", "motion": {"kind": "random-walk", "start": centre(int(c)),
                                          "speed_mps": float(rng.uniform(*speeds))}}
              for k, c in enumerate(cells[2:])]  # fmt: skip
    x, y = centre(int(cells[0]))
    goal = int(cells[1]) + 1
    return scenario_from_dict({
        "name": f"walkers-{seed}",
        "workspace": {"grid": {"rows": side, "cols": side, "cell_m": 1.0}},
        "robots": [{"name": "r", "task": f"[]<> R{goal} && []<> R{int(cells[0]) + 1}",
                    "start": {"x_m": x, "y_m": y,
                              "theta_rad": float(rng.uniform(-math.pi, math.pi))}}],
        "people": people, "strategy": strategy, "duration_s": duration_s, "dt_s": 0.1,
        "seed": seed, "shield": {"enabled": shield},
    })  # fmt: skip


def person_contacts(sc: Scenario) -> tuple[int, int]:
    """(robot-person contact onsets, those at fault) of one run."""
    res = run_scenario(sc)
    hits = [e for e in res.events if e.kind == "collision" and "with person" in e.detail]
    return len(hits), sum("at fault: none" not in e.detail for e in hits)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=24, help="crossings (seeds 0..n-1)")
    ap.add_argument("--strategies", default="local-comm,comm-free")
    ap.add_argument("--speeds", default="0.2,0.6", help="walker speed range, m/s")
    ap.add_argument("--offset", type=float, default=0.2, help="sideways offset range, m")
    ap.add_argument("--idle", action="store_true", help="the robot's task keeps it in place")
    ap.add_argument("--baseline", action="store_true", help="also run with the shield off")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args(argv)
    lo, hi = (float(s) for s in args.speeds.split(","))
    rows: list[dict[str, Any]] = []
    for strategy in args.strategies.split(","):
        for shield in (True, False) if args.baseline else (True,):
            hit_seeds, n, fault = [], 0, 0
            for seed in range(args.n):
                sc = crossing(seed, strategy, shield=shield, speeds=(lo, hi), offset_m=args.offset,
                              idle=args.idle)
                c, f = person_contacts(sc)
                n, fault = n + c, fault + f
                if c:
                    hit_seeds.append(seed)
            rows.append({"strategy": strategy, "shield": shield, "crossings": args.n,
                         "touched": len(hit_seeds), "contacts": n, "at_fault": fault,
                         "touched_seeds": hit_seeds})  # fmt: skip
            print(f"{strategy:12s} shield {'on ' if shield else 'off'}: {len(hit_seeds)} of "
                  f"{args.n} crossings touched ({n} contacts, {fault} at fault); "
                  f"seeds {hit_seeds}")  # fmt: skip
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
