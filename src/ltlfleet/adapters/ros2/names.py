"""Topic names, QoS, frames and the joystick mapping of the ROS 2 bridge (pure data).

Every topic of one robot is ``/<robot>/<leaf>`` by default and can be renamed by a
node parameter of the same name (``odom_topic``, ``cmd_vel_topic``, ...; see
docs/ros2.md). :data:`QOS` is the quality of service of every topic, in one table, so
the documentation, the agent node and the simulator node cannot disagree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Pose

__all__ = [
    "COMM_TOPIC",
    "PEOPLE_TOPIC",
    "QOS",
    "AgentTopics",
    "Frame",
    "JoyMapping",
    "QosSpec",
    "agent_topics",
    "wrap_angle",
]

PEOPLE_TOPIC = "/people"
COMM_TOPIC = "/ltlfleet/comm"
CLOCK_TOPIC = "/clock"


@dataclass(frozen=True, slots=True)
class QosSpec:
    """Keep-last ``depth``; reliable or best effort; latched (transient local) or volatile."""

    depth: int
    reliable: bool = True
    latched: bool = False


# topic kind -> QoS (docs/ros2.md prints this table)
QOS: dict[str, QosSpec] = {
    "odom": QosSpec(10),
    "pose": QosSpec(10),
    "people": QosSpec(10),
    "joy": QosSpec(10),
    "task": QosSpec(10),
    "cmd_vel": QosSpec(10),
    "status": QosSpec(50),
    "plan": QosSpec(1, latched=True),
    "markers": QosSpec(1, latched=True),
    "comm": QosSpec(100),
    "clock": QosSpec(10),
}


@dataclass(frozen=True, slots=True)
class AgentTopics:
    """The topics of one robot's agent (absolute names)."""

    odom: str
    pose: str
    joy: str
    task: str
    cmd_vel: str
    plan: str
    status: str
    markers: str
    people: str = PEOPLE_TOPIC
    comm: str = COMM_TOPIC


def agent_topics(robot: str) -> AgentTopics:
    """The default topics of ``robot``: ``/<robot>/odom`` and so on."""
    leaves = ("odom", "pose", "joy", "task", "cmd_vel", "plan", "status", "markers")
    return AgentTopics(*(f"/{robot}/{leaf}" for leaf in leaves))


def wrap_angle(a_rad: float) -> float:
    """``a_rad`` in (-pi, pi]."""
    w = math.atan2(math.sin(a_rad), math.cos(a_rad))
    return math.pi if w == -math.pi else w


@dataclass(frozen=True, slots=True)
class Frame:
    """Where the input frame (``odom``, motion capture) sits in the workspace frame.

    A point p in the input frame is ``R(yaw_rad) p + (x_m, y_m)`` in the workspace; a
    heading theta is ``theta + yaw_rad``. The identity by default.

    >>> Frame(1.0, 0.0, math.pi / 2).to_workspace(Pose(1.0, 0.0, 0.0)).y_m
    1.0
    """

    x_m: float = 0.0
    y_m: float = 0.0
    yaw_rad: float = 0.0

    def to_workspace(self, p: Pose) -> Pose:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return Pose(
            self.x_m + c * p.x_m - s * p.y_m,
            self.y_m + s * p.x_m + c * p.y_m,
            wrap_angle(p.theta_rad + self.yaw_rad),
        )

    def from_workspace(self, p: Pose) -> Pose:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        dx, dy = p.x_m - self.x_m, p.y_m - self.y_m
        return Pose(c * dx + s * dy, -s * dx + c * dy, wrap_angle(p.theta_rad - self.yaw_rad))

    def velocity_to_workspace(self, vx: float, vy: float) -> tuple[float, float]:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return c * vx - s * vy, s * vx + c * vy


@dataclass(frozen=True, slots=True)
class JoyMapping:
    """``sensor_msgs/Joy`` to a command, as teleop_twist_joy does by default.

    While button ``enable_button`` is held the human drives: ``axes[axis_v]`` (stick up =
    +1) times v_max and ``axes[axis_w]`` (left = +1) times w_max; released, the robot is
    handed back (no human command).
    """

    axis_v: int = 1
    axis_w: int = 0
    enable_button: int = 0

    def command(self, axes: list[float], buttons: list[int], b: UnicycleParams) -> Command | None:
        held = len(buttons) > self.enable_button and buttons[self.enable_button] != 0
        if not held:
            return None
        v = axes[self.axis_v] if len(axes) > self.axis_v else 0.0
        w = axes[self.axis_w] if len(axes) > self.axis_w else 0.0
        v, w = max(-1.0, min(1.0, float(v))), max(-1.0, min(1.0, float(w)))
        return Command(v * b.v_max_mps, w * b.w_max_radps)

    def joy(self, cmd: Command | None, b: UnicycleParams) -> tuple[list[float], list[int]]:
        """The axes and buttons a joystick sends for ``cmd`` (None: released)."""
        n_axes = max(self.axis_v, self.axis_w) + 1
        axes = [0.0] * n_axes
        buttons = [0] * (self.enable_button + 1)
        if cmd is not None:
            axes[self.axis_v] = max(-1.0, min(1.0, cmd.v_mps / b.v_max_mps))
            axes[self.axis_w] = max(-1.0, min(1.0, cmd.w_radps / b.w_max_radps))
            buttons[self.enable_button] = 1
        return axes, buttons
