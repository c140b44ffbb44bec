"""``ltlfleet ros-agent``: one robot's agent as a ROS 2 node.

The node wraps the runtime :class:`~ltlfleet.runtime.agent.Agent` -- the same object,
strategy and :meth:`~ltlfleet.runtime.agent.Agent.step` the in-process runner ticks --
and feeds it from ROS 2 topics (docs/ros2.md has the full table):

* in: its odometry (``nav_msgs/Odometry``) or pose (``geometry_msgs/PoseStamped``), in
  an input frame placed in the workspace by :class:`~ltlfleet.adapters.ros2.names.Frame`;
  the other robots' odometry and ``/people`` (``geometry_msgs/PoseArray``), sensed
  inside the robot's sensing radius; ``joy`` (``sensor_msgs/Joy``); ``task``
  (``std_msgs/String``, a new LTL task, validated by
  :func:`~ltlfleet.runtime.run_changes.change_task`);
* out: ``cmd_vel`` (``geometry_msgs/Twist``, saturated to the robot's bounds),
  ``plan`` (``nav_msgs/Path``), ``status`` (``std_msgs/String``, JSON) and ``markers``
  (``visualization_msgs/MarkerArray``); broadcasts between robots on the shared comm
  topic (:mod:`~ltlfleet.adapters.ros2.comm_bus`).

One tick per odometry message whose stamp is at least ``dt_s`` after the last tick's
(a simulator in lockstep sends exactly one per tick; a real base may send faster). A
watchdog on the *steady* clock (sim time freezes when the simulator dies) sends a zero
``cmd_vel`` once the odometry is older than ``stale_after_s``, and the node sends zero
when it shuts down.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ltlfleet.adapters.ros2.comm_bus import RosCommBus
from ltlfleet.adapters.ros2.convert import pose_from_msg, set_pose, stamp_seconds, twist_msg
from ltlfleet.adapters.ros2.markers import marker_array, plan_points
from ltlfleet.adapters.ros2.names import QOS, Frame, JoyMapping, agent_topics
from ltlfleet.adapters.ros2.seam import qos, ros
from ltlfleet.dynamics import Command, saturate
from ltlfleet.errors import LtlfleetError
from ltlfleet.geometry import Point, Pose
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.run_changes import change_task
from ltlfleet.runtime.setup import RobotParts
from ltlfleet.sim.sensing import Detections, detections_from_distances, pairwise_distances
from ltlfleet.world.scenario import Scenario

__all__ = ["AgentSettings", "RosAgentNode", "settings_from_node"]


@dataclass(frozen=True, slots=True)
class AgentSettings:
    """The node's parameters (docs/ros2.md, "Parameters")."""

    topics: dict[str, str]
    input_kind: str = "odom"
    frame: Frame = field(default_factory=Frame)
    workspace_frame: str = "map"
    stale_after_s: float = 0.3
    watchdog_period_s: float = 0.05
    joy: JoyMapping = field(default_factory=JoyMapping)
    other_odom: str = "/{robot}/odom"
    person_radius_m: float = 0.25


def settings_from_node(node: Any, robot: str) -> AgentSettings:
    """Declare the node's parameters (defaults: docs/ros2.md) and read them."""
    d = agent_topics(robot)
    topics = {}
    for name in ("odom", "pose", "joy", "task", "cmd_vel", "plan", "status", "markers",
                 "people", "comm"):  # fmt: skip
        topics[name] = str(node.declare_parameter(f"{name}_topic", getattr(d, name)).value)
    p = {k: node.declare_parameter(k, v).value for k, v in (
        ("input", "odom"), ("frame_x_m", 0.0), ("frame_y_m", 0.0), ("frame_yaw_rad", 0.0),
        ("workspace_frame", "map"), ("stale_after_s", 0.3), ("joy_axis_v", 1),
        ("joy_axis_w", 0), ("joy_enable_button", 0), ("other_odom_topic", "/{robot}/odom"),
        ("person_radius_m", 0.25),
    )}  # fmt: skip
    if p["input"] not in ("odom", "pose"):
        raise LtlfleetError(f"parameter input: {p['input']!r} is not odom or pose")
    return AgentSettings(
        topics, str(p["input"]), Frame(float(p["frame_x_m"]), float(p["frame_y_m"]),
        float(p["frame_yaw_rad"])), str(p["workspace_frame"]), float(p["stale_after_s"]),
        0.05, JoyMapping(int(p["joy_axis_v"]), int(p["joy_axis_w"]),
        int(p["joy_enable_button"])), str(p["other_odom_topic"]), float(p["person_radius_m"]),
    )  # fmt: skip


@dataclass(slots=True)
class _Sensed:
    """The newest pose and world-frame velocity of a sensed body."""

    x_m: float
    y_m: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    stamp_s: float = 0.0


@dataclass(slots=True)
class _Clock:
    last_tick_stamp_s: float | None = None
    last_input_steady_s: float | None = None
    last_joy_steady_s: float = -1e9
    stale: bool = False
    pending: list[TimedEvent] = field(default_factory=list)
    last_event: TimedEvent | None = None
    shown: tuple[Any, ...] = ()


class RosAgentNode:
    """One robot's agent node (see the module docstring)."""

    def __init__(self, node: Any, sc: Scenario, parts: RobotParts, settings: AgentSettings):
        api = ros()
        self.api, self.node, self.sc, self.s = api, node, sc, settings
        self.robot = parts.ctx.name
        self.bus = RosCommBus(node, settings.topics["comm"])
        self.agent = Agent(parts.ctx, parts.strategy, self.bus, parts.plan, parts.start)
        self.task_ltl = sc.robot(self.robot).task
        self.robots: dict[str, _Sensed] = {}
        self.people: list[_Sensed] = []
        self.radii = {r.name: r.footprint_radius_m for r in sc.robots}
        self.person_names = [p.name for p in sc.people]
        self.person_radii = [p.radius_m for p in sc.people]
        self.joy_cmd: Command | None = None
        self.clock = _Clock()
        self._make_io(parts)
        self.latency_s: list[float] = []

    def _make_io(self, parts: RobotParts) -> None:
        api, node, t = self.api, self.node, self.s.topics
        if self.s.input_kind == "odom":
            node.create_subscription(api.Odometry, t["odom"], self._on_odom, qos(QOS["odom"]))
        else:
            node.create_subscription(api.PoseStamped, t["pose"], self._on_pose, qos(QOS["pose"]))
        for r in self.sc.robots:
            if r.name != self.robot:
                node.create_subscription(
                    api.Odometry, self.s.other_odom.format(robot=r.name),
                    lambda m, n=r.name: self._on_other(n, m), qos(QOS["odom"]),
                )  # fmt: skip
        node.create_subscription(api.PoseArray, t["people"], self._on_people, qos(QOS["people"]))
        node.create_subscription(api.Joy, t["joy"], self._on_joy, qos(QOS["joy"]))
        node.create_subscription(api.String, t["task"], self._on_task, qos(QOS["task"]))
        self.plan_pub = node.create_publisher(api.Path, t["plan"], qos(QOS["plan"]))
        self.markers_pub = node.create_publisher(api.MarkerArray, t["markers"],
                                                 qos(QOS["markers"]))  # fmt: skip
        self.status_pub = node.create_publisher(api.String, t["status"], qos(QOS["status"]))
        self._publish_plan(0.0)
        for note in parts.notes:
            self._note("hold", note, 0.0)
        # cmd_vel last: a simulator waits for this publisher to know the agent is ready
        self.cmd_pub = node.create_publisher(api.Twist, t["cmd_vel"], qos(QOS["cmd_vel"]))
        node.create_timer(self.s.watchdog_period_s, self._watchdog, clock=api.SteadyClock())

    # ---- inputs -------------------------------------------------------------------
    def _on_odom(self, msg: Any) -> None:
        t_in = time.monotonic()
        pose = self.s.frame.to_workspace(pose_from_msg(msg.pose.pose))
        self._input(stamp_seconds(msg.header.stamp), pose, t_in)

    def _on_pose(self, msg: Any) -> None:
        t_in = time.monotonic()
        pose = self.s.frame.to_workspace(pose_from_msg(msg.pose))
        self._input(stamp_seconds(msg.header.stamp), pose, t_in)

    def _on_other(self, name: str, msg: Any) -> None:
        p = self.s.frame.to_workspace(pose_from_msg(msg.pose.pose))
        v = float(msg.twist.twist.linear.x)
        vx, vy = v * np.cos(p.theta_rad), v * np.sin(p.theta_rad)
        self.robots[name] = _Sensed(p.x_m, p.y_m, float(vx), float(vy))

    def _on_people(self, msg: Any) -> None:
        t = stamp_seconds(msg.header.stamp)
        new = []
        for k, pm in enumerate(msg.poses):
            p = self.s.frame.to_workspace(pose_from_msg(pm))
            s = _Sensed(p.x_m, p.y_m, stamp_s=t)
            old = self.people[k] if k < len(self.people) else None
            if old is not None and t > old.stamp_s:
                s.vx_mps = (s.x_m - old.x_m) / (t - old.stamp_s)
                s.vy_mps = (s.y_m - old.y_m) / (t - old.stamp_s)
            new.append(s)
        self.people = new

    def _on_joy(self, msg: Any) -> None:
        self.joy_cmd = self.s.joy.command(list(msg.axes), list(msg.buttons), self.agent.ctx.bounds)
        self.clock.last_joy_steady_s = time.monotonic()

    def _on_task(self, msg: Any) -> None:
        t = self.clock.last_tick_stamp_s or 0.0
        text = str(msg.data)
        try:
            change_task(self.agent, text)
        except (LtlfleetError, ValueError) as exc:
            self._note("task_rejected", f"{text!r}: {exc}", t)
            self._publish_status(t, None, "rejected")
            return
        self.task_ltl = text
        self._note("task_changed", text, t)
        self._publish_plan(t)
        self._publish_status(t, None, "replanned")

    # ---- the tick -----------------------------------------------------------------
    def _input(self, stamp_s: float, pose: Pose, t_in: float) -> None:
        self.clock.last_input_steady_s = t_in
        last = self.clock.last_tick_stamp_s
        if last is not None and stamp_s < last + 0.5 * self.agent.ctx.dt_s:
            return  # faster than the control period (or a repeat): wait for the next one
        self.clock.last_tick_stamp_s = stamp_s
        if self.clock.stale:
            self.clock.stale = False
        self.tick(stamp_s, pose, t_in)

    def detections(self, pose: Pose) -> Detections:
        """What the robot senses: others and people inside its sensing radius."""
        names = (self.robot, *self.robots)
        rxy = np.array([[pose.x_m, pose.y_m]] + [[s.x_m, s.y_m] for s in self.robots.values()])
        rvel = np.array([[0.0, 0.0]] + [[s.vx_mps, s.vy_mps] for s in self.robots.values()])
        rrad = np.array([self.radii.get(n, 0.2) for n in names])
        pxy = np.array([[s.x_m, s.y_m] for s in self.people]).reshape(-1, 2)
        pvel = np.array([[s.vx_mps, s.vy_mps] for s in self.people]).reshape(-1, 2)
        pn = tuple(self.person_names[k] if k < len(self.person_names) else f"person{k}"
                   for k in range(len(self.people)))  # fmt: skip
        prad = np.array([self.person_radii[k] if k < len(self.person_radii)
                         else self.s.person_radius_m for k in range(len(self.people))])  # fmt: skip
        rd = pairwise_distances(rxy[:1], rxy)
        pd = pairwise_distances(rxy[:1], pxy)
        return detections_from_distances(
            0, self.agent.ctx.sensing_radius_m, rd, pd, (names, rxy, rvel, rrad),
            (pn, pxy, pvel, prad),
        )  # fmt: skip

    def _human(self) -> Command | None:
        if time.monotonic() - self.clock.last_joy_steady_s > self.s.stale_after_s:
            return None  # the joystick went quiet: hand back
        return self.joy_cmd

    def tick(self, t_s: float, pose: Pose, t_in: float) -> None:
        """One control tick on the newest inputs (the in-process runner's agent step)."""
        self.agent.receive()
        traps_before = self.agent.ctx.task.trap_regions(self.agent.buchi)
        out = self.agent.step(t_s, pose, self.detections(pose), self._human())
        cmd = saturate(out.command, self.agent.ctx.bounds)
        self.cmd_pub.publish(twist_msg(self.api, cmd))
        self.latency_s.append(time.monotonic() - t_in)
        self.clock.pending += out.events
        traps = self.agent.ctx.task.trap_regions(self.agent.buchi)
        if out.replanned or traps != traps_before:
            self._publish_plan(t_s)
        self._publish_status(t_s, cmd, "human" if out.human_driven else "auto")

    def _watchdog(self) -> None:
        last = self.clock.last_input_steady_s
        if last is None or self.clock.stale:
            return
        if time.monotonic() - last > self.s.stale_after_s:
            self.clock.stale = True
            self.stop()
            t = self.clock.last_tick_stamp_s or 0.0
            self._note("input_stale", f"no pose for {self.s.stale_after_s:g} s: stopped", t)
            self._publish_status(t, Command(), "stale")

    def stop(self) -> None:
        """Send a zero velocity (inputs stale, shutdown)."""
        self.cmd_pub.publish(twist_msg(self.api, Command()))

    # ---- outputs ------------------------------------------------------------------
    def _note(self, kind: Any, detail: str, t_s: float) -> None:
        self.clock.pending.append(TimedEvent(t_s, self.robot, kind, detail))

    def _stamp(self) -> Any:
        return self.node.get_clock().now().to_msg()

    def _publish_plan(self, t_s: float) -> None:
        api, a = self.api, self.agent
        stamp = self._stamp()
        path = api.Path()
        path.header.frame_id, path.header.stamp = self.s.workspace_frame, stamp
        for p in plan_points(a.plan, a.ctx.centres):
            ps = api.PoseStamped()
            ps.header = path.header
            set_pose(ps.pose, Point(p.x_m, p.y_m))
            path.poses.append(ps)
        self.plan_pub.publish(path)
        traps = a.ctx.task.trap_regions(a.buchi)
        self.markers_pub.publish(marker_array(api, a.ctx.workspace, a.plan, traps,
                                              self.s.workspace_frame, stamp))  # fmt: skip

    def status(self, t_s: float, cmd: Command | None, mode: str) -> dict[str, Any]:
        """The JSON of ``/<robot>/status`` (docs/ros2.md): region, Büchi set, cycles, ..."""
        a = self.agent
        events = self.clock.pending
        self.clock.pending = []
        if events:
            self.clock.last_event = events[-1]
        le = self.clock.last_event

        def ev(e: TimedEvent) -> dict[str, Any]:
            return {"time_s": e.time_s, "kind": e.kind, "detail": e.detail}

        return {
            "robot": self.robot, "time_s": t_s, "mode": mode, "task": self.task_ltl,
            "region": None if a.region is None else a.ctx.workspace.names[a.region],
            "buchi": sorted(a.buchi), "cycles": a.laps, "replans": a.replans,
            "command": None if cmd is None else [cmd.v_mps, cmd.w_radps],
            "last_event": None if le is None else ev(le), "events": [ev(e) for e in events],
            "latency_s": self.latency_s[-1] if self.latency_s else None,
            "cpu_s": time.process_time(),
        }  # fmt: skip

    def _publish_status(self, t_s: float, cmd: Command | None, mode: str) -> None:
        body = json.dumps(self.status(t_s, cmd, mode), separators=(",", ":"))
        self.status_pub.publish(self.api.String(data=body))
