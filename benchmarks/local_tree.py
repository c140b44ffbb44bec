"""Algorithm 1 timing: one local sampling tree until a leaf leaves the 0.8 m disc.

The paper's workspace (5 x 6 cells of 1 m), rosie0's task ``[]<> R8 && []<> R20``
translated and compiled as a run would, the paper's bounds (0.35 m/s, 0.35 rad/s),
R_i = 0.8 m, footprint 0.15 m and the default ``LocalCommParams`` (tau_s = 1 s,
N_max = 1000, eta = 0.3 m, R_safe = 0.3 m). Each call starts from a seeded random free
pose (at least a footprint from the outer wall) with the Büchi set a robot would
have there. Three cases:

* ``free``      -- no conflict regions, nobody sensed;
* ``conflict``  -- O_conf = two random 4-neighbours of the start cell (what a yielding
  robot sees), a robot sensed 0.5-0.7 m away;
* ``corridor``  -- the start is inside a conflict region and a second robot is 0.55 m
  ahead of it (the hardest case the strategy meets: it must back out).

Reported per case: median / p95 / max milliseconds per call (wall clock,
``time.perf_counter``), the share of calls that found a leaf and the p95 over those
calls (a call without a leaf runs all N_max samples), and median samples and nodes.

    python benchmarks/local_tree.py                     # 500 calls per case
    python benchmarks/local_tree.py --calls 200 --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import time
from typing import Any

import numpy as np

from ltlfleet.automata.translate import translate
from ltlfleet.control.tree.checks import MovingDisc
from ltlfleet.control.tree.sampling import TreeContext, grow_local_tree
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.geometry import Pose
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.world.config import LocalCommParams
from ltlfleet.world.grid import grid_workspace
from ltlfleet.world.transition_system import transition_system

ROWS, COLS, CELL = 5, 6, 1.0
FOOT, SENSE = 0.15, 0.8


def _case(name: str, calls: int, seed: int) -> dict[str, Any]:
    ws = grid_workspace(ROWS, COLS, CELL)
    task = compile_task(transition_system(ws), translate(parse("[]<> R8 && []<> R20")))
    params = LocalCommParams()
    bounds = UnicycleParams(0.35, 0.35)
    rng = np.random.default_rng(seed)
    times: list[float] = []
    ok_times: list[float] = []
    samples: list[int] = []
    nodes: list[int] = []
    found = 0
    for _ in range(calls):
        x = float(rng.uniform(FOOT, COLS * CELL - FOOT))
        y = float(rng.uniform(FOOT, ROWS * CELL - FOOT))
        th = float(rng.uniform(-math.pi, math.pi))
        start = Pose(x, y, th)
        region = ws.region_index_at(start.point)
        assert region is not None
        buchi = task.initial_buchi(region)
        conf: frozenset[int] = frozenset()
        sensed: tuple[MovingDisc, ...] = ()
        r, c = divmod(region, COLS)
        nbrs = [rr * COLS + cc for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1))
                if 0 <= rr < ROWS and 0 <= cc < COLS]
        if name == "conflict":
            pick = rng.choice(len(nbrs), size=min(2, len(nbrs)), replace=False)
            conf = frozenset(nbrs[int(k)] for k in pick)
            a, d = rng.uniform(-math.pi, math.pi), rng.uniform(0.5, 0.7)
            sensed = (MovingDisc(x + d * math.cos(a), y + d * math.sin(a), FOOT),)
        elif name == "corridor":
            conf = frozenset({region, nbrs[int(rng.integers(len(nbrs)))]})
            sensed = (MovingDisc(x + 0.55 * math.cos(th), y + 0.55 * math.sin(th), FOOT),)
        ctx = TreeContext(ws, task, bounds, params, SENSE, FOOT, conf, sensed)
        tree_rng = np.random.default_rng(int(rng.integers(2**32)))
        t0 = time.perf_counter()
        res = grow_local_tree(start, buchi, ctx, tree_rng)
        times.append(time.perf_counter() - t0)
        samples.append(res.samples)
        nodes.append(len(res.nodes))
        found += res.found
        if res.found:
            ok_times.append(times[-1])
    ms = sorted(t * 1e3 for t in times)
    ok = sorted(t * 1e3 for t in ok_times) or [math.nan]
    return {
        "case": name,
        "calls": calls,
        "median_ms": statistics.median(ms),
        "p95_ms": float(np.percentile(ms, 95)),
        "max_ms": ms[-1],
        "found_median_ms": statistics.median(ok),
        "found_p95_ms": float(np.percentile(ok, 95)),
        "found_share": found / calls,
        "median_samples": statistics.median(samples),
        "median_nodes": statistics.median(nodes),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=500)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=str, default=None)
    args = ap.parse_args()
    rows = [_case(name, args.calls, args.seed) for name in ("free", "conflict", "corridor")]
    head = (f"{'case':<10} {'calls':>6} {'median ms':>10} {'p95 ms':>8} {'max ms':>8} "
            f"{'found':>6} {'p95 found':>10} {'samples':>8} {'nodes':>6}")
    print(head)
    for r in rows:
        print(f"{r['case']:<10} {r['calls']:>6} {r['median_ms']:>10.2f} {r['p95_ms']:>8.2f} "
              f"{r['max_ms']:>8.2f} {r['found_share']:>6.1%} {r['found_p95_ms']:>10.2f} "
              f"{r['median_samples']:>8.0f} "
              f"{r['median_nodes']:>6.0f}")
    if args.json:
        out = {"benchmark": "local_tree", "python": platform.python_version(),
               "machine": platform.machine(), "rows": rows}
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
