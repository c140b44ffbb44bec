"""The ROS 2 agent node against a separate test node: joystick takeover, task changes.

The test node plays the robot's driver (odometry in, cmd_vel out) and the operator
(``sensor_msgs/Joy``, ``std_msgs/String`` tasks); the agent node is the real
:class:`~ltlfleet.adapters.ros2.agent_node.RosAgentNode` in its own rclpy context.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from ltlfleet.adapters.ros2.convert import set_pose, time_msg
from ltlfleet.geometry import Pose
from ltlfleet.io.scenario import load_scenario
from support.ros import AgentThread, Probe, start_agent

ROOT = Path(__file__).resolve().parents[3]
EXP1 = ROOT / "examples" / "paper" / "exp1_local_comm.yaml"
START = Pose(5.5, 3.5, 3.14159)


@pytest.fixture
def agent(probe: Probe) -> Iterator[AgentThread]:
    sc = load_scenario(EXP1)
    a = start_agent(sc, "rosie0", EXP1.parent, joy=True)
    api = probe.spinner.api
    for leaf, tp in (("cmd_vel", api.Twist), ("status", api.String), ("plan", api.Path)):
        probe.listen(f"/rosie0/{leaf}", tp)
    probe.publisher("/rosie0/odom", api.Odometry)
    probe.publisher("/rosie0/joy", api.Joy)
    probe.publisher("/rosie0/task", api.String)
    probe.wait_for(lambda: probe.pubs["/rosie0/odom"].get_subscription_count() > 0
                   and probe.pubs["/rosie0/task"].get_subscription_count() > 0
                   and probe.node.count_publishers("/rosie0/cmd_vel") > 0, 30.0,
                   "the agent node")  # fmt: skip
    yield a
    a.spinner.close()


def _statuses(probe: Probe) -> list[dict[str, Any]]:
    return [json.loads(m.data) for _, m in probe.heard["/rosie0/status"]]


def _events(probe: Probe) -> list[dict[str, Any]]:
    return [e for s in _statuses(probe) for e in s["events"]]


def _drive(probe: Probe, ticks: int, k0: int, joy: tuple[float, float, int] | None) -> int:
    """Send ``ticks`` odometry messages (robot parked at START), each after the previous
    tick's cmd_vel came back; with ``joy`` = (v axis, w axis, button) a Joy before each."""
    api = probe.spinner.api
    for k in range(k0, k0 + ticks):
        if joy is not None:
            v, w, b = joy
            probe.pubs["/rosie0/joy"].publish(api.Joy(axes=[w, v], buttons=[b]))
        od = api.Odometry()
        od.header.stamp = time_msg(api, 0.1 * k)
        set_pose(od.pose.pose, START)
        n = len(probe.heard["/rosie0/cmd_vel"])
        probe.pubs["/rosie0/odom"].publish(od)
        probe.wait_for(lambda n=n: len(probe.heard["/rosie0/cmd_vel"]) > n, 20.0, "cmd_vel")
    return k0 + ticks


def test_joy_takes_over_within_the_mic_and_hands_back(probe: Probe, agent: AgentThread) -> None:
    k = _drive(probe, 5, 0, None)
    assert _statuses(probe)[-1]["mode"] == "auto"
    k = _drive(probe, 10, k, (1.0, 0.0, 1))  # stick full forward, button held
    st = _statuses(probe)[-1]
    assert st["mode"] == "human"
    assert any(e["kind"] == "takeover" for e in _events(probe))
    twist = probe.heard["/rosie0/cmd_vel"][-1][1]
    v_max = agent.agent.agent.ctx.bounds.v_max_mps
    assert 0.0 < twist.linear.x <= v_max + 1e-9  # forward, as pushed, within the bounds
    _drive(probe, 15, k, (0.0, 0.0, 0))  # released: handed back after the MIC's hold time
    assert any(e["kind"] == "handback" for e in _events(probe))
    assert _statuses(probe)[-1]["mode"] == "auto"


def test_task_change_replans_and_bad_task_is_rejected(probe: Probe, agent: AgentThread) -> None:
    k = _drive(probe, 3, 0, None)
    before = _statuses(probe)[-1]
    n_plans = len(probe.heard["/rosie0/plan"])
    probe.pubs["/rosie0/task"].publish(probe.spinner.api.String(data="[]<> R1 && []<> R6"))
    probe.wait_for(lambda: any(e["kind"] == "task_changed" for e in _events(probe)), 10.0,
                   "task_changed")  # fmt: skip
    st = _statuses(probe)[-1]
    assert st["task"] == "[]<> R1 && []<> R6"
    assert st["replans"] == before["replans"] + 1
    probe.wait_for(lambda: len(probe.heard["/rosie0/plan"]) > n_plans, 5.0, "the new plan")
    plan = probe.heard["/rosie0/plan"][-1][1]
    xy = {(round(p.pose.position.x, 2), round(p.pose.position.y, 2)) for p in plan.poses}
    assert (0.5, 0.5) in xy and (5.5, 0.5) in xy  # R1 and R6, the new task's regions
    k = _drive(probe, 3, k, None)
    for bad, why in (("[]<> (R1 &&", "column"), ("[]<> R99", "R99")):
        probe.pubs["/rosie0/task"].publish(probe.spinner.api.String(data=bad))
        probe.wait_for(lambda bad=bad: any(e["kind"] == "task_rejected" and bad in e["detail"]
                                           for e in _events(probe)), 10.0, "task_rejected")
        st = _statuses(probe)[-1]
        assert st["last_event"]["kind"] == "task_rejected" and why in st["last_event"]["detail"]
        assert st["task"] == "[]<> R1 && []<> R6"  # kept its task
    _drive(probe, 2, k, None)
    assert _statuses(probe)[-1]["task"] == "[]<> R1 && []<> R6"
