"""A long simulated run of exp3: memory stays flat and the report stays right.

Runs ``examples/paper/exp3_human_in_the_loop.yaml`` for ``--duration`` simulated
seconds (default 7200, two hours) with the person's driving script looping
(``human_inputs[0].loop: true``: the 60-102 s script replays every 84 s), samples the
process's resident set size (VmRSS) every ``--every`` simulated seconds, and checks the
report: no collision, every robot satisfied, one takeover and one handback per loop of
the script, the trace as long as the run.

    python benchmarks/long_run.py [--duration 7200] [--every 600] [--json long_run.json]

The figures in docs/benchmarks.md ("Long runs") come from this script.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import sys
import time
from pathlib import Path
from typing import Any

from ltlfleet.io.report import build_report
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.world.config import loop_period

ROOT = Path(__file__).resolve().parents[1]
EXP3 = ROOT / "examples" / "paper" / "exp3_human_in_the_loop.yaml"


def rss_mib() -> float:
    """The current resident set size of this process, MiB (Linux /proc)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return math.nan


def peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def long_run(duration_s: float, every_s: float) -> dict[str, Any]:
    base = load_scenario(EXP3)
    human = base.human_inputs[0].model_copy(update={"loop": True})
    sc = base.model_copy(update={"human_inputs": [human], "duration_s": duration_s})
    period = loop_period(human, human.entries)
    assert period is not None
    prep = prepare(sc)
    samples: list[tuple[float, float]] = [(0.0, rss_mib())]
    next_s = [every_s]

    def tick(t: float) -> None:
        if t + 1e-9 >= next_s[0]:
            samples.append((t, rss_mib()))
            next_s[0] += every_s

    t0 = time.perf_counter()
    res = run_scenario(sc, prepared=prep, on_tick=tick)
    wall_s = time.perf_counter() - t0
    samples.append((res.duration_s, rss_mib()))
    report = build_report(res, sc)
    rosie1 = [r.name for r in sc.robots].index(human.robot)
    kinds = [e.kind for e in res.events if e.robot == human.robot]
    first = min(r.time_s for r in human.entries)
    loops = math.ceil((duration_s - first) / period)
    last = round(period / sc.dt_s)
    driven = res.trace.human_driven
    collisions = [
        {"time_s": e.time_s, "robot": e.robot, "detail": e.detail,
         "human_driven": bool(driven[min(round(e.time_s / sc.dt_s), len(driven) - 1),
                                     [r.name for r in sc.robots].index(e.robot)])}
        for e in res.events if e.kind == "collision"
    ]  # fmt: skip
    checks = {
        "report_counts_every_collision": report["totals"]["collisions"] == res.collisions,
        "collisions_zero": report["totals"]["collisions"] == 0,
        "all_satisfied": bool(report["totals"]["all_satisfied"]),
        "trace_length_ok": len(res.trace.times_s) == round(duration_s / sc.dt_s) + 1,
        "takeovers_one_per_loop": kinds.count("takeover") == loops,
        "handbacks_one_per_loop": kinds.count("handback") >= loops - 1,
        "driven_in_last_loop": bool(res.trace.human_driven[-last:, rosie1].any()),
    }
    return {
        "duration_s": duration_s,
        "loop_period_s": period,
        "script_loops": loops,
        "wall_s": wall_s,
        "rss_mib": samples,
        "rss_start_mib": samples[0][1],
        "rss_end_mib": samples[-1][1],
        "peak_rss_mib": peak_rss_mib(),
        "takeovers": kinds.count("takeover"),
        "handbacks": kinds.count("handback"),
        "suffix_cycles": {r["name"]: r["suffix_cycles"] for r in report["robots"]},
        "collisions": report["totals"]["collisions"],
        "collision_events": collisions,
        "events": len(res.events),
        "checks": checks,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=7200.0, metavar="S")
    ap.add_argument("--every", type=float, default=600.0, metavar="S")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    out = long_run(args.duration, args.every)
    print(f"exp3, {out['duration_s']:g} s simulated in {out['wall_s']:.0f} s wall, "
          f"script looped {out['script_loops']} times (every {out['loop_period_s']:g} s)")
    print("sim time s | RSS MiB")
    for t, m in out["rss_mib"]:
        print(f"{t:10.0f} | {m:7.1f}")
    print(f"peak RSS {out['peak_rss_mib']:.1f} MiB; takeovers {out['takeovers']}, "
          f"handbacks {out['handbacks']}, collisions {out['collisions']}, "
          f"suffix cycles {out['suffix_cycles']}")
    for c in out["collision_events"]:
        print(f"  collision at {c['time_s']:.1f} s: {c['robot']} {c['detail']}"
              f"{' (human-driven)' if c['human_driven'] else ''}")
    for name, ok in out["checks"].items():
        print(f"  {name}: {'ok' if ok else 'FAILED'}")
    if args.json is not None:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0 if all(out["checks"].values()) else 1


if __name__ == "__main__":
    sys.exit(main())
