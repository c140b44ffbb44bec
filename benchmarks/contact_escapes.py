"""Robot-person contacts of eval episodes: was there a way out, and why was it not taken?

For every robot-person contact onset of an episode, go back to the tick at which that
walker entered the robot's sensing disc (the start of the approach that ended in the
contact) and ask two questions about the commands (v, w) of a 9 x 9 lattice over the
robot's bounds, each held from a tick on:

* ``escape`` (prediction): held for ``--horizon`` seconds from the sensing tick, does
  one keep the footprint off every person *extrapolated in a straight line* at the
  velocity it had then, off the static obstacles and blocked regions, and the centre
  inside the workspace? That is what a controller could know when it sensed the walker.
* ``escape_actual`` (hindsight): the same against the people's *actual* paths (the
  simulated walkers are blind: their paths do not depend on what the robots do), held
  until ``--horizon`` seconds after the contact; ``last_escape_s`` is how long before
  the contact the last tick was from which such a command existed.

Each contact is then classified (docs/shield.md, "Getting out of the way"):

* ``a``  no held command avoided the walker's actual path from the sensing tick on;
* ``b-held``  an escape existed and the robot stood (|v| < 0.02 m/s) most of the approach;
* ``b-moved``  an escape existed and the robot moved, but not out of the way;

and ``open`` says the contact was in open space: the footprint at least 0.3 m off every
wall, obstacle and blocked region and no other body within the sensing radius.
Other robots are not in the check (they react); trap regions are not checked either, so
an escape is an upper bound on what a strategy could have done.

    nice -n 15 python benchmarks/contact_escapes.py --family crowd --index 16 --duration 120
    python benchmarks/contact_escapes.py --scenario grid-0002-comm-free.yaml --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from typing import Any

import numpy as np

from ltlfleet.eval import EpisodeSpec, parse_strategy
from ltlfleet.eval.episode import episode_scenario
from ltlfleet.geometry.arrays import ShapeSet, shape_set
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.runtime.tick_loop import RunResult
from ltlfleet.world.scenario import Scenario, build_workspace

LATTICE = 9
OPEN_CLEARANCE_M = 0.3
STILL_MPS = 0.02


def _approach_start(res: RunResult, i: int, j: int, k: int, radius_m: float) -> int:
    """The first tick of the unbroken run of ticks up to ``k`` with person j sensed by i."""
    tr = res.trace
    s = k
    while s > 0 and math.dist(tr.people[s - 1, j][:2], tr.robots[s - 1, i, :2]) <= radius_m:
        s -= 1
    return s


def _static(sc: Scenario) -> ShapeSet:
    ws = build_workspace(sc)
    return shape_set(list(ws.obstacles) + [ws.regions[b].shape for b in sorted(ws.blocked)])


def _held_ok(sc: Scenario, static: ShapeSet, i: int, pose: tuple[float, float, float],
             people: np.ndarray, dt: float) -> bool:  # fmt: skip
    """Whether some held lattice command keeps off ``people[t]`` (T, P, 2) for t = 1..T."""
    robot, b = sc.robots[i], build_workspace(sc).bounds
    reach = robot.footprint_radius_m + np.array([p.radius_m for p in sc.people])
    x0, y0, th0 = pose
    t = np.arange(1, people.shape[0] + 1) * dt
    for v in np.linspace(-robot.v_max_mps, robot.v_max_mps, LATTICE):
        for w in np.linspace(-robot.w_max_radps, robot.w_max_radps, LATTICE):
            th = th0 + w * t
            x = x0 + np.cumsum(v * dt * np.cos(th))
            y = y0 + np.cumsum(v * dt * np.sin(th))
            gap = np.hypot(people[..., 0] - x[:, None], people[..., 1] - y[:, None]) - reach
            if (gap < 0).any():
                continue
            xy = np.stack([x, y], axis=1)
            if not static.empty and (static.distances(xy) < robot.footprint_radius_m).any():
                continue
            if ((x < b.xmin_m) | (x > b.xmax_m) | (y < b.ymin_m) | (y > b.ymax_m)).any():
                continue
            return True
    return False


def _escape_predicted(res: RunResult, sc: Scenario, i: int, s: int, horizon_s: float) -> bool:
    tr = res.trace
    dt = float(tr.times_s[1] - tr.times_s[0])
    people = tr.people[s, :, :2]
    vel = (people - tr.people[max(s - 1, 0), :, :2]) / dt
    t = np.arange(1, max(1, round(horizon_s / dt)) + 1) * dt
    q = people[None, :, :] + t[:, None, None] * vel[None, :, :]
    pose = tuple(float(c) for c in tr.robots[s, i, :3])
    return _held_ok(sc, _static(sc), i, pose, q, dt)  # type: ignore[arg-type]


def _last_escape(res: RunResult, sc: Scenario, i: int, s: int, k: int, horizon_s: float) -> int:
    """The last tick in [s, k) from which a held command avoids the actual paths, or -1."""
    tr = res.trace
    dt = float(tr.times_s[1] - tr.times_s[0])
    end = min(tr.people.shape[0] - 1, k + max(1, round(horizon_s / dt)))
    static = _static(sc)
    for t in range(k - 1, s - 1, -1):
        pose = tuple(float(c) for c in tr.robots[t, i, :3])
        if _held_ok(sc, static, i, pose, tr.people[t + 1 : end + 1, :, :2], dt):  # type: ignore[arg-type]
            return t
    return -1


def _open(res: RunResult, sc: Scenario, i: int, j: int, k: int) -> bool:
    tr, robot = res.trace, sc.robots[i]
    ws = build_workspace(sc)
    x, y = (float(c) for c in tr.robots[k, i, :2])
    b = ws.bounds
    wall = min(x - b.xmin_m, b.xmax_m - x, y - b.ymin_m, b.ymax_m - y)
    static = _static(sc)
    if not static.empty:
        wall = min(wall, float(static.distances(np.array([[x, y]]))[0]))
    if wall - robot.footprint_radius_m < OPEN_CLEARANCE_M:
        return False
    near = [q for q in range(tr.people.shape[1]) if q != j
            and math.dist(tr.people[k, q], (x, y)) <= robot.sensing_radius_m]
    near += [q for q in range(tr.robots.shape[1]) if q != i
             and math.dist(tr.robots[k, q, :2], (x, y)) <= robot.sensing_radius_m]
    return not near


def contacts(sc: Scenario, horizon_s: float) -> list[dict[str, Any]]:
    """One row per robot-person contact onset of the run of ``sc``."""
    res = run_scenario(sc)
    tr = res.trace
    dt = float(tr.times_s[1] - tr.times_s[0])
    names = [r.name for r in sc.robots]
    people = [p.name for p in sc.people]
    rows = []
    for e in res.events:
        if e.kind != "collision" or "with person " not in e.detail:
            continue
        i = names.index(e.robot)
        j = people.index(e.detail.split("with person ")[1].split(";")[0])
        k = int(np.searchsorted(tr.times_s, e.time_s - 1e-9))
        s = _approach_start(res, i, j, k, sc.robots[i].sensing_radius_m)
        last = _last_escape(res, sc, i, s, k, horizon_s)
        still = float(np.mean(np.abs(tr.robots[s:k, i, 3]) < STILL_MPS)) if k > s else 1.0
        cls = "a" if last < s or last < 0 else ("b-held" if still > 0.5 else "b-moved")
        shield = sorted({x.detail.split(":")[0] for x in res.events if x.kind == "shield"
                         and x.robot == e.robot and tr.times_s[s] - 1.0 <= x.time_s <= e.time_s})
        step = tr.people[s, j, :2] - tr.people[max(s - 1, 0), j, :2]
        rows.append({
            "time_s": round(e.time_s, 1), "robot": e.robot, "person": people[j],
            "sensed_before_s": round(float(tr.times_s[k] - tr.times_s[s]), 1),
            "person_speed_mps": round(float(np.hypot(*step)) / dt, 2),
            "escape": _escape_predicted(res, sc, i, s, horizon_s),
            "escape_actual": last >= s,
            "last_escape_s": round((k - last) * dt, 1) if last >= s else None,
            "still_share": round(still, 2),
            "v_onset_mps": round(float(tr.robots[k - 1, i, 3]), 3),
            "open": _open(res, sc, i, j, k), "shield": shield, "class": cls,
        })  # fmt: skip
    return rows


def _print(row: dict[str, Any]) -> None:
    print(f"{row['episode']} t={row['time_s']} {row['robot']}-{row['person']}: sensed "
          f"{row['sensed_before_s']} s before at {row['person_speed_mps']} m/s; escape: "
          f"{'yes' if row['escape'] else 'no'}, actual {row['last_escape_s']} s before; "
          f"still {row['still_share']}, v {row['v_onset_mps']}; "
          f"{'open' if row['open'] else 'tight'}; shield {','.join(row['shield']) or '-'}; "
          f"class {row['class']}")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="crowd")
    ap.add_argument("--index", type=int, action="append", help="episode index (repeatable)")
    ap.add_argument("--scenario", action="append", help="a scenario file (repeatable)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--strategy", default="comm-free")
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--horizon", type=float, default=3.0, help="seconds a command is held")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args(argv)
    runs: list[tuple[str, Scenario]] = []
    for path in args.scenario or []:
        runs.append((path.rsplit("/", 1)[-1].removesuffix(".yaml"), load_scenario(path)))
    for index in args.index or ([] if args.scenario else [0]):
        strategy, mods = parse_strategy(args.strategy)
        spec = EpisodeSpec(args.family, index, args.seed, strategy, args.duration, **mods)
        runs.append((spec.id, episode_scenario(spec)[0]))
    out: list[dict[str, Any]] = []
    for name, sc in runs:
        for row in contacts(sc, args.horizon):
            row["episode"] = name
            out.append(row)
            _print(row)
    n = sum(r["escape"] for r in out)
    print(f"{n} of {len(out)} contacts had a held command that avoided every walker "
          f"(straight-line), obstacle and the boundary for {args.horizon:g} s")
    print("classes:", dict(sorted(Counter(r["class"] for r in out).items())),
          "open:", sum(r["open"] for r in out))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
