"""Throughput of ``ltlfleet eval``: episodes per CPU-minute, per family and strategy.

Runs the episodes of a small batch one after the other in this process (so the CPU
time of each is measured exactly with ``time.process_time``: generation, planning,
simulation, metrics), then prints, per family x strategy, the CPU seconds per episode
and episodes per CPU-minute, and the total. With ``--workers N > 1`` the same batch is
also run through the process pool and its wall time and total CPU (this process plus
its workers) are reported, to show the pool's overhead.

    python benchmarks/eval.py                                  # 1 scenario per family, 60 s
    python benchmarks/eval.py --episodes 2 --duration 180 --json out.json
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import time
from collections import defaultdict
from typing import Any

from ltlfleet.cli.eval import build_specs
from ltlfleet.eval import FAMILIES, run_kept, run_local


def _children_cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=1)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--strategies", default="local-comm,comm-free,nominal")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    specs = build_specs(args.families, args.strategies, args.episodes, args.seed, args.duration)
    cpu: dict[tuple[str, str], list[float]] = defaultdict(list)
    for spec in specs:
        t0 = time.process_time()
        rec, _ = run_kept(spec)
        cpu[(spec.family, spec.variant)].append(time.process_time() - t0)
        if rec.get("error"):
            print(f"  {spec.family}/{spec.variant} #{spec.index}: {rec['error']}")
    rows: list[dict[str, Any]] = []
    print(f"{'family':10} {'strategy':12} {'episodes':>8} {'CPU s/ep':>9} {'ep/CPU-min':>11}")
    for (fam, var), ts in cpu.items():
        per = sum(ts) / len(ts)
        rows.append({"family": fam, "strategy": var, "episodes": len(ts),
                     "cpu_s_per_episode": round(per, 2),
                     "episodes_per_cpu_minute": round(60.0 / per, 2)})  # fmt: skip
        print(f"{fam:10} {var:12} {len(ts):8d} {per:9.2f} {60.0 / per:11.2f}")
    total = sum(sum(ts) for ts in cpu.values())
    rate = 60.0 * len(specs) / total
    print(f"total: {len(specs)} episodes of {args.duration:g} s, {total:.1f} CPU s, "
          f"{rate:.2f} episodes per CPU-minute")  # fmt: skip
    pool: dict[str, Any] = {}
    if args.workers > 1:
        c0, w0 = _children_cpu_s() + time.process_time(), time.perf_counter()
        list(run_local(specs, workers=args.workers))
        wall = time.perf_counter() - w0
        pcpu = _children_cpu_s() + time.process_time() - c0
        pool = {"workers": args.workers, "wall_s": round(wall, 1), "cpu_s": round(pcpu, 1),
                "episodes_per_cpu_minute": round(60.0 * len(specs) / pcpu, 2)}  # fmt: skip
        print(f"pool of {args.workers}: {wall:.1f} s wall, {pcpu:.1f} s CPU, "
              f"{pool['episodes_per_cpu_minute']} episodes per CPU-minute")  # fmt: skip
    if args.json:
        out = {"python": platform.python_version(), "machine": platform.machine(),
               "duration_s": args.duration, "rows": rows, "total_cpu_s": round(total, 1),
               "episodes_per_cpu_minute": round(rate, 2), "pool": pool}  # fmt: skip
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
