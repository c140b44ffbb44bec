"""``ltlfleet run --ros``: the simulator node here, one ``ros-agent`` process per robot.

Every process is on this machine, so :func:`run_ros` sets
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` when the environment leaves it unset; it
keeps the environment's ``ROS_DOMAIN_ID``, so a user's own nodes (RViz, a recorder, a
joystick driver) on that domain see and join the run. Agents are children of a
:class:`~ltlfleet.runtime.procs.ProcessGroup`: stopped (SIGTERM, then SIGKILL) when the
run ends, fails or is interrupted; each writes a log under ``log_dir``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ltlfleet.adapters.ros2.process import simulate
from ltlfleet.adapters.ros2.seam import default_localhost
from ltlfleet.adapters.ros2.sim_node import SimSettings
from ltlfleet.errors import LtlfleetError
from ltlfleet.runtime.procs import ProcessGroup, ltlfleet_argv
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.sim_server import TransportStats
from ltlfleet.world.scenario import Scenario

__all__ = ["RosRun", "agent_argv", "run_ros"]


@dataclass(frozen=True, slots=True, eq=False)
class RosRun:
    """The result, the transport figures and every agent's exit status."""

    result: RunResult
    transport: TransportStats
    agent_exit_codes: dict[str, int | None]


def agent_argv(scenario_path: Path, robot: str, strategy: str | None) -> list[str]:
    """The command line of one robot's ``ros-agent`` on simulated time."""
    argv = ltlfleet_argv("ros-agent", str(scenario_path), "--robot", robot, "--sim-time")
    return argv + (["--strategy", strategy] if strategy else [])


def run_ros(
    sc: Scenario, scenario_path: Path, settings: SimSettings, *, log_dir: Path,
    strategy: str | None = None,
) -> RosRun:  # fmt: skip
    """Start the agents, run the simulator node until the end, stop the agents."""
    env = default_localhost()
    os.environ.update({k: env[k] for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE",)})
    with ProcessGroup(log_dir) as group:
        for r in sc.robots:
            group.start(r.name, agent_argv(scenario_path, r.name, strategy), env=env)

        def check() -> None:
            for name, code in group.exited().items():
                tail = group.get(name).log_tail(600).strip().splitlines()
                last = tail[-1] if tail else "no output"
                raise LtlfleetError(f"agent {name} exited with status {code}: {last}")

        result, stats = simulate(sc, settings, scenario_dir=scenario_path.parent,
                                 strategy=strategy, on_wait=check)  # fmt: skip
        group.stop_all()
        codes = {c.name: c.returncode for c in group.children}
    return RosRun(result, stats, codes)
