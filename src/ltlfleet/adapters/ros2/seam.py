"""The one module of ltlfleet that imports rclpy and the ROS 2 message packages.

Everything else in :mod:`ltlfleet.adapters.ros2` reaches ROS 2 through :func:`ros`,
which imports the ``ros`` extra lazily (``pip install 'ltlfleet[ros]'``: rclpy, the
Fast DDS RMW and the message packages, as wheels from PyPI) and raises
:class:`~ltlfleet.errors.MissingExtraError` naming that extra when it is missing.
:func:`qos` turns the pure QoS specs of :mod:`ltlfleet.adapters.ros2.names` into
rclpy profiles.
"""

from __future__ import annotations

import io
import os
import sys
from dataclasses import dataclass
from functools import cache
from typing import Any

from ltlfleet.adapters.ros2.names import QosSpec
from ltlfleet.errors import MissingExtraError

__all__ = ["RosApi", "default_localhost", "executor", "qos", "ros"]


@dataclass(frozen=True, slots=True, eq=False)
class RosApi:
    """rclpy and the message classes the bridge uses (typed ``Any``: rclpy is untyped)."""

    rclpy: Any
    Node: Any
    Executor: Any
    FastExecutor: Any
    Time: Any
    Duration: Any
    Parameter: Any
    SteadyClock: Any
    qos_module: Any
    Odometry: Any
    Path: Any
    PoseStamped: Any
    PoseArray: Any
    Pose: Any
    Twist: Any
    Joy: Any
    String: Any
    Clock: Any
    Marker: Any
    MarkerArray: Any


@cache
def ros() -> RosApi:
    """Import rclpy and the messages once; MissingExtraError when the extra is absent."""
    try:
        import rclpy
        import rclpy.qos
        from builtin_interfaces.msg import Time
        from geometry_msgs.msg import Pose, PoseArray, PoseStamped, Twist
        from nav_msgs.msg import Odometry, Path
        from rclpy.clock import Clock as RosClock
        from rclpy.clock import ClockType
        from rclpy.duration import Duration
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.parameter import Parameter
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import Joy
        from std_msgs.msg import String
        from visualization_msgs.msg import Marker, MarkerArray
    except ImportError as exc:  # also the RMW's missing shared library
        raise MissingExtraError(f"ROS 2 ({exc.name or exc})", "ros") from None
    try:  # the C++ events executor: far less Python work per callback than spin_once
        from rclpy.experimental import EventsExecutor as fast
    except ImportError:
        fast = SingleThreadedExecutor
    return RosApi(
        rclpy, Node, SingleThreadedExecutor, fast, Time, Duration, Parameter,
        lambda: RosClock(clock_type=ClockType.STEADY_TIME), rclpy.qos, Odometry,
        Path, PoseStamped, PoseArray, Pose, Twist, Joy, String, Clock, Marker, MarkerArray,
    )  # fmt: skip


def qos(spec: QosSpec) -> Any:
    """The rclpy QoSProfile of a spec."""
    q = ros().qos_module
    return q.QoSProfile(
        depth=spec.depth,
        history=q.HistoryPolicy.KEEP_LAST,
        reliability=q.ReliabilityPolicy.RELIABLE
        if spec.reliable
        else q.ReliabilityPolicy.BEST_EFFORT,
        durability=q.DurabilityPolicy.TRANSIENT_LOCAL
        if spec.latched
        else q.DurabilityPolicy.VOLATILE,
    )


def default_localhost(env: dict[str, str] | None = None) -> dict[str, str]:
    """``env`` (default: this process's) with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST when
    unset: a run whose processes are all on this machine needs no network discovery."""
    out = dict(os.environ if env is None else env)
    out.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return out


def executor(context: Any) -> Any:
    """The executor the nodes spin: rclpy's C++ EventsExecutor where it can start.

    It turns on ``faulthandler`` on ``sys.stderr``, which needs a real file; under a
    captured stderr (pytest, a GUI) it gets the process's original one for that call.
    Falls back to the Python SingleThreadedExecutor.
    """
    api = ros()
    saved = sys.stderr
    try:
        try:
            saved.fileno()
        except (AttributeError, OSError, ValueError, io.UnsupportedOperation):
            sys.stderr = sys.__stderr__
        return api.FastExecutor(context=context)
    except (OSError, ValueError, io.UnsupportedOperation):
        return api.Executor(context=context)
    finally:
        sys.stderr = saved
