"""The shield alone against blind random walkers in open space (tests/support/shield_duels.py).

For each walker speed and strategy command (hold still, drive on), N seeded encounters:
how many touch the robot, how many of those at fault, and how often the applied speed
reverses, with the evasion on and off.

    nice -n 15 python benchmarks/shield_duels.py --n 200
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ltlfleet.dynamics import Command
from support.shield_duels import duel, duel_map


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200, help="encounters per row")
    ap.add_argument("--speeds", default="0.3,0.45,0.6", help="walker speeds, m/s")
    ap.add_argument("--turn-std", type=float, default=1.0, help="walker heading diffusion")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args(argv)
    rows = []
    for evade in (True, False):
        m = duel_map(evade=evade)
        for name, cmd in (("hold", Command()), ("drive", Command(0.35, 0.0))):
            for speed in (float(s) for s in args.speeds.split(",")):
                out = [duel(m, s, speed_mps=speed, proposed=cmd, turn_std_radps=args.turn_std)
                       for s in range(args.n)]  # fmt: skip
                row = {"evade": evade, "command": name, "walker_mps": speed, "n": args.n,
                       "touched": sum(d.touched for d in out),
                       "at_fault": sum(d.at_fault for d in out),
                       "reversals": sum(d.reversals for d in out)}  # fmt: skip
                rows.append(row)
                print(f"evade {'on ' if evade else 'off'} {name:5s} walker {speed:.2f} m/s: "
                      f"{row['touched']:3d} of {args.n} touched, {row['at_fault']} at fault, "
                      f"{row['reversals']} reversals")  # fmt: skip
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
