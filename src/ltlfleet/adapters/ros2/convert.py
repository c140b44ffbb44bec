"""Between ltlfleet's types and ROS 2 messages: poses, twists, stamps, paths.

Message classes come from :func:`ltlfleet.adapters.ros2.seam.ros`; the functions here
only read and fill fields, so they stay small and testable.
"""

from __future__ import annotations

import math
from typing import Any

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose

__all__ = [
    "pose_from_msg",
    "quaternion_from_yaw",
    "set_pose",
    "stamp_seconds",
    "time_msg",
    "twist_command",
    "twist_msg",
    "yaw_from_quaternion",
]


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The heading (rotation about z) of a unit quaternion."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw_rad: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw_rad`` about z."""
    return 0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0)


def pose_from_msg(pose: Any) -> Pose:
    """A ``geometry_msgs/Pose`` as a planar pose."""
    q = pose.orientation
    yaw = yaw_from_quaternion(q.x, q.y, q.z, q.w)
    return Pose(float(pose.position.x), float(pose.position.y), yaw)


def set_pose(msg: Any, p: Pose | Point) -> Any:
    """Fill a ``geometry_msgs/Pose`` from a pose (or a point, heading 0); returns ``msg``."""
    msg.position.x, msg.position.y = float(p.x_m), float(p.y_m)
    theta = p.theta_rad if isinstance(p, Pose) else 0.0
    x, y, z, w = quaternion_from_yaw(theta)
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = x, y, z, w
    return msg


def stamp_seconds(stamp: Any) -> float:
    """A ``builtin_interfaces/Time`` in seconds."""
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def time_msg(api: Any, t_s: float) -> Any:
    """A ``builtin_interfaces/Time`` for ``t_s`` seconds (rounded to the nanosecond)."""
    ns = round(t_s * 1e9)
    return api.Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def twist_msg(api: Any, cmd: Command) -> Any:
    """A ``geometry_msgs/Twist``: linear.x = v, angular.z = w."""
    msg = api.Twist()
    msg.linear.x, msg.angular.z = float(cmd.v_mps), float(cmd.w_radps)
    return msg


def twist_command(msg: Any) -> Command:
    """The unicycle command of a ``geometry_msgs/Twist`` (other components ignored)."""
    return Command(float(msg.linear.x), float(msg.angular.z))
