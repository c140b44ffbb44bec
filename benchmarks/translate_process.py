"""Benchmark: ``ltlfleet translate -F`` as a whole process, before and after a change.

Runs ``ltlfleet translate -F FILE > /dev/null`` ``--repeat`` times as a child process
and reports, per run, the wall time and the child's CPU time (user + sys, from
``getrusage``), with the load average before each run. With ``--before-src DIR`` (the
``src`` directory of another checkout, e.g. main's) the same command also runs with
``PYTHONPATH=DIR``, alternating one run of each, so both see the same machine load;
the summary gives the ratio of the medians (CPU and wall).

    python benchmarks/translate_process.py [--file benchmarks/data/bench.ltl]
        [--repeat 5] [--before-src /path/to/main/src] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

DEFAULT_FILE = Path(__file__).resolve().parent / "data" / "bench.ltl"


def run_once(file: Path, src: str | None) -> dict[str, float]:
    """One whole-process run: wall and CPU seconds, and the 1-minute load average."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    script = Path(sys.executable).parent / "ltlfleet"  # the console script, as a user runs it
    head = [str(script)] if script.exists() else [sys.executable, "-m", "ltlfleet.cli.main"]
    cmd = [*head, "translate", "-F", str(file)]
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": round(wall, 3), "cpu_s": round(cpu, 3), "load1": round(load, 2)}


def _summary(runs: list[dict[str, float]]) -> dict[str, float]:
    return {
        "wall_median_s": round(statistics.median(r["wall_s"] for r in runs), 3),
        "wall_min_s": min(r["wall_s"] for r in runs),
        "cpu_median_s": round(statistics.median(r["cpu_s"] for r in runs), 3),
        "cpu_min_s": min(r["cpu_s"] for r in runs),
        "load1_median": round(statistics.median(r["load1"] for r in runs), 2),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", type=Path, default=DEFAULT_FILE)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--before-src", help="src directory of the checkout to compare with")
    ap.add_argument("--json", type=Path, help="write every run and the summary here")
    args = ap.parse_args(argv)
    kinds: list[tuple[str, str | None]] = [("after", None)]
    if args.before_src:
        kinds.insert(0, ("before", args.before_src))
    runs: dict[str, list[dict[str, float]]] = {k: [] for k, _ in kinds}
    for i in range(args.repeat):
        for kind, src in kinds:
            r = run_once(args.file, src)
            runs[kind].append(r)
            print(f"{kind:6s} #{i + 1}: {r['wall_s']:.2f} s wall, {r['cpu_s']:.2f} s CPU, "
                  f"load {r['load1']:.1f}", flush=True)
    out: dict[str, object] = {"file": str(args.file), "runs": runs}
    for kind in runs:
        s = _summary(runs[kind])
        out[kind] = s
        print(f"{kind}: median {s['wall_median_s']:.2f} s wall (min {s['wall_min_s']:.2f}), "
              f"{s['cpu_median_s']:.2f} s CPU (min {s['cpu_min_s']:.2f}), "
              f"load {s['load1_median']:.1f}")
    if "before" in runs:
        b, a = _summary(runs["before"]), _summary(runs["after"])
        ratio = {
            "cpu": round(b["cpu_median_s"] / a["cpu_median_s"], 2),
            "wall": round(b["wall_median_s"] / a["wall_median_s"], 2),
        }
        out["speedup"] = ratio
        print(f"speed-up before/after (medians): {ratio['cpu']:.2f}x CPU, "
              f"{ratio['wall']:.2f}x wall")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
