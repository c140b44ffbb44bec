"""Safety shield: cost per call, and what it changes on seeded random episodes.

Part 1 times :func:`ltlfleet.control.shield.shield` per call (median of 5 batches,
process CPU time) in free space (the strategy's command passes), with sensed bodies
that are not closing in (passes after the fault check), next to a trap region (the
command is limited: the candidate lattice is checked), and with a walker closing in
(evasion: the lattice is ranked by predicted gap), each without and with an
acceleration bound.

Part 2 runs the seeded random episodes of the shield's tests (tests/support/episodes.py:
4x4-7x7 grids, 2-3 robots, 1-3 walkers that do not react, adversarial drivers on half,
a_max on half) under a strategy with the shield on and off, and counts contact onsets
by fault (trace-based: at onset the robot's own velocity closes on the other body),
obstacle contacts, trap entries and the CPU time of the runs.

    python benchmarks/shield.py [--seeds 30] [--strategy nominal] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from ltlfleet.automata.translate import translate
from ltlfleet.control.shield.filter import ShieldInput, shield, shield_map
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import MovingDisc, Pose
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world import grid_workspace, transition_system
from ltlfleet.world.config import ShieldParams

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support.contacts import contacts
from support.episodes import random_episode, with_shield


def _time_us(m: Any, x: ShieldInput, cmd: Command, n: int = 500) -> tuple[float, str]:
    samples = []
    for _ in range(5):
        t0 = time.process_time()
        for _ in range(n):
            res = shield(m, x, cmd)
        samples.append((time.process_time() - t0) / n * 1e6)
    return statistics.median(samples), res.action


def timing() -> dict[str, dict[str, Any]]:
    ws = grid_workspace(6, 6, 1.0, obstacle_cells=["R15"])
    task = compile_task(transition_system(ws), translate(parse("[]<> R36 && []<> R6 && [] !R2")))
    b = task.initial_buchi(0)
    out: dict[str, dict[str, Any]] = {}
    for a_max in (None, 1.0):
        m = shield_map(task, ws, UnicycleParams(a_max_mps2=a_max), 0.15, 0.1, ShieldParams())
        go = Command(0.35, 0.0)
        moving = Command(0.35, 0.0) if a_max is not None else Command()
        cases = {
            "free space": (ShieldInput(Pose(0.5, 0.5, math.pi / 2), moving, 0, b), go),
            "bodies not closing": (ShieldInput(Pose(0.5, 0.5, math.pi / 2), moving, 0, b, (
                MovingDisc(1.3, 0.6, 0.25, 0.3, 0.0), MovingDisc(0.6, 1.5, 0.15, 0.0, 0.2))), go),
            "next to a trap": (ShieldInput(Pose(0.97, 0.5, 0.0), moving, 0, b), go),
            "walker closing in": (ShieldInput(Pose(0.5, 2.5, 0.0), moving, 12, task.advance(
                b, 12), (MovingDisc(0.5, 3.3, 0.25, 0.0, -0.5),)), Command()),
        }  # fmt: skip
        for name, (x, cmd) in cases.items():
            us, action = _time_us(m, x, cmd)
            out[f"{name}, a_max={a_max}"] = {"us_per_call": round(us, 1), "action": action}
    return out


def episodes(seeds: int, strategy: str) -> dict[str, Any]:
    keys = ("at_fault", "passive", "person", "obstacle", "trap_entries", "cpu_s")
    tot: dict[str, dict[str, float]] = {m: dict.fromkeys(keys, 0.0) for m in ("on", "off")}
    for seed in range(seeds):
        sc = random_episode(seed)
        for mode in ("on", "off"):
            t0 = time.process_time()
            res = run_scenario(with_shield(sc, mode == "on"), strategy=strategy)
            cpu = time.process_time() - t0
            c = contacts(res)
            row = tot[mode]
            row["at_fault"] += c.at_fault
            row["passive"] += c.passive
            row["person"] += c.person
            row["obstacle"] += c.obstacle
            row["trap_entries"] += sum(s.trap_entries for s in res.stats)
            row["cpu_s"] += cpu
    robot_hours = sum(len(random_episode(s).robots) * 30.0 for s in range(seeds)) / 3600.0
    for row in tot.values():
        row["person_per_robot_hour"] = round(row["person"] / robot_hours, 1)
        row["cpu_s"] = round(row["cpu_s"], 2)
    return {"seeds": seeds, "strategy": strategy, "robot_hours": round(robot_hours, 3), **tot}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--strategy", default="nominal")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    t = timing()
    print(f"{'case':<40} {'us/call':>9}  action")
    for name, row in t.items():
        print(f"{name:<40} {row['us_per_call']:>9.1f}  {row['action']}")
    e = episodes(args.seeds, args.strategy)
    print(f"\n{args.seeds} episodes, {args.strategy}, {e['robot_hours']} robot-hours")
    cols = ("at_fault", "passive", "person", "person_per_robot_hour", "obstacle",
            "trap_entries", "cpu_s")  # fmt: skip
    print(f"{'shield':<8}" + "".join(f"{c:>22}" for c in cols))
    for mode in ("on", "off"):
        print(f"{mode:<8}" + "".join(f"{e[mode][c]:>22}" for c in cols))
    if args.json is not None:
        args.json.write_text(json.dumps({"timing": t, "episodes": e}, indent=2) + "\n")


if __name__ == "__main__":
    main()
