"""Fixtures of the ROS 2 tests: an isolated loopback domain, a probe node."""

from support.ros import probe, ros_env

__all__ = ["probe", "ros_env"]
