"""The live session: the runner's ``before_tick`` hook that serves a run to the page.

At every tick, in the simulation's thread, :class:`LiveSession`

1. publishes the ``world`` (first tick) and ``plan`` messages (at start and after a
   change), then the tick's ``frame`` (at most ``max_frame_hz`` per wall-clock second
   when the run is faster than that);
2. paces the run: tick k is held until ``t_k / speed`` wall-clock seconds have passed
   since the last change of speed (speed 0: as fast as possible); while paused it
   waits, applying messages as they come; ``step`` runs one tick and pauses again;
3. applies the viewers' control messages (:mod:`ltlfleet.adapters.web.changes`):
   takeover, handback, task, block, unblock -- each becomes a record of the
   ``human_inputs`` timeline with this tick, and rejected ones get an ``error`` reply;
4. works out each held robot's command for the tick: the viewer's last ``drive``
   message while it is younger than the input timeout (``mic.takeover_timeout_s``, in
   wall-clock seconds, as a joystick's stick is read in real time), none after -- a
   ``drive`` record whenever that changes.

The simulation never waits on a viewer: publishing only hands text to the server's
loop (:class:`~ltlfleet.adapters.web.server.LiveServer`).
"""

from __future__ import annotations

import queue
import time
from collections.abc import Callable, Sequence
from typing import Any

from ltlfleet.adapters.web.changes import Changes
from ltlfleet.adapters.web.protocol import (
    ClientMessage,
    frame_message,
    plan_message,
    robot_mode,
    world_message,
)
from ltlfleet.adapters.web.server import LiveServer
from ltlfleet.errors import InfeasibleTaskError, LtlfleetError, LtlSyntaxError
from ltlfleet.planning import Plan
from ltlfleet.runtime.tick_hook import TickState
from ltlfleet.sim.world import SimModel, WorldState

__all__ = ["LiveSession"]

_POLL_S = 0.02


class LiveSession:
    """The live view's tick hook; see the module docstring."""

    def __init__(
        self,
        server: LiveServer,
        changes: Changes,
        *,
        duration_s: float,
        speed: float = 1.0,
        input_timeout_s: float = 0.5,
        max_frame_hz: float = 25.0,
        clock: Callable[[], float] = time.monotonic,
        plans: Sequence[Plan] = (),
    ) -> None:
        self.server, self.changes = server, changes
        self.duration_s = duration_s
        self.speed = speed
        self.input_timeout_s = input_timeout_s
        self.frame_period_s = 1.0 / max_frame_hz
        self.clock = clock
        self.plans = tuple(plans)  # first plans, for a run whose agents are elsewhere
        self.paused = False
        self.step_once = False
        self.finished = False
        self.records: list[dict[str, Any]] = []
        self._drives: dict[int, tuple[float, float, float]] = {}  # robot -> (v, w, wall time)
        self._in_force: dict[int, tuple[float, float] | None] = {}
        self._ref: tuple[float, float] | None = None  # (sim time, wall time) of the pace
        self._last_frame_wall = -1e9
        self._seen_events = 0

    # ---- the hook ----
    def __call__(self, state: TickState) -> tuple[SimModel, WorldState] | None:
        if state.step == 0:
            self._publish_world(state)
        if self.step_once:
            self.step_once, self.paused = False, True
            self._status(state)
        self.finished = state.last
        self._frame(state, force=self.paused or state.last)
        self._wait(state)
        self._drain(state)
        self._drive_commands(state)
        if state.last:
            self._status(state)
        self._publish_replans(state)
        return self.changes.synced(state)

    def _publish_replans(self, state: TickState) -> None:
        for i in sorted(self.changes.replanned):
            self._publish_plan(state, i)
        self.changes.replanned.clear()

    def _wait(self, state: TickState) -> None:
        """Hold the tick until its pace time (or while paused), applying messages."""
        while not state.last:
            if self.paused:
                self._drain(state, timeout_s=_POLL_S)
                continue
            if self.speed <= 0:
                return
            now = self.clock()
            if self._ref is None:
                self._ref = (state.time_s, now)
            due = self._ref[1] + (state.time_s - self._ref[0]) / self.speed
            if now >= due:
                return
            self._drain(state, timeout_s=min(_POLL_S, due - now))

    def _drain(self, state: TickState, *, timeout_s: float = 0.0) -> None:
        try:
            item = self.server.inbox.get(timeout=timeout_s) if timeout_s > 0 else \
                self.server.inbox.get_nowait()  # fmt: skip
        except queue.Empty:
            return
        while True:
            self._handle(state, *item)
            self._publish_replans(state)
            try:
                item = self.server.inbox.get_nowait()
            except queue.Empty:
                return

    # ---- control messages ----
    def _handle(self, state: TickState, cid: int, msg: ClientMessage) -> None:
        if msg.type in ("pause", "resume", "step", "speed"):
            self._pacing(state, msg)
        elif not state.agents:  # a distributed run: the agents live in other processes
            self.server.reply(cid, {"type": "error", "of": msg.type, "robot": msg.robot,
                                    "message": f"{msg.type} is not available in a distributed "
                                    "run (the live view only watches it)"})  # fmt: skip
            return
        elif msg.type == "drive":
            i = self.changes.names.index(msg.robot)
            self._drives[i] = (msg.v_mps, msg.w_radps, self.clock())
            return  # acknowledged by the frames (the robot's mode and motion)
        else:
            rec = self._record_of(state, msg)
            try:
                self.changes.apply(rec, state)
            except LtlSyntaxError as exc:
                self.server.reply(cid, {"type": "error", "of": msg.type, "robot": msg.robot,
                                        "column": exc.column, "message": str(exc)})  # fmt: skip
                return
            except (InfeasibleTaskError, ValueError, LtlfleetError) as exc:
                self.server.reply(cid, {"type": "error", "of": msg.type, "robot": msg.robot,
                                        "message": str(exc)})  # fmt: skip
                return
            self.records.append(rec)
            if msg.type == "handback":
                i = self.changes.names.index(msg.robot)
                self._drives.pop(i, None)
                self._in_force.pop(i, None)
        self.server.reply(cid, {"type": "ack", "of": msg.type, "robot": msg.robot,
                                "step": state.step})  # fmt: skip

    def _record_of(self, state: TickState, msg: ClientMessage) -> dict[str, Any]:
        rec: dict[str, Any] = {"step": state.step, "t_s": state.time_s, "type": msg.type}
        if msg.type in ("block", "unblock"):
            rec["region"] = msg.region
        else:
            rec["robot"] = msg.robot
        if msg.type == "task":
            rec["ltl"] = msg.ltl
        return rec

    def _pacing(self, state: TickState, msg: ClientMessage) -> None:
        if msg.type == "pause":
            self.paused = True
        elif msg.type == "resume":
            self.paused = False
        elif msg.type == "step":
            self.paused, self.step_once = False, True
        else:
            self.speed = msg.speed
        self._ref = None  # pace afresh from here
        self._status(state)
        if self.paused:
            self._frame(state, force=True)  # the page shows exactly where the run stopped

    def _drive_commands(self, state: TickState) -> None:
        """The command in force for each held robot this tick; a record when it changes."""
        now = self.clock()
        for i, src in self.changes.remote.items():
            if not src.engaged:
                continue
            d = self._drives.get(i)
            cmd = (d[0], d[1]) if d is not None and now - d[2] <= self.input_timeout_s else None
            if cmd == self._in_force.get(i):
                continue
            self._in_force[i] = cmd
            rec = {"step": state.step, "t_s": state.time_s, "type": "drive",
                   "robot": self.changes.names[i], "v_mps": None if cmd is None else cmd[0],
                   "w_radps": None if cmd is None else cmd[1]}  # fmt: skip
            self.changes.apply(rec, state)
            self.records.append(rec)

    # ---- publishing ----
    def _publish_world(self, state: TickState) -> None:
        remote = self.changes.remote
        drivable = [i in remote for i in range(len(state.model.robots))]
        self.server.publish(world_message(state.model, duration_s=self.duration_s,
                                          drivable=drivable,
                                          token=self.server.token is not None))  # fmt: skip
        if state.agents:
            for i in range(len(state.agents)):
                self._publish_plan(state, i)
        for rm, rs, plan, ltl in zip(state.model.robots, state.world.robots, self.plans,
                                     self.changes.ltl, strict=False):  # fmt: skip
            if not state.agents:
                self.server.publish(plan_message(rm.name, ltl, rm.task, plan, rs.buchi,
                                                 state.model.workspace))  # fmt: skip
        self._status(state)

    def _publish_plan(self, state: TickState, i: int) -> None:
        a = state.agents[i]
        self.server.publish(
            plan_message(a.ctx.name, self.changes.ltl[i], a.ctx.task, a.plan, a.buchi,
                         a.ctx.workspace)
        )  # fmt: skip

    def _status(self, state: TickState) -> None:
        self.server.publish({"type": "status", "state": self.state_name, "speed": self.speed,
                             "t_s": state.time_s})  # fmt: skip

    @property
    def state_name(self) -> str:
        return "finished" if self.finished else "paused" if self.paused else "running"

    def _frame(self, state: TickState, *, force: bool) -> None:
        now = self.clock()
        if not force and now - self._last_frame_wall < self.frame_period_s:
            return
        self._last_frame_wall = now
        new = state.events[self._seen_events :]
        self._seen_events = len(state.events)
        events = [{"t_s": e.time_s, "robot": e.robot, "kind": e.kind, "detail": e.detail}
                  for e in new[-50:]]  # fmt: skip
        n = len(state.model.robots)
        modes = [self._mode(state, i) if state.agents else "remote" for i in range(n)]
        cycles = [a.laps for a in state.agents] if state.agents else [None] * n
        self.server.publish(frame_message(state.world, state.model, modes=modes, cycles=cycles,
                                          events=events, status=self.state_name))  # fmt: skip

    def _mode(self, state: TickState, i: int) -> str:
        src = self.changes.remote.get(i)
        return robot_mode(state.agents[i], held=src is not None and src.engaged)

    def after_run(self, *, poll_s: float = 0.2) -> None:
        """Answer control messages after the run ended (the page stays up): an error each."""
        try:
            cid, msg = self.server.inbox.get(timeout=poll_s)
        except queue.Empty:
            return
        if msg.type != "handback":
            self.server.reply(cid, {"type": "error", "of": msg.type, "robot": msg.robot,
                                    "message": "the run has ended"})  # fmt: skip
