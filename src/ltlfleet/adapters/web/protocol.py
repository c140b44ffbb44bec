"""The live view's WebSocket protocol (version 1), purely: parse what clients send, build
what the server sends. Documented in docs/live.md.

Server to client (JSON text): ``world`` once per connection, ``plan`` per robot at start
and on every change, ``frame`` every tick (or at the display rate), ``status`` when the
run is paused, resumed, sped up or ends, ``ack`` after an accepted control message and
``error`` after a rejected one. Client to server: ``takeover``, ``drive``, ``handback``,
``task``, ``block``, ``unblock``, ``pause``, ``resume``, ``step``, ``speed``. A malformed
or unknown message is answered by an ``error`` and changes nothing.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

from ltlfleet.geometry import Shape
from ltlfleet.io.plot_run import atom_polarities
from ltlfleet.logic import parse
from ltlfleet.planning import Plan, Task
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.strategies.mixed_initiative import MicMemory
from ltlfleet.sim.world import SimModel, WorldState
from ltlfleet.world import Workspace

__all__ = [
    "CONTROL_TYPES",
    "MESSAGE_TYPES",
    "PROTOCOL",
    "SPEEDS",
    "ClientMessage",
    "ProtocolError",
    "frame_message",
    "parse_client",
    "plan_message",
    "robot_mode",
    "world_message",
]

PROTOCOL: Final = 1
SPEEDS: Final = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)  # and 0 = as fast as possible
_ROBOT_TYPES = frozenset({"takeover", "drive", "handback", "task"})
CONTROL_TYPES: Final = _ROBOT_TYPES | {"block", "unblock", "pause", "resume", "step", "speed"}
MESSAGE_TYPES: Final = CONTROL_TYPES


class ProtocolError(ValueError):
    """A client message that cannot be accepted; the text goes back in an ``error``."""


@dataclass(frozen=True, slots=True)
class ClientMessage:
    """A well-formed client message (fields not used by its type keep their defaults)."""

    type: str
    robot: str = ""
    v_mps: float = 0.0
    w_radps: float = 0.0
    ltl: str = ""
    region: str = ""
    speed: float = 1.0
    token: str | None = None


def _number(raw: Mapping[str, Any], key: str) -> float:
    value = raw.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ProtocolError(f"{key}: expected a finite number, got {value!r}")
    return float(value)


def _text(raw: Mapping[str, Any], key: str) -> str:
    value = raw.get(key)
    if not isinstance(value, str) or not value:
        raise ProtocolError(f"{key}: expected a non-empty string, got {value!r}")
    return value


def parse_client(text: str | bytes, robots: Sequence[str], regions: Sequence[str]) -> ClientMessage:
    """The message in ``text``; ProtocolError naming the field and the problem otherwise.

    >>> parse_client('{"type": "drive", "robot": "r1", "v_mps": 0.2, "w_radps": 0}', ["r1"], [])
    ClientMessage(type='drive', robot='r1', v_mps=0.2, w_radps=0.0, ltl='', region='', \
speed=1.0, token=None)
    >>> parse_client('{"type": "fly"}', ["r1"], [])
    Traceback (most recent call last):
    ...
    ltlfleet.adapters.web.protocol.ProtocolError: type: unknown message type 'fly' (known: \
block, drive, handback, pause, resume, speed, step, takeover, task, unblock)
    """
    try:
        raw = json.loads(text)
    except (ValueError, UnicodeDecodeError) as exc:
        raise ProtocolError(f"not JSON: {exc}") from None
    if not isinstance(raw, dict):
        raise ProtocolError("expected a JSON object")
    kind = raw.get("type")
    if kind not in MESSAGE_TYPES:
        known = ", ".join(sorted(MESSAGE_TYPES))
        raise ProtocolError(f"type: unknown message type {kind!r} (known: {known})")
    token = raw.get("token")
    if token is not None and not isinstance(token, str):
        raise ProtocolError("token: expected a string")
    fields: dict[str, Any] = {"type": kind, "token": token}
    if kind in _ROBOT_TYPES:
        robot = _text(raw, "robot")
        if robot not in robots:
            raise ProtocolError(f"robot: no robot named {robot!r} (robots: {', '.join(robots)})")
        fields["robot"] = robot
    if kind == "drive":
        fields["v_mps"] = _number(raw, "v_mps")
        fields["w_radps"] = _number(raw, "w_radps")
    elif kind == "task":
        fields["ltl"] = _text(raw, "ltl")
    elif kind in ("block", "unblock"):
        region = _text(raw, "region")
        if region not in regions:
            raise ProtocolError(f"region: no region named {region!r}")
        fields["region"] = region
    elif kind == "speed":
        speed = _number(raw, "speed")
        if speed != 0.0 and not SPEEDS[0] <= speed <= SPEEDS[-1]:
            raise ProtocolError(f"speed: expected 0 (as fast as possible) or "
                                f"{SPEEDS[0]:g}..{SPEEDS[-1]:g}, got {speed:g}")  # fmt: skip
        fields["speed"] = speed
    return ClientMessage(**fields)


def _xy(shape: Shape) -> list[list[float]]:
    return [[round(v.x_m, 4), round(v.y_m, 4)] for v in shape.vertices()]


def _regions(ws: Workspace) -> list[dict[str, Any]]:
    return [
        {"name": r.name, "polygon": _xy(r.shape), "labels": sorted(r.labels - {r.name}),
         "blocked": i in ws.blocked, "centre": [r.centre.x_m, r.centre.y_m]}
        for i, r in enumerate(ws.regions)
    ]  # fmt: skip


def world_message(
    model: SimModel, *, duration_s: float, drivable: Sequence[bool], token: bool
) -> dict[str, Any]:
    """The ``world`` message: workspace, regions, obstacles, robots' and people's static data."""
    ws = model.workspace
    b = ws.bounds
    return {
        "type": "world",
        "protocol": PROTOCOL,
        "bounds": [b.xmin_m, b.ymin_m, b.xmax_m, b.ymax_m],
        "regions": _regions(ws),
        "obstacles": [_xy(o) for o in ws.obstacles],
        "robots": [
            {"name": r.name, "footprint_radius_m": r.footprint_radius_m,
             "sensing_radius_m": r.sensing_radius_m, "v_max_mps": r.bounds.v_max_mps,
             "w_max_radps": r.bounds.w_max_radps, "drivable": bool(d)}
            for r, d in zip(model.robots, drivable, strict=True)
        ],
        "people": [{"name": p.name, "radius_m": p.radius_m} for p in model.people],
        "dt_s": model.dt_s,
        "duration_s": duration_s,
        "speeds": list(SPEEDS),
        "token_required": token,
    }


def plan_message(
    robot: str, ltl: str, task: Task, plan: Plan, buchi: frozenset[int], ws: Workspace
) -> dict[str, Any]:
    """The ``plan`` message: planned path (prefix, suffix), targets, traps, task text."""
    names = ws.names
    pos, _ = atom_polarities(parse(ltl))
    path = [*plan.prefix, *plan.suffix[1:]]
    return {
        "type": "plan",
        "robot": robot,
        "ltl": ltl,
        "prefix": [names[i] for i in plan.prefix],
        "suffix": [names[i] for i in plan.suffix],
        "path_xy": [[ws.regions[i].centre.x_m, ws.regions[i].centre.y_m] for i in path],
        "targets": [r.name for r in ws.regions if r.labels & pos],
        "traps": [names[i] for i in sorted(task.trap_regions(buchi))],
        "blocked": [names[i] for i in sorted(ws.blocked)],
    }


def frame_message(
    world: WorldState,
    model: SimModel,
    *,
    modes: Sequence[str],
    cycles: Sequence[int | None],
    events: Sequence[dict[str, Any]],
    status: str,
) -> dict[str, Any]:
    """The ``frame`` message of one tick: robots, people, new events, run status."""
    names = model.workspace.names
    robots = []
    for rm, rs, mode, cyc in zip(model.robots, world.robots, modes, cycles, strict=True):
        robots.append({
            "name": rm.name, "x_m": rs.pose.x_m, "y_m": rs.pose.y_m,
            "theta_rad": rs.pose.theta_rad, "v_mps": rs.command.v_mps,
            "w_radps": rs.command.w_radps, "mode": mode,
            "region": names[rs.region] if rs.region is not None else None,
            "cycles": cyc, "buchi": sorted(rs.buchi),
        })  # fmt: skip
    people = [
        {"name": pm.name, "x_m": ps.position.x_m, "y_m": ps.position.y_m}
        for pm, ps in zip(model.people, world.people, strict=True)
    ]
    return {"type": "frame", "t_s": world.time_s, "step": world.step, "status": status,
            "robots": robots, "people": people, "events": list(events)}  # fmt: skip


def robot_mode(agent: Agent, *, held: bool = False) -> str:
    """``vetoed`` (the guard overrules a pushing human), ``human`` (under takeover),
    ``held`` (a viewer holds it, no input yet) or ``autonomous``."""
    mem = agent.memory
    if isinstance(mem, MicMemory):
        if mem.vetoing:
            return "vetoed"
        if mem.takeover.active:
            return "human"
    return "held" if held else "autonomous"
