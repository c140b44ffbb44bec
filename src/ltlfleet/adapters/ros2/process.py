"""Starting and stopping the bridge's nodes: one rclpy context per call, always shut down.

:func:`serve_agent` spins one robot's agent node until SIGINT/SIGTERM (it sends a zero
``cmd_vel`` on the way out); :func:`simulate` runs the simulator node for a whole run.
``ros_args`` are the usual ``--ros-args ...`` (``-p name:=value`` parameters,
``-r from:=to`` remappings) and reach rclpy unchanged.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from ltlfleet.adapters.ros2.agent_node import RosAgentNode, settings_from_node
from ltlfleet.adapters.ros2.seam import executor as make_executor
from ltlfleet.adapters.ros2.seam import ros
from ltlfleet.adapters.ros2.sim_node import RosSim, SimSettings
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import RobotParts
from ltlfleet.runtime.sim_server import TransportStats
from ltlfleet.world.scenario import Scenario

__all__ = ["node_name", "ros_context", "serve_agent", "simulate"]


def node_name(robot: str) -> str:
    """A valid ROS 2 node name for a robot's agent (letters, digits, underscores)."""
    safe = "".join(c if c.isalnum() else "_" for c in robot)
    return f"ltlfleet_agent_{safe}"


@contextlib.contextmanager
def ros_context(ros_args: Sequence[str] = ()) -> Iterator[Any]:
    """An initialised rclpy context, shut down on exit."""
    api = ros()
    ctx = api.rclpy.Context()
    args = ["ltlfleet", "--ros-args", *ros_args] if ros_args else None
    api.rclpy.init(args=args, context=ctx)
    try:
        yield ctx
    finally:
        with contextlib.suppress(Exception):
            api.rclpy.try_shutdown(context=ctx)


def serve_agent(
    sc: Scenario, parts: RobotParts, *, ros_args: Sequence[str] = (), sim_time: bool = False
) -> None:
    """Spin ``parts``' robot's agent node until interrupted (SIGINT, or SystemExit)."""
    api = ros()
    with ros_context(ros_args) as ctx:
        params = [api.Parameter("use_sim_time", value=True)] if sim_time else []
        node = api.Node(node_name(parts.ctx.name), context=ctx, parameter_overrides=params)
        agent = RosAgentNode(node, sc, parts, settings_from_node(node, parts.ctx.name))
        executor = make_executor(ctx)
        executor.add_node(node)
        try:
            while ctx.ok():
                executor.spin_once(timeout_sec=0.1)
        finally:
            with contextlib.suppress(Exception):
                agent.stop()
                executor.spin_once(timeout_sec=0.05)  # let the zero leave
            node.destroy_node()


def simulate(
    sc: Scenario, settings: SimSettings, *, scenario_dir: Path = Path("."),
    ros_args: Sequence[str] = (), strategy: str | None = None,
    on_wait: Callable[[], None] | None = None,
) -> tuple[RunResult, TransportStats]:  # fmt: skip
    """Wait for the agents, run the whole clock; the result and transport figures."""
    api = ros()
    with ros_context(ros_args) as ctx:
        node = api.Node("ltlfleet_sim", context=ctx)
        try:
            sim = RosSim(node, sc, settings, scenario_dir, strategy=strategy)
            sim.wait_for_agents(on_wait)
            result = sim.run()
            return result, sim.stats
        finally:
            node.destroy_node()
