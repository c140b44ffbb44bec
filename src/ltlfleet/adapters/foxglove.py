"""Foxglove: a run as MCAP with Foxglove schemas, and live through the SDK's WebSocket server.

The seam to ``foxglove-sdk`` (extra ``foxglove``), imported lazily. :class:`FoxgloveLog`
is a runner ``before_tick`` hook (:mod:`ltlfleet.runtime.tick_hook`) that logs every
tick, stamped with the simulation time (log time = t_s in nanoseconds), on:

* ``/scene`` -- ``foxglove.SceneUpdate`` (protobuf): the regions (outlines and names,
  blocked ones filled), obstacles, each robot (footprint cylinder, heading arrow,
  sensing ring), its planned path, and the people;
* ``/robots/<name>/pose`` -- ``foxglove.PoseInFrame`` (protobuf), frame ``world``;
* ``/status`` -- JSON: per robot its mode, region, Büchi set and cycles;
* ``/events`` -- JSON: the run's events as they happen.

To an MCAP file (``--mcap FILE``, :func:`open_log`) or live to Foxglove
(``--foxglove [PORT]``: ``foxglove.start_server``, subprotocol ``foxglove.sdk.v1``), or
both: they share one :class:`foxglove.Context`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ltlfleet.adapters.web.protocol import robot_mode
from ltlfleet.errors import MissingExtraError
from ltlfleet.geometry import Shape
from ltlfleet.runtime.tick_hook import TickState
from ltlfleet.sim.world import SimModel, WorldState

__all__ = ["FoxgloveLog", "close_sinks", "open_log"]

FRAME = "world"
_PALETTE = [(0.12, 0.47, 0.71), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16), (0.58, 0.40, 0.74),
            (1.0, 0.5, 0.05), (0.09, 0.75, 0.81)]  # fmt: skip


_STATUS_SCHEMA: dict[str, Any] = {
    "title": "ltlfleet.Status", "type": "object",
    "properties": {"t_s": {"type": "number"}, "step": {"type": "integer"},
                   "robots": {"type": "array", "items": {"type": "object", "properties": {
                       "name": {"type": "string"}, "mode": {"type": "string"},
                       "region": {"type": ["string", "null"]}, "cycles": {"type": "integer"},
                       "buchi": {"type": "array", "items": {"type": "integer"}}}}}},
}  # fmt: skip
_EVENT_SCHEMA: dict[str, Any] = {
    "title": "ltlfleet.Event", "type": "object",
    "properties": {"t_s": {"type": "number"}, "robot": {"type": "string"},
                   "kind": {"type": "string"}, "detail": {"type": "string"}},
}  # fmt: skip


def _sdk() -> Any:
    try:
        import foxglove
    except ModuleNotFoundError:
        raise MissingExtraError("foxglove-sdk", "foxglove") from None
    return foxglove


class FoxgloveLog:
    """Logs each tick to the channels of one Foxglove context; see the module docstring."""

    def __init__(self, *, context: Any | None = None) -> None:
        fg = _sdk()
        from foxglove import channels

        self._fg = fg
        self._m = fg.messages
        self.context = context if context is not None else fg.Context()
        ctx = self.context
        self.scene = channels.SceneUpdateChannel("/scene", context=ctx)
        self.status = fg.Channel("/status", schema=_STATUS_SCHEMA, context=ctx)
        self.events = fg.Channel("/events", schema=_EVENT_SCHEMA, context=ctx)
        self._poses: dict[str, Any] = {}
        self._seen_events = 0
        self._plans: dict[str, Any] = {}
        self.ticks = 0

    def __call__(self, state: TickState) -> tuple[SimModel, WorldState] | None:
        t_ns = round(state.time_s * 1e9)
        m = self._m
        stamp = m.Timestamp(int(t_ns // 1_000_000_000), int(t_ns % 1_000_000_000))
        entities = self._static(state, stamp) if state.step == 0 or self._changed(state) else []
        for i, (rm, rs) in enumerate(zip(state.model.robots, state.world.robots, strict=True)):
            pose = self._pose(rs.pose.x_m, rs.pose.y_m, rs.pose.theta_rad)
            chan = self._poses.get(rm.name)
            if chan is None:
                from foxglove.channels import PoseInFrameChannel

                chan = PoseInFrameChannel(f"/robots/{rm.name}/pose", context=self.context)
                self._poses[rm.name] = chan
            chan.log(m.PoseInFrame(timestamp=stamp, frame_id=FRAME, pose=pose), log_time=t_ns)
            entities.append(self._robot(i, rm.name, rm.footprint_radius_m,
                                        rm.sensing_radius_m, pose, stamp))  # fmt: skip
        for pm, ps in zip(state.model.people, state.world.people, strict=True):
            entities.append(m.SceneEntity(
                timestamp=stamp, frame_id=FRAME, id=f"person/{pm.name}",
                cylinders=[m.CylinderPrimitive(
                    pose=self._pose(ps.position.x_m, ps.position.y_m, 0.0, z=0.85),
                    size=m.Vector3(x=2 * pm.radius_m, y=2 * pm.radius_m, z=1.7),
                    bottom_scale=1.0, top_scale=1.0, color=m.Color(r=0.1, g=0.1, b=0.1, a=1.0))],
            ))  # fmt: skip
        self.scene.log(m.SceneUpdate(entities=entities), log_time=t_ns)
        self._log_status(state, t_ns)
        self.ticks += 1
        return None

    # ---- pieces ----
    def _pose(self, x: float, y: float, theta: float, *, z: float = 0.0) -> Any:
        m = self._m
        return m.Pose(position=m.Vector3(x=x, y=y, z=z),
                      orientation=m.Quaternion(x=0.0, y=0.0, z=math.sin(theta / 2),
                                               w=math.cos(theta / 2)))  # fmt: skip

    def _outline(self, shape: Shape, colour: Any, thickness: float = 0.02) -> Any:
        m = self._m
        pts = [m.Point3(x=v.x_m, y=v.y_m, z=0.0) for v in shape.vertices()]
        return m.LinePrimitive(type=m.LinePrimitiveLineType.LineLoop, thickness=thickness,
                               points=pts, color=colour)  # fmt: skip

    def _changed(self, state: TickState) -> bool:
        return any(self._plans.get(a.ctx.name) is not a.plan for a in state.agents)

    def _static(self, state: TickState, stamp: Any) -> list[Any]:
        """Regions, obstacles and plans: at the start and whenever a plan changes."""
        m = self._m
        ws = state.model.workspace
        grey, dark = m.Color(r=0.6, g=0.6, b=0.6, a=1.0), m.Color(r=0.3, g=0.3, b=0.3, a=1.0)
        lines = [self._outline(r.shape, dark if i in ws.blocked else grey)
                 for i, r in enumerate(ws.regions)]  # fmt: skip
        lines += [self._outline(o, dark, 0.05) for o in ws.obstacles]
        texts = [m.TextPrimitive(pose=self._pose(r.centre.x_m, r.centre.y_m, 0.0), billboard=True,
                                 font_size=0.25, text=r.name, color=grey)
                 for r in ws.regions]  # fmt: skip
        cubes = [m.CubePrimitive(pose=self._pose(ws.regions[i].centre.x_m,
                                                 ws.regions[i].centre.y_m, 0.0, z=0.05),
                                 size=m.Vector3(x=0.95, y=0.95, z=0.1), color=dark)
                 for i in sorted(ws.blocked)]  # fmt: skip
        out = [m.SceneEntity(timestamp=stamp, frame_id=FRAME, id="workspace", lines=lines,
                             texts=texts, cubes=cubes)]  # fmt: skip
        for i, a in enumerate(state.agents):
            self._plans[a.ctx.name] = a.plan
            path = [*a.plan.prefix, *a.plan.suffix[1:]]
            r, g, b = _PALETTE[i % len(_PALETTE)]
            pts = [m.Point3(x=ws.regions[k].centre.x_m, y=ws.regions[k].centre.y_m, z=0.02)
                   for k in path]  # fmt: skip
            out.append(m.SceneEntity(timestamp=stamp, frame_id=FRAME, id=f"plan/{a.ctx.name}",
                                     lines=[m.LinePrimitive(
                                         type=m.LinePrimitiveLineType.LineStrip, thickness=0.04,
                                         points=pts, color=m.Color(r=r, g=g, b=b, a=0.8))]))
        return out

    def _robot(self, i: int, name: str, radius: float, sensing: float, pose: Any,
               stamp: Any) -> Any:  # fmt: skip
        m = self._m
        r, g, b = _PALETTE[i % len(_PALETTE)]
        colour = m.Color(r=r, g=g, b=b, a=1.0)
        ring = m.CylinderPrimitive(pose=pose, size=m.Vector3(x=2 * sensing, y=2 * sensing, z=0.01),
                                   bottom_scale=1.0, top_scale=1.0,
                                   color=m.Color(r=r, g=g, b=b, a=0.12))  # fmt: skip
        body = m.CylinderPrimitive(pose=pose, size=m.Vector3(x=2 * radius, y=2 * radius, z=0.3),
                                   bottom_scale=1.0, top_scale=1.0, color=colour)  # fmt: skip
        arrow = m.ArrowPrimitive(pose=pose, shaft_length=1.5 * radius, shaft_diameter=0.04,
                                 head_length=0.1, head_diameter=0.1, color=colour)  # fmt: skip
        return m.SceneEntity(timestamp=stamp, frame_id=FRAME, id=f"robot/{name}",
                             cylinders=[ring, body], arrows=[arrow])  # fmt: skip

    def _log_status(self, state: TickState, t_ns: int) -> None:
        names = state.model.workspace.names
        robots = [
            {"name": a.ctx.name, "mode": robot_mode(a),
             "region": names[rs.region] if rs.region is not None else None,
             "buchi": sorted(rs.buchi), "cycles": a.laps}
            for a, rs in zip(state.agents, state.world.robots, strict=True)
        ]  # fmt: skip
        self.status.log({"t_s": state.time_s, "step": state.step, "robots": robots},
                        log_time=t_ns)  # fmt: skip
        for e in state.events[self._seen_events :]:
            self.events.log({"t_s": e.time_s, "robot": e.robot, "kind": e.kind,
                             "detail": e.detail}, log_time=t_ns)  # fmt: skip
        self._seen_events = len(state.events)


def open_log(
    *, mcap: Path | None = None, foxglove_port: int | None = None, host: str = "127.0.0.1"
) -> tuple[FoxgloveLog, list[Any]]:
    """A :class:`FoxgloveLog` writing to ``mcap`` and/or serving on ``foxglove_port``;
    also returns the sinks to close (``.close()`` the writer, ``.stop()`` the server)."""
    fg = _sdk()
    log = FoxgloveLog()
    sinks: list[Any] = []
    if mcap is not None:
        mcap.parent.mkdir(parents=True, exist_ok=True)
        sinks.append(fg.open_mcap(str(mcap), allow_overwrite=True, context=log.context))
    if foxglove_port is not None:
        sinks.append(fg.start_server(name="ltlfleet", host=host, port=foxglove_port,
                                     context=log.context))  # fmt: skip
    return log, sinks


def close_sinks(sinks: list[Any]) -> None:
    """Finish the MCAP file and stop the server."""
    for s in sinks:
        if hasattr(s, "close"):
            s.close()
        else:
            s.stop()
