"""The bridge's pure parts: frames, joystick mapping, comm framing, the one seam."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltlfleet.adapters.ros2 import seam
from ltlfleet.adapters.ros2.comm_bus import pack, unpack
from ltlfleet.adapters.ros2.convert import quaternion_from_yaw, yaw_from_quaternion
from ltlfleet.adapters.ros2.names import QOS, Frame, JoyMapping, agent_topics, wrap_angle
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.errors import MissingExtraError
from ltlfleet.geometry import Pose

SRC = Path(__file__).resolve().parents[3] / "src" / "ltlfleet"
coord = st.floats(-50, 50, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
# a shared, loaded machine must not fail a law on generation speed
quiet = settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)


@quiet
@given(coord, coord, angle, coord, coord, angle)
def test_frame_round_trip(x: float, y: float, yaw: float, px: float, py: float,
                          th: float) -> None:  # fmt: skip
    f = Frame(x, y, yaw)
    back = f.from_workspace(f.to_workspace(Pose(px, py, th)))
    assert back.x_m == pytest.approx(px, abs=1e-9) and back.y_m == pytest.approx(py, abs=1e-9)
    assert math.cos(back.theta_rad - th) == pytest.approx(1.0, abs=1e-9)


@quiet
@given(coord, coord, angle, coord, coord)
def test_frame_keeps_distances(x: float, y: float, yaw: float, px: float, py: float) -> None:
    f = Frame(x, y, yaw)
    a, b = f.to_workspace(Pose(0.0, 0.0)), f.to_workspace(Pose(px, py))
    assert math.hypot(b.x_m - a.x_m, b.y_m - a.y_m) == pytest.approx(math.hypot(px, py),
                                                                      abs=1e-9)  # fmt: skip
    assert (a.x_m, a.y_m) == pytest.approx((x, y))


@quiet
@given(angle)
def test_quaternion_yaw_round_trip(yaw: float) -> None:
    assert math.cos(yaw_from_quaternion(*quaternion_from_yaw(yaw)) - yaw) == pytest.approx(1.0)
    assert -math.pi < wrap_angle(yaw + 4 * math.pi) <= math.pi


@quiet
@given(st.floats(-1, 1), st.floats(-1, 1))
def test_joy_round_trip_and_release(v: float, w: float) -> None:
    b, m = UnicycleParams(0.35, 0.7), JoyMapping()
    cmd = Command(v * b.v_max_mps, w * b.w_max_radps)
    got = m.command(*m.joy(cmd, b), b)
    assert got is not None
    assert got.v_mps == pytest.approx(cmd.v_mps) and got.w_radps == pytest.approx(cmd.w_radps)
    assert m.command(*m.joy(None, b), b) is None  # button released: handed back
    assert m.command([5.0, -5.0], [1], b) == Command(-b.v_max_mps, b.w_max_radps)  # clipped


def test_comm_framing() -> None:
    payload = b'{"type":"x","v":1,"data":{"a":"b\\nc"}}'
    assert unpack(pack("fleet/robot/r1/traj", payload)) == ("fleet/robot/r1/traj", payload)
    assert unpack("no newline") is None


def test_every_topic_kind_has_a_qos() -> None:
    t = agent_topics("r1")
    assert t.odom == "/r1/odom" and t.cmd_vel == "/r1/cmd_vel"
    kinds = {"odom", "pose", "people", "joy", "task", "cmd_vel", "status", "plan", "markers",
             "comm", "clock"}  # fmt: skip
    assert kinds == set(QOS)
    assert QOS["plan"].latched and QOS["markers"].latched and QOS["cmd_vel"].reliable


def test_missing_extra_names_it(monkeypatch: pytest.MonkeyPatch) -> None:
    seam.ros.cache_clear()
    monkeypatch.setitem(sys.modules, "rclpy", None)  # import rclpy now fails
    try:
        with pytest.raises(MissingExtraError, match=r"ltlfleet\[ros\]"):
            seam.ros()
    finally:
        seam.ros.cache_clear()


def test_only_the_seam_imports_ros() -> None:
    pattern = re.compile(r"^\s*(import|from)\s+(rclpy|std_msgs|geometry_msgs|nav_msgs|"
                         r"sensor_msgs|visualization_msgs|rosgraph_msgs|builtin_interfaces)\b",
                         re.M)  # fmt: skip
    offenders = [p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")
                 if pattern.search(p.read_text())]  # fmt: skip
    assert offenders == ["adapters/ros2/seam.py"]


def test_ros_agent_without_the_extra_says_which(monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    from ltlfleet.cli.main import main

    seam.ros.cache_clear()
    monkeypatch.setitem(sys.modules, "rclpy", None)
    try:
        status = main(["ros-agent", "examples/paper/exp1_local_comm.yaml", "--robot", "rosie0"])
    finally:
        seam.ros.cache_clear()
    err = capsys.readouterr().err
    assert status != 0 and "pip install 'ltlfleet[ros]'" in err and "Traceback" not in err
