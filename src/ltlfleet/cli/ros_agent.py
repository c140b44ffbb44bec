"""``ltlfleet ros-agent SCENARIO --robot NAME``: one robot's agent as a ROS 2 node.

Subscribes to the robot's odometry (or pose), the other robots' odometry, ``/people``,
``joy`` and ``task``; publishes ``cmd_vel``, ``plan``, ``status`` and ``markers``
(docs/ros2.md). Every name and the frame transform are node parameters:
``--ros-args -p odom_topic:=/odom -p cmd_vel_topic:=/cmd_vel``. Runs until Ctrl-C or
SIGTERM, and sends a zero velocity when it stops. Needs the ``ros`` extra.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path
from typing import Any

from ltlfleet.cli._netopts import exit_on_sigterm
from ltlfleet.io.scenario import load_scenario
from ltlfleet.world.config import HumanInputSpec

__all__ = ["register"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "ros-agent",
        help="run one robot's agent as a ROS 2 node (needs the ros extra)",
        description="Run one robot's agent (planning, coordination, control) as a ROS 2 "
        "node: odometry, people, joystick and task in; cmd_vel, plan, status, markers out.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--robot", required=True, metavar="NAME", help="which robot to serve")
    p.add_argument("--strategy", default=None, metavar="NAME", help="override the strategy")
    p.add_argument("--seed", type=int, default=None, metavar="N",
                   help="the run's seed (sampling trees); default: the scenario's")
    p.add_argument("--sim-time", action="store_true",
                   help="use /clock for stamps (use_sim_time), as under ltlfleet ros-sim")
    p.add_argument("--joy", action="store_true",
                   help="let a joystick drive this robot (mixed-initiative controller) even "
                   "when the scenario lists no human input for it")
    p.add_argument("--ros-args", nargs=argparse.REMAINDER, default=[], metavar="ARG",
                   help="ROS 2 arguments, e.g. --ros-args -p odom_topic:=/odom (last)")
    p.set_defaults(func=_handler)


def _handler(args: argparse.Namespace) -> int:
    from ltlfleet.adapters.ros2.process import serve_agent
    from ltlfleet.adapters.ros2.seam import ros
    from ltlfleet.runtime.agent_process import prepare_agent

    ros()  # the missing extra is named before any planning work
    exit_on_sigterm()
    sc = load_scenario(args.scenario)
    robot = sc.robot(args.robot).name
    if args.joy and not any(h.robot == robot for h in sc.human_inputs):
        extra = HumanInputSpec(robot=robot, source="scripted")  # silent: the joystick drives
        sc = sc.model_copy(update={"human_inputs": (*sc.human_inputs, extra)})
    seed = sc.seed if args.seed is None else args.seed
    parts = prepare_agent(sc, robot, strategy=args.strategy,
                          scenario_dir=args.scenario.resolve().parent, seed=seed)  # fmt: skip
    print(f"ros-agent {robot}: {parts.label}, ready", file=sys.stderr)
    with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C is how one stops a node
        serve_agent(sc, parts, ros_args=args.ros_args, sim_time=args.sim_time)
    return 0
