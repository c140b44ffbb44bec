"""``ltlfleet ros-sim``: the scenario's world as a ROS 2 node.

Tick k at sim time t_k = k dt:

1. distances, contacts and metrics, as in the in-process runner;
2. publishes ``/clock`` (t_k), ``/people`` (``geometry_msgs/PoseArray``), every robot's
   ``/<robot>/odom`` (``nav_msgs/Odometry`` stamped t_k, twist in the body frame) and,
   for a robot the scenario's human drives, the scripted human input as
   ``sensor_msgs/Joy`` on ``/<robot>/joy`` (the path a real joystick takes);
3. lockstep (the default): waits, at most ``tick_timeout_s`` of wall clock, until every
   robot's agent has answered tick k -- a ``cmd_vel`` received since the odometry went
   out and a ``status`` whose ``time_s`` is t_k. A robot that has not answered keeps its
   last command (as a real base does) and the tick counts as missing for it. With
   ``real_time`` it paces ticks at wall time instead and never waits;
4. steps the world under the newest ``cmd_vel`` of every robot (saturated).

Steps 1 and 4 and the trace are the one tick loop of :mod:`ltlfleet.runtime.tick_loop`
(so the trace records the commands as applied); :class:`_RosSource` does 2 and 3.

The result is the in-process runner's :class:`~ltlfleet.runtime.runner.RunResult`, so
the same report.json and figure are made from it, plus the transport figures (agent
latency odometry-in to cmd_vel-out, round trips, CPU) of
:class:`~ltlfleet.runtime.sim_server.TransportStats`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ltlfleet.adapters.ros2.convert import set_pose, time_msg, twist_command
from ltlfleet.adapters.ros2.names import CLOCK_TOPIC, PEOPLE_TOPIC, QOS, JoyMapping, agent_topics
from ltlfleet.adapters.ros2.seam import executor, qos, ros
from ltlfleet.dynamics import Command, saturate
from ltlfleet.errors import LtlfleetError
from ltlfleet.geometry import Point
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.agent_process import prepare_agent
from ltlfleet.runtime.sim_server import world_model
from ltlfleet.runtime.strategies import HumanInputSource, HumanView
from ltlfleet.runtime.tick_loop import RunResult, SourceTotals, TickCommands, run_ticks
from ltlfleet.runtime.transport_stats import RobotTransport, TransportStats
from ltlfleet.sim.collisions import StepGeometry
from ltlfleet.sim.sensing import Detections
from ltlfleet.sim.world import SimModel, WorldState, initial_world
from ltlfleet.world.scenario import Scenario

__all__ = ["RosSim", "SimSettings"]


@dataclass(frozen=True, slots=True)
class SimSettings:
    """How the simulator keeps time."""

    duration_s: float
    real_time: bool = False
    tick_timeout_s: float = 5.0
    startup_timeout_s: float = 120.0
    joy: JoyMapping = field(default_factory=JoyMapping)


@dataclass(slots=True)
class _Inbox:
    """What one robot's agent sent: newest command, answers of this tick, status."""

    command: Command = field(default_factory=Command)
    commands_since: int = 0
    answered_s: float | None = None
    cycles: int = 0
    replans: int = 0
    events: list[TimedEvent] = field(default_factory=list)
    status: dict[str, Any] = field(default_factory=dict)


class RosSim:
    """The simulator node (see the module docstring)."""

    def __init__(
        self, node: Any, sc: Scenario, settings: SimSettings, scenario_dir: Path,
        *, strategy: str | None = None,
    ) -> None:  # fmt: skip
        self.api, self.node, self.sc, self.s = ros(), node, sc, settings
        self.side = world_model(sc, strategy=strategy)
        names = self.side.model.robot_names
        self.names = names
        self.inbox = {n: _Inbox() for n in names}
        self.stats = TransportStats({n: RobotTransport() for n in names})
        self._tick_s: float | None = None
        self._sent_at = 0.0
        self._t_wall0 = 0.0
        self.humans: dict[int, HumanInputSource] = {}
        for i in sorted(self.side.human_robots):
            parts = prepare_agent(sc, names[i], scenario_dir=scenario_dir)
            if parts.human is not None:
                self.humans[i] = parts.human
        self._make_io()

    def _make_io(self) -> None:
        api, node = self.api, self.node
        self.clock_pub = node.create_publisher(api.Clock, CLOCK_TOPIC, qos(QOS["clock"]))
        self.people_pub = node.create_publisher(api.PoseArray, PEOPLE_TOPIC, qos(QOS["people"]))
        self.odom_pub, self.joy_pub, self.cmd_sub = [], {}, []
        for i, n in enumerate(self.names):
            t = agent_topics(n)
            self.odom_pub.append(node.create_publisher(api.Odometry, t.odom, qos(QOS["odom"])))
            if i in self.side.human_robots:
                self.joy_pub[i] = node.create_publisher(api.Joy, t.joy, qos(QOS["joy"]))
            self.cmd_sub.append(node.create_subscription(
                api.Twist, t.cmd_vel, lambda m, n=n: self._on_cmd(n, m), qos(QOS["cmd_vel"])))
            node.create_subscription(api.String, t.status, lambda m, n=n: self._on_status(n, m),
                                     qos(QOS["status"]))  # fmt: skip
        self.executor = executor(node.context)
        self.executor.add_node(node)

    def _on_cmd(self, robot: str, msg: Any) -> None:
        box = self.inbox[robot]
        if not self.s.real_time and box.commands_since and self._answered(box):
            return  # lockstep: this tick is answered; a later stop (stale inputs) is not it
        box.command = twist_command(msg)
        box.commands_since += 1

    def _answered(self, box: _Inbox) -> bool:
        """Whether ``box``'s agent answered the current tick (status stamped with it)."""
        a, t = box.answered_s, self._tick_s
        return a is not None and t is not None and abs(a - t) < 1e-6

    def _on_status(self, robot: str, msg: Any) -> None:
        try:
            st = json.loads(msg.data)
            box = self.inbox[robot]
            box.status = st
            box.cycles, box.replans = int(st["cycles"]), int(st["replans"])
            box.events += [TimedEvent(float(e["time_s"]), robot, e["kind"], str(e["detail"]))
                           for e in st["events"]]  # fmt: skip
            if st["mode"] in ("auto", "human"):
                box.answered_s = float(st["time_s"])
                rt = self.stats.robots[robot]
                if self._answered(box):
                    rt.round_trip_s.append(time.monotonic() - self._sent_at)
                if st.get("latency_s") is not None:
                    rt.latency_s.append(float(st["latency_s"]))
                if rt.cpu_first_s is None:
                    rt.cpu_first_s = float(st["cpu_s"])
                rt.cpu_s = max(rt.cpu_s, float(st["cpu_s"]))
        except (ValueError, KeyError, TypeError):
            self.stats.malformed += 1

    def wait_for_agents(self, check: Callable[[], None] | None = None) -> None:
        """Block until every agent publishes cmd_vel and hears every odometry topic;
        ``check`` is called while waiting (it raises to give up, e.g. an agent died)."""
        deadline = time.monotonic() + self.s.startup_timeout_s
        n = len(self.names)
        while True:
            ready = [s.get_publisher_count() >= 1 and p.get_subscription_count() >= n
                     for s, p in zip(self.cmd_sub, self.odom_pub, strict=True)]  # fmt: skip
            if all(ready):
                break
            if time.monotonic() > deadline:
                missing = ", ".join(nm for nm, ok in zip(self.names, ready, strict=True) if not ok)
                raise LtlfleetError(f"agents not up after {self.s.startup_timeout_s:g} s: "
                                    f"{missing}")  # fmt: skip
            if check is not None:
                check()
            self.executor.spin_once(timeout_sec=0.05)
        settle = time.monotonic() + 1.0  # let the agents discover each other, too
        while time.monotonic() < settle:
            self.executor.spin_once(timeout_sec=0.05)

    # ---- one tick -------------------------------------------------------------------
    def _publish(self, t: float, world: WorldState, pxy: Any, rxy: Any) -> None:
        api, stamp = self.api, time_msg(self.api, t)
        self.clock_pub.publish(api.Clock(clock=stamp))
        people = api.PoseArray()
        people.header.stamp, people.header.frame_id = stamp, "map"
        for x, y in pxy:
            people.poses.append(set_pose(api.Pose(), Point(float(x), float(y))))
        self.people_pub.publish(people)
        for i, rs in enumerate(world.robots):
            od = api.Odometry()
            od.header.stamp, od.header.frame_id = stamp, "map"
            od.child_frame_id = f"{self.names[i]}/base_link"
            set_pose(od.pose.pose, rs.pose)
            od.twist.twist.linear.x, od.twist.twist.angular.z = (
                rs.command.v_mps, rs.command.w_radps)
            self.odom_pub[i].publish(od)
        for i, pub in self.joy_pub.items():
            self._publish_joy(i, pub, t, world, pxy, rxy, stamp)

    def _publish_joy(self, i: int, pub: Any, t: float, world: WorldState, pxy: Any, rxy: Any,
                     stamp: Any) -> None:  # fmt: skip
        src = self.humans.get(i)
        rs, rm = world.robots[i], self.side.model.robots[i]
        cmd = None
        if src is not None:
            view = HumanView(
                t, rs.pose, tuple(Point(float(x), float(y)) for x, y in pxy),
                tuple(Point(float(x), float(y)) for j, (x, y) in enumerate(rxy) if j != i),
                rm.task.trap_regions(rs.buchi),
            )  # fmt: skip
            cmd = src.poll(view)
        axes, buttons = self.s.joy.joy(cmd, rm.bounds)
        msg = self.api.Joy(axes=axes, buttons=buttons)
        msg.header.stamp = stamp
        pub.publish(msg)

    def _await(self, t: float, sent_at: float) -> None:
        """Lockstep: wait until every agent answered tick t (or the timeout)."""
        deadline = sent_at + self.s.tick_timeout_s
        while True:
            if all(b.commands_since > 0 and self._answered(b) for b in self.inbox.values()):
                self.executor.spin_once(timeout_sec=0.0)
                return
            left = deadline - time.monotonic()
            if left <= 0:
                return
            self.executor.spin_once(timeout_sec=min(left, 0.01))

    def _commands(self) -> list[Command]:
        out = []
        for i, n in enumerate(self.names):
            box, rt = self.inbox[n], self.stats.robots[n]
            if self._answered(box):
                rt.on_time += 1
            else:
                rt.missing += 1
            rt.views_sent += 1
            box.commands_since = 0
            out.append(saturate(box.command, self.side.model.robots[i].bounds))
        return out

    def run(self) -> RunResult:
        """Run the clock for the whole duration; the run's result (transport: ``stats``).

        The tick is the in-process runner's (:func:`~ltlfleet.runtime.tick_loop.run_ticks`);
        :class:`_RosSource` publishes the odometry and collects ``cmd_vel``.
        """
        model = self.side.model
        seed = self.sc.seed
        rng = np.random.default_rng(seed)
        person_rngs = [np.random.default_rng(s if s is not None else [seed, k])
                       for k, s in enumerate(self.side.person_seeds)]  # fmt: skip
        world = initial_world(model, rng)
        steps = max(0, round(self.s.duration_s / model.dt_s))
        t_wall0 = time.monotonic()
        result = run_ticks(
            model, world, _RosSource(self, t_wall0), steps=steps, rng=rng,
            person_rngs=person_rngs, plans=self.side.plans, seed=seed,
            strategy_names=self.side.strategy_names,
        )  # fmt: skip
        self.stats.ticks = steps
        self.stats.wall_s = time.monotonic() - t_wall0
        return result

    def _tick(self, k: int, t: float, world: WorldState) -> TickCommands:
        """Publish tick k, wait for (or pace to) the answers, take the newest commands."""
        sent_at = time.monotonic()
        self._tick_s, self._sent_at = t, sent_at
        self._publish(t, world, world.person_xy(), world.robot_xy())
        if self.s.real_time:
            self._pace(self._t_wall0 + (k + 1) * self.side.model.dt_s)
        else:
            self._await(t, sent_at)
        human = tuple(self.inbox[nm].status.get("mode") == "human" for nm in self.names)
        return TickCommands(tuple(self._commands()), human)

    def _pace(self, until: float) -> None:
        while True:
            left = until - time.monotonic()
            if left <= 0:
                return
            self.executor.spin_once(timeout_sec=min(left, 0.01))

    def _totals(self) -> SourceTotals:
        self.executor.spin_once(timeout_sec=0.05)  # the last statuses
        boxes = [self.inbox[nm] for nm in self.names]
        return SourceTotals(
            tuple(b.cycles for b in boxes), tuple(b.replans for b in boxes), self.side.plans,
            tuple(e for b in boxes for e in b.events),  # stamped by the agents
        )


class _RosSource:
    """The ROS 2 simulator's command source (:class:`~ltlfleet.runtime.tick_loop.CommandSource`).

    The agent nodes do not send their plans: the final plans are the initial ones.
    """

    def __init__(self, sim: RosSim, t_wall0: float) -> None:
        self.sim = sim
        sim._t_wall0 = t_wall0

    @property
    def agents(self) -> Sequence[Agent]:
        return ()

    @property
    def accepts_changes(self) -> bool:
        return False

    def commands(
        self, k: int, t: float, model: SimModel, world: WorldState, geo: StepGeometry,
        detections: Sequence[Detections],
    ) -> TickCommands:  # fmt: skip
        return self.sim._tick(k, t, world)

    def after_step(self, k: int) -> None:
        return None

    def totals(self) -> SourceTotals:
        return self.sim._totals()
