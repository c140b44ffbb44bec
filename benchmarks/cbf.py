"""The ``cbf`` baseline: cost per QP solve, and what the filter costs a whole tick.

Part 1 times :meth:`ltlfleet.control.cbf.qp.CbfQp.solve` alone and the strategy's whole
filter step (:func:`ltlfleet.runtime.strategies.cbf.filter_command`: barrier rows plus
the solve) per call, median of 5 batches of process CPU time, in three situations on a
6x6 grid with two blocked cells: free space (no barrier binds, the answer is the
nominal command), one person walking at the robot (one barrier binds), and a crowd of
six bodies around the robot (several bind). OSQP is warm-started from the previous
call, as in a run.

Part 2 runs ``--episodes`` seeded eval episodes per family under ``cbf`` and reports
the per-tick CPU time, QP solves per second of CPU and the solver failures per solve.

    python benchmarks/cbf.py [--episodes 2] [--duration 60] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from typing import Any

from ltlfleet.control.cbf import barriers, cbf_map, n_rows
from ltlfleet.control.cbf.qp import build_qp
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.eval.episode import episode_scenario
from ltlfleet.eval.spec import EpisodeSpec
from ltlfleet.geometry import MovingDisc, Point, Pose
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.runtime.strategies import Observation
from ltlfleet.runtime.strategies.cbf import filter_command
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.world import grid_workspace
from ltlfleet.world.config import CbfParams

BOUNDS = UnicycleParams(0.35, 1.5)


def _median_us(fn: Any, n: int) -> float:
    samples = []
    for _ in range(5):
        t0 = time.process_time()
        for _ in range(n):
            fn()
        samples.append((time.process_time() - t0) / n * 1e6)
    return statistics.median(samples)


def _sensed(d: MovingDisc, k: int) -> SensedDisc:
    return SensedDisc("person", f"p{k}", Point(d.x_m, d.y_m), d.vx_mps, d.vy_mps, d.radius_m)


def timing(n: int) -> dict[str, dict[str, Any]]:
    params = CbfParams()
    ws = grid_workspace(6, 6, 1.0, obstacle_cells=["R15", "R16"])
    m = cbf_map(ws, BOUNDS, 0.15, 0.1, params)
    pose = Pose(2.5, 1.5, 0.0)
    cases = {
        "free space": (),
        "one person closing in": (MovingDisc(3.3, 1.5, 0.25, -0.4, 0.0),),
        "six bodies around": tuple(
            MovingDisc(2.6 + 0.8 * math.cos(a), 1.5 + 0.8 * math.sin(a), 0.25,
                       -0.2 * math.cos(a), -0.2 * math.sin(a))
            for a in (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)
        ),
    }  # fmt: skip
    return {name: _case(m, pose, people, n) for name, people in cases.items()}


def _case(m: Any, pose: Pose, people: tuple[MovingDisc, ...], n: int) -> dict[str, Any]:
    """Times one situation: the solve alone and the whole filter step."""
    params = m.params
    qp = build_qp(n_rows(params), params)
    rows = barriers(m, pose, (), people)
    u_nom = Command(0.35, 0.2)
    res = qp.solve(rows, u_nom, (-0.35, 0.35), 1.5)
    obs = Observation(0.0, pose, Command(0.35), None, frozenset(), None,  # type: ignore[arg-type]
                      (), tuple(_sensed(d, k) for k, d in enumerate(people)))  # fmt: skip
    return {
        "solve_us": round(_median_us(lambda: qp.solve(rows, u_nom, (-0.35, 0.35), 1.5), n), 1),
        "filter_us": round(_median_us(lambda: filter_command(m, qp, obs, u_nom), n), 1),
        "binding_rows": int(((rows.a @ (0.35, 0.2)) < rows.b).sum()),
        "status": res.status,
        "iterations": res.iterations,
        "command": None if res.command is None else
        [round(res.command.v_mps, 4), round(res.command.w_radps, 4)],
    }  # fmt: skip


def episodes(count: int, duration_s: float) -> dict[str, dict[str, Any]]:
    """Whole runs under ``cbf`` and, for the overhead, ``nominal`` (both unshielded)."""
    out: dict[str, dict[str, Any]] = {}
    for family in ("grid", "corridor", "crowd"):
        row: dict[str, Any] = {"episodes": count}
        for strategy in ("cbf", "nominal"):
            cpu = ticks = fails = 0.0
            for index in range(count):
                spec = EpisodeSpec(family, index, 1, strategy, duration_s, shield=False)
                sc, _, _ = episode_scenario(spec)
                t0 = time.process_time()
                res = run_scenario(sc)
                cpu += time.process_time() - t0
                ticks += round(duration_s / sc.dt_s) * len(sc.robots)
                fails += sum(e.kind == "solver_failure" for e in res.events)
            row["robot_ticks"] = int(ticks)
            row[f"{strategy}_ms_per_robot_tick"] = round(cpu / ticks * 1e3, 3)
            if strategy == "cbf":
                row["solver_failures_per_solve"] = round(fails / ticks, 4)
        out[family] = row
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--calls", type=int, default=400)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    result = {"timing": timing(args.calls), "episodes": episodes(args.episodes, args.duration)}
    print("| situation | binding rows | OSQP solve (us) | filter step (us) | status |")
    print("|---|---|---|---|---|")
    for name, r in result["timing"].items():
        print(f"| {name} | {r['binding_rows']} | {r['solve_us']} | {r['filter_us']} | "
              f"{r['status']} |")  # fmt: skip
    print()
    print("| family | episodes | robot ticks | run CPU ms per robot tick, cbf | same, nominal "
          "| solver failures per solve |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    for fam, r in result["episodes"].items():
        print(f"| {fam} | {r['episodes']} | {r['robot_ticks']} | {r['cbf_ms_per_robot_tick']} | "
              f"{r['nominal_ms_per_robot_tick']} | {r['solver_failures_per_solve']} |")  # fmt: skip
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(result, fh, indent=2)


if __name__ == "__main__":
    main()
