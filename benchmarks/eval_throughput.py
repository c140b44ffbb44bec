"""Throughput of ``ltlfleet eval`` per backend: episodes per CPU-minute, and 1 -> 2 workers.

Runs the same small batch (default: 4 families x 1 scenario x 3 strategies = 12
episodes of 60 simulated seconds) through :func:`ltlfleet.eval.run_batch` on the local
backend with 1 and with 2 worker processes and on a local Ray instance with 2 CPUs,
each into a fresh directory, and reports per run:

* wall seconds of the batch (for Ray without starting the instance, given apart);
* worker CPU seconds: the sum of the records' ``timing.cpu_s`` (measured in the worker
  around each episode, so the same quantity for every backend);
* total CPU seconds: this process and every process under it (pool workers, or Ray's
  gcs_server, raylet and workers, read from /proc), start-up and idle time included;
* episodes per CPU-minute on both CPU figures, and the wall-clock speed-up of 2 workers
  over 1 (local) and of Ray with 2 over local with 1.

It checks that the three runs gave the same records (timing aside). The machine's load
average is printed before and after each run: on a shared machine wall times follow it.

    nice -n 15 python benchmarks/eval_throughput.py [--episodes 1] [--duration 60] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

from ltlfleet.cli.eval import build_specs
from ltlfleet.eval import EpisodeSpec, run_batch, without_timing

_TICK = os.sysconf("SC_CLK_TCK")


def _tree_cpu_s(root: int) -> float:
    """CPU seconds (user + system) of every live process under ``root``, from /proc."""
    parent: dict[int, int] = {}
    cpu: dict[int, float] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", encoding="utf-8") as fh:
                fields = fh.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        pid = int(entry)
        parent[pid] = int(fields[1])
        cpu[pid] = (int(fields[11]) + int(fields[12])) / _TICK
    total = 0.0
    for pid in cpu:
        p = pid
        while p in parent and p != root and p > 1:
            p = parent[p]
        if p == root and pid != root:
            total += cpu[pid]
    return total


def _own_cpu_s() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)  # reaped pool workers
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _run(specs: list[EpisodeSpec], backend: str, workers: int) -> dict[str, Any]:
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        cpu0, live0 = _own_cpu_s(), _tree_cpu_s(os.getpid())
        wall0 = time.perf_counter()
        res = run_batch(specs, Path(tmp), backend=backend, workers=workers, fresh=True)
        wall = time.perf_counter() - wall0
        total = _own_cpu_s() - cpu0 + _tree_cpu_s(os.getpid()) - live0
    worker = sum(r["timing"]["cpu_s"] for r in res.records)
    n = len(res.records)
    return {"backend": backend, "workers": workers, "episodes": n, "wall_s": round(wall, 1),
            "worker_cpu_s": round(worker, 1), "total_cpu_s": round(total, 1),
            "episodes_per_cpu_minute_worker": round(60.0 * n / worker, 2),
            "episodes_per_cpu_minute_total": round(60.0 * n / total, 2),
            "load_before": round(load0, 2), "load_after": round(os.getloadavg()[0], 2),
            "_records": [without_timing(r) for r in res.records]}  # fmt: skip


def _ray_run(specs: list[EpisodeSpec], workers: int) -> dict[str, Any]:
    from ltlfleet.eval.ray_backend import start_local

    t0 = time.perf_counter()
    ray = start_local(workers)
    ray.get([ray.remote(lambda: 0).remote() for _ in range(workers)])  # workers up
    init_s = time.perf_counter() - t0
    try:
        row = _run(specs, "ray", workers)  # the batch reuses the running instance
    finally:
        ray.shutdown()
    row["ray_start_s"] = round(init_s, 1)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=1)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--families", default="grid,corridor,rooms,crowd")
    ap.add_argument("--strategies", default="local-comm,comm-free,nominal")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    specs = build_specs(args.families, args.strategies, args.episodes, args.seed, args.duration)
    print(f"{len(specs)} episodes of {args.duration:g} s ({args.families}; {args.strategies})")
    rows = [_run(specs, "local", 1), _run(specs, "local", 2), _ray_run(specs, 2)]
    same = all(r["_records"] == rows[0]["_records"] for r in rows)
    head = ("backend", "workers", "wall s", "worker CPU s", "total CPU s", "ep/CPU-min (worker)",
            "ep/CPU-min (total)", "load before/after")  # fmt: skip
    print(" | ".join(head))
    for r in rows:
        print(f"{r['backend']} | {r['workers']} | {r['wall_s']} | {r['worker_cpu_s']} | "
              f"{r['total_cpu_s']} | {r['episodes_per_cpu_minute_worker']} | "
              f"{r['episodes_per_cpu_minute_total']} | "
              f"{r['load_before']}/{r['load_after']}")  # fmt: skip
    local_speedup = rows[0]["wall_s"] / rows[1]["wall_s"]
    ray_speedup = rows[0]["wall_s"] / rows[2]["wall_s"]
    print(f"wall-clock speed-up, local 1 -> 2 workers: {local_speedup:.2f}x; "
          f"Ray (2) over local (1): {ray_speedup:.2f}x (Ray start-up {rows[2]['ray_start_s']} s "
          "not in its wall time); same records on every backend: "
          f"{'yes' if same else 'NO'}")  # fmt: skip
    if args.json:
        out = {"episodes": len(specs), "duration_s": args.duration, "same_records": same,
               "speedup_local_1_to_2": round(local_speedup, 2),
               "speedup_ray2_over_local1": round(ray_speedup, 2),
               "rows": [{k: v for k, v in r.items() if k != "_records"} for r in rows]}  # fmt: skip
        Path(args.json).write_text(json.dumps(out, indent=2) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
