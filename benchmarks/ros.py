"""ROS 2 bridge on loopback: agent latency (odometry in -> cmd_vel out) and agent CPU.

For N robots (default 2, 10, 20) this writes the scenario of ``benchmarks/bus.py`` (a
10 x 10 grid, seeded random patrol tasks, the nominal controller) and runs it as
``ltlfleet run --ros`` does: the simulator node in this process, one ``ros-agent``
process per robot, Fast DDS over loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST,
ROS_DOMAIN_ID from the environment, default 90).

Measured per run (from the run's ``transport`` figures):

* latency: inside each agent, from the odometry callback's start to its ``cmd_vel``
  publish (steady clock): the node's reaction time, decision included; median and p99
  over every tick of every agent;
* round trip: simulator publishes the tick's odometry -> that tick's answer received;
* agent CPU: CPU seconds each agent process used from its first to its last tick, as a
  share of one core over the run's wall time (mean and max over the agents).

The clock is paced at 10 Hz of wall time (``--lockstep``: as fast as the agents answer).

    python benchmarks/ros.py                       # 2, 10, 20 robots, 20 s each, 10 Hz
    python benchmarks/ros.py --robots 2 --duration 10 --json out.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import yaml

from bus import fleet_yaml  # the same fleet as the Zenoh benchmark
from ltlfleet.adapters.ros2.launch import run_ros
from ltlfleet.adapters.ros2.sim_node import SimSettings
from ltlfleet.io.scenario import load_scenario


def measure(n: int, duration_s: float, seed: int, lockstep: bool, workdir: Path) -> dict[str, Any]:
    path = workdir / f"fleet_{n}.yaml"
    path.write_text(yaml.safe_dump(fleet_yaml(n, seed, duration_s), sort_keys=False))
    sc = load_scenario(path)
    settings = SimSettings(duration_s, real_time=not lockstep, tick_timeout_s=1.0,
                           startup_timeout_s=600.0)  # fmt: skip
    t0 = time.monotonic()
    run = run_ros(sc, path, settings, log_dir=workdir / f"logs_{n}")
    total_wall = time.monotonic() - t0
    tr = run.transport.to_json()
    wall = tr["wall_s"]
    shares = [r["agent_cpu_in_run_s"] / wall for r in tr["robots"].values()]
    missing = sum(r["ticks_without_command"] for r in tr["robots"].values())

    def ms(q: dict[str, float | None], key: str) -> float:
        x = q[key]
        return float("nan") if x is None else 1000 * x

    return {
        "robots": n,
        "ticks": tr["ticks"],
        "wall_s": wall,
        "ticks_per_wall_s": tr["ticks"] / wall,
        "startup_and_teardown_s": total_wall - wall,
        "latency_median_ms": ms(tr["latency_s"], "median"),
        "latency_p99_ms": ms(tr["latency_s"], "p99"),
        "round_trip_median_ms": ms(tr["round_trip_s"], "median"),
        "round_trip_p99_ms": ms(tr["round_trip_s"], "p99"),
        "agent_cpu_mean_pct": 100 * statistics.fmean(shares),
        "agent_cpu_max_pct": 100 * max(shares),
        "ticks_without_answer": missing,
        "mode": "lockstep" if lockstep else "real-time 10 Hz",
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 10, 20])
    ap.add_argument("--duration", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--lockstep", action="store_true", help="do not pace the clock")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    os.environ.setdefault("ROS_DOMAIN_ID", "90")
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rows = []
    with tempfile.TemporaryDirectory(prefix="ltlfleet-ros-bench-") as tmp:
        for n in args.robots:
            rows.append(measure(n, args.duration, args.seed, args.lockstep, Path(tmp)))
    print(f"{'robots':>6} {'ticks/s':>8} {'lat med':>9} {'lat p99':>9} {'rtt med':>9} "
          f"{'rtt p99':>9} {'agent cpu':>10} {'max':>6} {'missing':>8}")  # fmt: skip
    for r in rows:
        print(f"{r['robots']:>6} {r['ticks_per_wall_s']:>8.1f} {r['latency_median_ms']:>7.2f}ms "
              f"{r['latency_p99_ms']:>7.2f}ms {r['round_trip_median_ms']:>7.2f}ms "
              f"{r['round_trip_p99_ms']:>7.2f}ms {r['agent_cpu_mean_pct']:>9.1f}% "
              f"{r['agent_cpu_max_pct']:>5.1f}% {r['ticks_without_answer']:>8}")  # fmt: skip
    if args.json is not None:
        meta = {"machine": platform.machine(), "python": platform.python_version(),
                "cpus": os.cpu_count(), "duration_s": args.duration}  # fmt: skip
        args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
