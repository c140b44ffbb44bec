"""Per-solve time of the communication-free MPC (eq. (3)) in the closed loop of exp2.

Runs ``examples/paper/exp2_comm_free_human.yaml`` (two robots, a walking person, the
``comm-free`` strategy, 120 s) once per NLP solver -- fatrop (the default) and IPOPT --
and times, at the edge, every call of ``MpcSolver.solve`` the strategy makes (one per
tick in which the MPC drives; it includes any soft-terminal retry, restarts and the
IPOPT fallback), and every raw NLP solve inside it. The pure core reads no clock; the
timing wraps it from here. Reported: count, median, p95, max, mean iterations, and the
closed-loop outcome (collisions, suffix cycles, activations) for each solver.

    python benchmarks/mpc.py                         # both solvers, 120 s
    python benchmarks/mpc.py --solvers fatrop --duration 60 --json /tmp/mpc.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

import ltlfleet.control.mpc.casadi_ocp as casadi_ocp
import ltlfleet.control.mpc.controller as mpc
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "examples" / "paper" / "exp2_comm_free_human.yaml"


def _percentiles(samples_s: list[float]) -> dict[str, float]:
    if not samples_s:
        return {"count": 0}
    a = np.asarray(samples_s) * 1e3
    return {
        "count": len(samples_s),
        "median_ms": float(np.median(a)),
        "p95_ms": float(np.percentile(a, 95)),
        "max_ms": float(a.max()),
    }


def run_once(solver: str, duration_s: float, scenario: Path) -> dict[str, Any]:
    """One closed loop with the NLP solver ``solver``; timings and outcome."""
    sc = load_scenario(scenario)
    sc = sc.model_copy(update={"mpc": sc.mpc.model_copy(update={"solver": solver})})
    ticks: list[float] = []
    nlps: list[float] = []
    iters: list[int] = []
    statuses: dict[str, int] = {}
    orig_solve = mpc.solve
    orig_nlp = casadi_ocp.solve_ocp

    def timed_solve(*args: Any, **kwargs: Any) -> mpc.MpcResult:
        t0 = time.perf_counter()
        res = orig_solve(*args, **kwargs)
        ticks.append(time.perf_counter() - t0)
        statuses[res.status.value] = statuses.get(res.status.value, 0) + 1
        return res

    def timed_nlp(*args: Any, **kwargs: Any) -> casadi_ocp.RawSolution:
        t0 = time.perf_counter()
        raw = orig_nlp(*args, **kwargs)
        nlps.append(time.perf_counter() - t0)
        iters.append(raw.iterations)
        return raw

    mpc.solve = timed_solve
    casadi_ocp.solve_ocp = timed_nlp
    try:
        wall0 = time.perf_counter()
        res = run_scenario(sc, duration_s=duration_s, scenario_dir=scenario.parent)
        wall = time.perf_counter() - wall0
    finally:
        mpc.solve = orig_solve
        casadi_ocp.solve_ocp = orig_nlp
    return {
        "solver": solver,
        "per_tick": _percentiles(ticks),
        "per_nlp": _percentiles(nlps),
        "mean_iterations": float(np.mean(iters)) if iters else 0.0,
        "statuses": statuses,
        "wall_s": wall,
        "collisions": res.collisions,
        "robots": [
            {
                "name": s.name,
                "suffix_cycles": s.suffix_cycles,
                "satisfied": s.satisfied,
                "mpc_activations": dict(s.event_counts).get("mpc_activation", 0),
                "min_dist_robot_m": s.min_dist_robot_m,
                "min_dist_human_m": s.min_dist_human_m,
            }
            for s in res.stats
        ],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--solvers", nargs="+", default=["fatrop", "ipopt"])
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--scenario", type=Path, default=SCENARIO)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    rows = [run_once(s, args.duration, args.scenario) for s in args.solvers]
    head = (f"{'solver':8} {'solves':>6} {'median ms':>9} {'p95 ms':>7} {'max ms':>7} "
            f"{'NLPs':>5} {'NLP med':>7} {'NLP p95':>7} {'iters':>5} {'coll':>4} cycles")
    print(head)
    for r in rows:
        t, n = r["per_tick"], r["per_nlp"]
        cycles = "/".join(str(x["suffix_cycles"]) for x in r["robots"])
        print(f"{r['solver']:8} {t.get('count', 0):6d} {t.get('median_ms', 0):9.2f} "
              f"{t.get('p95_ms', 0):7.2f} {t.get('max_ms', 0):7.2f} {n.get('count', 0):5d} "
              f"{n.get('median_ms', 0):7.2f} {n.get('p95_ms', 0):7.2f} "
              f"{r['mean_iterations']:5.1f} {r['collisions']:4d} {cycles}")
    if args.json is not None:
        meta = {"python": platform.python_version(), "machine": platform.machine(),
                "cpus": os.cpu_count(), "load_avg": os.getloadavg()}
        args.json.write_text(json.dumps({"meta": meta, "runs": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
