"""Social-force vs blind people on the same scenarios: contacts and clearances.

Each scenario of the ``social`` eval family is run twice under one strategy: as
generated (social-force people who see robots and each other), and with every person
made blind -- a goal-seeking walker with the same start, speed, goals (or, where the
social walker draws its goals, goal-seeking's own drawn goals) and obstacles, that
walks straight through robots and people alike. Everything else (robots, tasks,
seeds) is the same. Printed per variant: robot-person contact onsets and their rate per
robot-hour, person-person contact onsets (from the trace, onset = the two discs start
to overlap), the smallest robot-person centre distance, robots that completed a cycle,
and the CPU seconds of the runs (process time, planning excluded).

    nice -n 15 python benchmarks/social_people.py --episodes 6 --duration 120
    python benchmarks/social_people.py --strategy nominal+noshield --json out.json
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from typing import Any

import numpy as np

from ltlfleet.eval import EpisodeSpec, parse_strategy
from ltlfleet.eval.episode import episode_scenario
from ltlfleet.humans.walkers import GoalSeeking, PersonModel, SocialForce
from ltlfleet.io.report import build_report
from ltlfleet.runtime.setup import Prepared, prepare, run_scenario
from ltlfleet.sim.world import SimModel
from ltlfleet.world.scenario import Scenario


def _blind(p: PersonModel) -> PersonModel:
    m = p.motion
    assert isinstance(m, SocialForce)
    walk = GoalSeeking(m.start, m.bounds, m.goals, m.obstacles, m.speed_mps, pause_s=m.pause_s,
                       loop=m.loop, start_s=m.start_s)  # fmt: skip
    return replace(p, motion=walk)


def _blinded(prep: Prepared) -> Prepared:
    mo = prep.model
    model = SimModel(mo.workspace, mo.robots, tuple(_blind(p) for p in mo.people), mo.dt_s)
    return replace(prep, model=model)


def _person_onsets(people_xy: np.ndarray, radii: np.ndarray) -> int:
    """Onsets of overlap between two people's discs over a trace (ticks x people x 2)."""
    n = people_xy.shape[1]
    onsets = 0
    for i in range(n):
        for j in range(i + 1, n):
            d = np.linalg.norm(people_xy[:, i] - people_xy[:, j], axis=1)
            touch = d < radii[i] + radii[j]
            onsets += int(touch[0]) + int(np.count_nonzero(touch[1:] & ~touch[:-1]))
    return onsets


def _closest(robots: list[dict[str, Any]]) -> float | None:
    near = [r["min_dist_human_m"] for r in robots if r["min_dist_human_m"] is not None]
    return min(near, default=None)


def _run(sc: Scenario, blind: bool) -> dict[str, Any]:
    prep = prepare(sc)
    if blind:
        prep = _blinded(prep)
    t0 = time.process_time()
    result = run_scenario(sc, prepared=prep)
    cpu = time.process_time() - t0
    report = build_report(result, sc)
    tot = report["totals"]
    people_xy = np.asarray(result.trace.people)
    return {
        "robot_person": tot["collisions_by_kind"]["person"],
        "person_person": _person_onsets(people_xy, result.model.person_radii),
        "min_robot_person_m": _closest(report["robots"]),
        "cycles": sum(r["suffix_cycles"] >= 1 for r in report["robots"]),
        "robots": len(sc.robots),
        "robot_hours": len(sc.robots) * sc.duration_s / 3600.0,
        "cpu_s": cpu,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=6)
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--strategy", default="local-comm")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    strategy, extra = parse_strategy(args.strategy)
    rows: dict[str, list[dict[str, Any]]] = {"social": [], "blind": []}
    for k in range(args.episodes):
        spec = EpisodeSpec("social", k, args.seed, strategy, args.duration, **extra)
        sc, _, _ = episode_scenario(spec)
        for name in rows:
            rows[name].append(_run(sc, name == "blind"))
    print(f"social family, {args.episodes} episodes x {args.duration:g} s, {args.strategy}")
    print("| people | robots | robot-person (per robot-hour) | person-person | "
          "min robot-person m | cycle% | CPU s |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    out: dict[str, Any] = {"args": vars(args), "variants": {}}
    for name, rs in rows.items():
        rh = sum(r["robot_hours"] for r in rs)
        rp = sum(r["robot_person"] for r in rs)
        n = sum(r["robots"] for r in rs)
        mins = [r["min_robot_person_m"] for r in rs if r["min_robot_person_m"] is not None]
        summary = {"robots": n, "robot_person": rp, "robot_person_per_rh": rp / rh,
                   "person_person": sum(r["person_person"] for r in rs),
                   "min_robot_person_m": min(mins, default=None),
                   "cycle_pct": 100.0 * sum(r["cycles"] for r in rs) / n,
                   "cpu_s": sum(r["cpu_s"] for r in rs), "episodes": rs}  # fmt: skip
        out["variants"][name] = summary
        low = summary["min_robot_person_m"]
        print(f"| {name} | {n} | {rp} ({rp / rh:.2f}) | {summary['person_person']} | "
              f"{'-' if low is None else f'{low:.2f}'} | {summary['cycle_pct']:.1f} | "
              f"{summary['cpu_s']:.1f} |")  # fmt: skip
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
