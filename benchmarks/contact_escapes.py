"""Robot-person contacts of eval episodes: was there a way out when the walker was sensed?

For every robot-person contact onset of an episode, go back to the tick at which that
walker entered the robot's sensing disc (the start of the approach that ended in the
contact) and ask: is there a command (v, w) of a 9 x 9 lattice over the robot's bounds
that, held for ``--horizon`` seconds from there, keeps the robot's footprint off every
person (each extrapolated in a straight line at the velocity it had then), off the
static obstacles and blocked regions and its centre inside the workspace? A "no" means
that, sensed where it was, the walker could not be avoided by any steady manoeuvre (the
unicycle cannot step sideways); a "yes" is an upper bound on what a strategy could have
done (walkers turn at their goals; trap regions are not checked).

    nice -n 15 python benchmarks/contact_escapes.py --family crowd --index 16 --duration 120
    python benchmarks/contact_escapes.py --index 0 --index 3 --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from ltlfleet.eval import EpisodeSpec, parse_strategy
from ltlfleet.eval.episode import episode_scenario
from ltlfleet.geometry.arrays import shape_set
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.runtime.tick_loop import RunResult
from ltlfleet.world.scenario import Scenario, build_workspace

LATTICE = 9


def _approach_start(res: RunResult, i: int, j: int, k: int, radius_m: float) -> int:
    """The first tick of the unbroken run of ticks up to ``k`` with person j sensed by i."""
    tr = res.trace
    s = k
    while s > 0 and math.dist(tr.people[s - 1, j][:2], tr.robots[s - 1, i, :2]) <= radius_m:
        s -= 1
    return s


def _escapes(res: RunResult, sc: Scenario, i: int, s: int, horizon_s: float) -> bool:
    """Whether some held lattice command avoids every person and obstacle from tick s."""
    tr, robot = res.trace, sc.robots[i]
    dt = float(tr.times_s[1] - tr.times_s[0])
    ws = build_workspace(sc)
    static = shape_set(list(ws.obstacles) + [ws.regions[b].shape for b in sorted(ws.blocked)])
    b = ws.bounds
    people = tr.people[s, :, :2]
    vel = (people - tr.people[max(s - 1, 0), :, :2]) / dt
    reach = robot.footprint_radius_m + np.array([p.radius_m for p in sc.people])
    x0, y0, th0 = (float(c) for c in tr.robots[s, i, :3])
    steps = max(1, round(horizon_s / dt))
    t = np.arange(1, steps + 1) * dt
    for v in np.linspace(-robot.v_max_mps, robot.v_max_mps, LATTICE):
        for w in np.linspace(-robot.w_max_radps, robot.w_max_radps, LATTICE):
            th = th0 + w * t
            x = x0 + np.cumsum(v * dt * np.cos(th))
            y = y0 + np.cumsum(v * dt * np.sin(th))
            q = people[None, :, :] + t[:, None, None] * vel[None, :, :]
            gap = np.hypot(q[..., 0] - x[:, None], q[..., 1] - y[:, None]) - reach[None, :]
            if (gap < 0).any():
                continue
            xy = np.stack([x, y], axis=1)
            if not static.empty and (static.distances(xy) < robot.footprint_radius_m).any():
                continue
            if ((x < b.xmin_m) | (x > b.xmax_m) | (y < b.ymin_m) | (y > b.ymax_m)).any():
                continue
            return True
    return False


def contacts(sc: Scenario, horizon_s: float) -> list[dict[str, Any]]:
    """One row per robot-person contact onset of the run of ``sc``."""
    res = run_scenario(sc)
    names = [r.name for r in sc.robots]
    people = [p.name for p in sc.people]
    rows = []
    for e in res.events:
        if e.kind != "collision" or "with person " not in e.detail:
            continue
        i = names.index(e.robot)
        j = people.index(e.detail.split("with person ")[1].split(";")[0])
        k = int(np.searchsorted(res.trace.times_s, e.time_s - 1e-9))
        s = _approach_start(res, i, j, k, sc.robots[i].sensing_radius_m)
        rows.append({
            "time_s": round(e.time_s, 1), "robot": e.robot, "person": people[j],
            "sensed_before_s": round(float(res.trace.times_s[k] - res.trace.times_s[s]), 1),
            "person_speed_mps": round(float(np.hypot(*(res.trace.people[s, j, :2]
                                                       - res.trace.people[max(s - 1, 0), j, :2])))
                                      / float(res.trace.times_s[1] - res.trace.times_s[0]), 2),
            "escape": _escapes(res, sc, i, s, horizon_s),
        })  # fmt: skip
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="crowd")
    ap.add_argument("--index", type=int, action="append", help="episode index (repeatable)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--strategy", default="comm-free")
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--horizon", type=float, default=3.0, help="seconds a command is held")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args(argv)
    out: list[dict[str, Any]] = []
    for index in args.index or [0]:
        strategy, mods = parse_strategy(args.strategy)
        spec = EpisodeSpec(args.family, index, args.seed, strategy, args.duration, **mods)
        sc, _, _ = episode_scenario(spec)
        for row in contacts(sc, args.horizon):
            row["episode"] = spec.id
            out.append(row)
            print(f"{spec.id} t={row['time_s']} {row['robot']}-{row['person']}: sensed "
                  f"{row['sensed_before_s']} s before at {row['person_speed_mps']} m/s; "
                  f"escape: {'yes' if row['escape'] else 'no'}")
    n = sum(r["escape"] for r in out)
    print(f"{n} of {len(out)} contacts had a held command that avoided every walker "
          f"(straight-line), obstacle and the boundary for {args.horizon:g} s")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
