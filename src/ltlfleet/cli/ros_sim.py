"""``ltlfleet ros-sim SCENARIO``: the scenario's world as a ROS 2 simulator node.

Simulates the robots (unicycles driven by their ``cmd_vel``) and people, publishes
odometry, ``/people``, ``/clock`` and the scripted human inputs as ``sensor_msgs/Joy``;
one ``ltlfleet ros-agent`` per robot must run on the same ROS 2 domain. Lockstep by
default (each tick waits up to ``--tick-timeout`` for every agent), ``--real-time`` paces
it at wall time. Writes ``DIR/report.json`` (with a ``transport`` section) and
``DIR/trajectories.png``; :func:`run_ros_command` is ``ltlfleet run --ros``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console

from ltlfleet.cli._netopts import exit_on_sigterm
from ltlfleet.io.scenario import load_scenario
from ltlfleet.world.scenario import Scenario

__all__ = ["register", "run_ros_command", "sim_settings"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "ros-sim",
        help="run the simulator as a ROS 2 node (ros-agent nodes drive its robots)",
        description="Simulate a scenario as a ROS 2 node: cmd_vel in; odom, people, /clock, "
        "joy out. Writes report.json and trajectories.png. Needs the ros extra.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--duration", type=float, default=None, metavar="S", help="seconds to simulate")
    p.add_argument("--strategy", default=None, metavar="NAME",
                   help="strategy name recorded in the report (the agents choose theirs)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="output directory (default: ltlfleet-runs/<scenario name>)")
    add_ros_sim_arguments(p)
    p.add_argument("--quiet", action="store_true", help="no summary line")
    p.set_defaults(func=_handler)


def add_ros_sim_arguments(p: argparse.ArgumentParser, *, with_real_time: bool = True) -> None:
    """The clock options of ``ros-sim`` (shared with ``run --ros``)."""
    if with_real_time:
        p.add_argument("--real-time", action="store_true", help="pace the clock at wall time")
    p.add_argument("--tick-timeout", type=float, default=None, metavar="S",
                   help="lockstep: longest wall-clock wait for the agents of one tick (5)")
    p.add_argument("--wait-agents", type=float, default=120.0, metavar="S",
                   help="how long to wait for every agent at the start")


def sim_settings(args: argparse.Namespace, sc: Scenario) -> Any:
    from ltlfleet.adapters.ros2.sim_node import SimSettings

    duration = sc.duration_s if args.duration is None else args.duration
    timeout = 5.0 if args.tick_timeout is None else args.tick_timeout
    return SimSettings(duration, bool(args.real_time), timeout, getattr(args, "wait_agents", 120.0))


def _summary(report: dict[str, Any], out: Path, png: Path) -> None:
    totals, tr = report["totals"], report["transport"]
    med, p99 = tr["latency_s"]["median"], tr["latency_s"]["p99"]
    ms = "-" if med is None else f"{1000 * med:.2f} ms, p99 {1000 * p99:.2f} ms"
    print(f"collisions {totals['collisions']}, replans {totals['replans_total']}, "
          f"all satisfied: {'yes' if totals['all_satisfied'] else 'no'}")  # fmt: skip
    print(f"agent latency (odom in to cmd_vel out): median {ms}")
    print(f"report: {out / 'report.json'}")
    print(f"figure: {png}")


def _handler(args: argparse.Namespace) -> int:
    from ltlfleet.adapters.ros2.process import simulate
    from ltlfleet.adapters.ros2.seam import ros
    from ltlfleet.cli._distributed import write_distributed_outputs as write_outputs

    ros()
    exit_on_sigterm()
    sc = load_scenario(args.scenario)
    out = args.out if args.out is not None else Path("ltlfleet-runs") / (sc.name or
                                                                         args.scenario.stem)
    result, stats = simulate(sc, sim_settings(args, sc), scenario_dir=args.scenario.parent,
                             strategy=args.strategy)  # fmt: skip
    report, png = write_outputs(result, stats, sc, out)
    if not args.quiet:
        _summary(report, out, png)
    return 0


def run_ros_command(
    args: argparse.Namespace, sc: Scenario, out: Path, console: Console | None
) -> int:
    """The body of ``ltlfleet run --ros``: sim here, agents as processes; write, summarise."""
    from ltlfleet.adapters.ros2.launch import run_ros
    from ltlfleet.adapters.ros2.seam import ros
    from ltlfleet.cli._console import table_console
    from ltlfleet.cli._distributed import write_distributed_outputs as write_outputs
    from ltlfleet.cli._outputs import summary_table

    ros()
    if console is not None:
        console.print(f"starting the ROS 2 simulator and {len(sc.robots)} agent(s)")
    run = run_ros(sc, args.scenario, sim_settings(args, sc), log_dir=out / "logs",
                  strategy=args.strategy)  # fmt: skip
    report, png = write_outputs(run.result, run.transport, sc, out, animate=args.animate)
    if console is not None:
        table_console().print(summary_table(report))
    _summary(report, out, png)
    print(f"agent logs: {out / 'logs'}")
    return 0
