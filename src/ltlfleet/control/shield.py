"""The safety shield: the last step before a robot's command is applied.

Every tick, under every strategy and under the mixed-initiative controller, the agent
hands the command its strategy decided to :func:`shield`, which returns the command
actually applied. docs/shield.md states the guarantee and its assumptions; in short:

*Hard* (the guarantee). A command is **admissible** when its *rollout* -- one tick of
the command, then braking at ``a_max_mps2`` with w = 0 until the speed is 0 (just the
one tick without an acceleration bound) -- at every point

1. keeps the footprint ``obstacle_margin_m`` off every static obstacle (obstacle
   shapes and blocked regions), or does not get closer to them than it already is;
2. keeps the centre inside the workspace bounds, or does not get further out;
3. enters no region of :func:`ltlfleet.planning.avoid_regions` for the Büchi set and
   region tracked along the rollout (the one trap rule of shield, MPC and MIC);
4. is never *at fault* against a sensed robot or person that might be touching it
   then: body j may be anywhere within ``others_speed_max_mps * t`` of where it was
   sensed; wherever it is, the robot's own velocity must not close on it (for the
   headings at the start, middle and end of the step).

The shield applies the strategy's command if it is admissible, else the admissible
candidate closest to it, else the braking step. The braking step's rollout is the tail
of the last applied command's rollout, so it stays admissible (induction; the base is
a robot at rest): stopping is always there as the fallback.

*Active* (evasion). When a sensed body that moves (faster than
``min_threat_speed_mps``) toward the robot would come within ``evade_margin_m`` of it
within ``evade_horizon_s`` -- both extrapolated at constant velocity, the robot under
the strategy's command -- the shield ranks a lattice of constant (v, w) arcs by the
predicted gap (up to the margin), then by closeness to the strategy's command, and
applies the best admissible one: the robot gets out of the way when there is room.

Everything is pure: :class:`ShieldMap` is fixed per robot, :class:`ShieldInput` is
this tick's state, and the result says what was done and why (the agent turns
interventions into ``shield`` events).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
import numpy.typing as npt

from ltlfleet.control.shield_rollout import arcs, rollout_points
from ltlfleet.dynamics import Command, UnicycleParams, limit_acceleration, saturate
from ltlfleet.geometry import MovingDisc, Point, Pose, Shape
from ltlfleet.geometry.arrays import ShapeSet, shape_set
from ltlfleet.planning.traps import avoid_regions

if TYPE_CHECKING:
    from ltlfleet.planning import Task
    from ltlfleet.world import Workspace
    from ltlfleet.world.config import ShieldParams

__all__ = [
    "ShieldAction",
    "ShieldInput",
    "ShieldMap",
    "ShieldResult",
    "brake_command",
    "required_sensing_radius_m",
    "shield",
    "shield_map",
]

FloatArray = npt.NDArray[np.float64]
ShieldAction = Literal["pass", "limit", "evade", "stop"]

_TOL = 1e-9


@dataclass(frozen=True, slots=True, eq=False)
class ShieldMap:
    """What a robot's shield knows for the whole run; build it with :func:`shield_map`."""

    task: Task
    workspace: Workspace
    static: ShapeSet
    bounds: UnicycleParams
    radius_m: float
    dt_s: float
    params: ShieldParams
    _avoid: dict[tuple[frozenset[int], int | None], ShapeSet] = field(
        default_factory=dict, repr=False
    )

    def avoid_shapes(self, buchi: frozenset[int], region: int | None) -> ShapeSet:
        """The regions of the trap rule as a :class:`ShapeSet` (cached)."""
        key = (buchi, region)
        hit = self._avoid.get(key)
        if hit is None:
            if len(self._avoid) > 256:
                self._avoid.clear()
            regions = self.workspace.regions
            idx = sorted(avoid_regions(self.task, buchi, region))
            hit = self._avoid[key] = shape_set(regions[i].shape for i in idx)
        return hit


def shield_map(
    task: Task,
    workspace: Workspace,
    bounds: UnicycleParams,
    radius_m: float,
    dt_s: float,
    params: ShieldParams,
) -> ShieldMap:
    """A robot's shield data: static obstacles (shapes and blocked regions) as arrays."""
    shapes: list[Shape] = list(workspace.obstacles)
    shapes += [workspace.regions[i].shape for i in sorted(workspace.blocked)]
    return ShieldMap(task, workspace, shape_set(shapes), bounds, radius_m, dt_s, params)


@dataclass(frozen=True, slots=True)
class ShieldInput:
    """This tick: pose, the command applied last tick, tracked region and Büchi set, and
    the sensed robots and people (centre, radius, velocity)."""

    pose: Pose
    last: Command
    region: int | None
    buchi: frozenset[int]
    discs: tuple[MovingDisc, ...] = ()


@dataclass(frozen=True, slots=True)
class ShieldResult:
    """The command to apply; ``action`` is ``pass`` when it is the strategy's own."""

    command: Command
    action: ShieldAction
    reason: str = ""


def brake_command(m: ShieldMap, last: Command) -> Command:
    """The braking step: speed toward 0 as fast as ``a_max_mps2`` allows, w = 0."""
    return limit_acceleration(last, Command(), m.bounds, m.dt_s)


def required_sensing_radius_m(
    m: ShieldMap, other_radius_m: float, *, v_max_mps: float | None = None
) -> float:
    """The sensing radius the guarantee needs against bodies of ``other_radius_m``.

    A body first sensed at the rim must not be able to touch the robot before its
    rollout has stopped: both radii, the distance the robot and the body cover in one
    tick plus the braking time, and the braking distance.
    """
    v = m.bounds.v_max_mps if v_max_mps is None else v_max_mps
    a = m.bounds.a_max_mps2
    t_brake = 0.0 if a is None else v / a
    d_brake = 0.0 if a is None else v * v / (2.0 * a)
    s = m.params.others_speed_max_mps
    return m.radius_m + other_radius_m + (v + s) * m.dt_s + s * t_brake + d_brake


def shield(m: ShieldMap, x: ShieldInput, proposed: Command) -> ShieldResult:
    """The command to apply instead of ``proposed`` (see the module docstring)."""
    prop = limit_acceleration(x.last, saturate(proposed, m.bounds), m.bounds, m.dt_s)
    threat = m.params.evade and _threatened(m, x, prop)
    why = _inadmissible(m, x, prop)
    if why is None and not threat:
        return ShieldResult(prop, "pass")
    for cand in _ranked(m, x, prop, evade=threat):
        if cand == prop and why is None:
            return ShieldResult(prop, "pass")
        if _inadmissible(m, x, cand) is None:
            if threat:
                return ShieldResult(cand, "evade", "a body closes in")
            return ShieldResult(cand, "limit", why or "")
    return ShieldResult(brake_command(m, x.last), "stop", why or "no admissible command")


def _speed_targets(m: ShieldMap, prop: Command) -> list[float]:
    vm = m.bounds.v_max_mps
    return sorted({-vm, -vm / 2, 0.0, vm / 2, vm, prop.v_mps})


def _turn_rates(m: ShieldMap, prop: Command) -> list[float]:
    wm = m.bounds.w_max_radps
    return sorted({-wm, -wm / 2, 0.0, wm / 2, wm, prop.w_radps})


def _ranked(m: ShieldMap, x: ShieldInput, prop: Command, *, evade: bool) -> list[Command]:
    """Candidate commands, best first: by predicted gap when evading, then closeness."""
    targets = np.array(
        [(v, w) for v in _speed_targets(m, prop) for w in _turn_rates(m, prop)], dtype=np.float64
    )
    first = np.array(
        [limit_acceleration(x.last, Command(float(v), float(w)), m.bounds, m.dt_s).v_mps
         for v, w in targets]
    )  # fmt: skip
    vm, wm = m.bounds.v_max_mps, m.bounds.w_max_radps
    close = np.abs(targets[:, 0] - prop.v_mps) / vm + np.abs(targets[:, 1] - prop.w_radps) / wm
    if evade:
        gap = np.minimum(_predicted_gaps(m, x, targets), m.params.evade_margin_m)
        order = np.lexsort((close, -gap))
    else:
        order = np.argsort(close, kind="stable")
    out: list[Command] = []
    seen: set[tuple[float, float]] = set()
    for k in order:
        key = (float(first[k]), float(targets[k, 1]))
        if key not in seen:
            seen.add(key)
            out.append(Command(*key))
    return out


def _moving(m: ShieldMap, x: ShieldInput) -> list[MovingDisc]:
    """Sensed bodies that move toward the robot fast enough to be evaded."""
    p = x.pose
    floor = m.params.min_threat_speed_mps
    return [
        d for d in x.discs
        if math.hypot(d.vx_mps, d.vy_mps) >= floor
        and d.vx_mps * (p.x_m - d.x_m) + d.vy_mps * (p.y_m - d.y_m) > 0.0
    ]  # fmt: skip


def _threatened(m: ShieldMap, x: ShieldInput, prop: Command) -> bool:
    """Whether a body closing in comes within the evasion margin under ``prop``."""
    movers = _moving(m, x)
    if not movers:
        return False
    gaps = _predicted_gaps(m, x, np.array([[prop.v_mps, prop.w_radps]]), movers)
    return bool(gaps[0] < m.params.evade_margin_m)


def _predicted_gaps(
    m: ShieldMap, x: ShieldInput, targets: FloatArray, discs: list[MovingDisc] | None = None
) -> FloatArray:
    """Smallest predicted footprint gap to the sensed bodies along each candidate arc.

    Bodies move at their sensed velocity; an arc stops where it would leave the
    workspace, touch a static obstacle or enter a region of the trap rule.
    """
    found = list(x.discs) if discs is None else discs
    p = m.params
    steps = max(1, math.ceil(p.evade_horizon_s / p.evade_step_s))
    xy = arcs(x.pose, x.last.v_mps, targets, m.bounds, p.evade_step_s, steps)  # (C, K+1, 2)
    c, k1 = xy.shape[0], xy.shape[1]
    flat = xy.reshape(-1, 2)
    bad = m.static.distances(flat) < m.radius_m + p.obstacle_margin_m
    bad |= m.avoid_shapes(x.buchi, x.region).contains(flat)
    wb = m.workspace.bounds
    bad |= (flat[:, 0] < wb.xmin_m) | (flat[:, 0] > wb.xmax_m)
    bad |= (flat[:, 1] < wb.ymin_m) | (flat[:, 1] > wb.ymax_m)
    bad = bad.reshape(c, k1)
    bad[:, 0] = False
    # an arc that would violate a hard rule stops at its last good point
    first_bad = np.where(bad.any(axis=1), bad.argmax(axis=1), k1)
    idx = np.minimum(np.arange(k1)[None, :], first_bad[:, None] - 1)
    xy = np.take_along_axis(xy, idx[:, :, None], axis=1)
    if not found:
        return np.full(c, np.inf)
    times = np.arange(k1) * p.evade_step_s
    centres = np.array([(d.x_m, d.y_m) for d in found])
    vel = np.array([(d.vx_mps, d.vy_mps) for d in found])
    radii = np.array([d.radius_m for d in found]) + m.radius_m
    body = centres[None, :, :] + times[:, None, None] * vel[None, :, :]  # (K+1, J, 2)
    diff = xy[:, :, None, :] - body[None, :, :, :]
    gap = np.hypot(diff[..., 0], diff[..., 1]) - radii[None, None, :]
    out: FloatArray = gap.min(axis=(1, 2))
    return out


def _inadmissible(m: ShieldMap, x: ShieldInput, cmd: Command) -> str | None:
    """Why ``cmd`` is not admissible (the four rules of the module docstring), or None."""
    pts = rollout_points(x.pose, cmd, m.bounds, m.dt_s)  # rows: x, y, theta, v; row 0 = now
    xy = pts[:, 0:2]
    d = m.static.distances(xy)
    floor = m.radius_m + m.params.obstacle_margin_m
    for t in range(1, pts.shape[0]):
        if d[t] < floor and d[t] < d[t - 1] - _TOL:
            return "static obstacle"
    wb = m.workspace.bounds
    out = np.maximum.reduce(
        [wb.xmin_m - xy[:, 0], xy[:, 0] - wb.xmax_m, wb.ymin_m - xy[:, 1], xy[:, 1] - wb.ymax_m]
    )
    if np.any((out[1:] > 0.0) & (out[1:] > out[:-1] + _TOL)):
        return "workspace boundary"
    why = _trap_entry(m, x, xy)
    if why is not None:
        return why
    return _at_fault(m, x, pts)


def _trap_entry(m: ShieldMap, x: ShieldInput, xy: FloatArray) -> str | None:
    """Whether the rollout enters a region of the trap rule, tracking the Büchi set."""
    ws, task = m.workspace, m.task
    region, buchi = x.region, x.buchi
    for px, py in xy[1:]:
        here = ws.region_index_at(Point(float(px), float(py)))
        if here is None or here == region:
            continue
        if here in ws.blocked:
            return f"blocked region {ws.regions[here].name}"
        if here in avoid_regions(task, buchi, region):
            return f"trap region {ws.regions[here].name}"
        buchi = task.advance(buchi, here)
        region = here
    return None


def _at_fault(m: ShieldMap, x: ShieldInput, pts: FloatArray) -> str | None:
    """Whether the rollout could close on a body that might be touching it (rule 4)."""
    if not x.discs:
        return None
    moving = np.abs(pts[1:, 3]) > 0.0
    if not moving.any():
        return None
    t = np.arange(1, pts.shape[0])[moving]
    xy = pts[1:, 0:2][moving]
    th1 = pts[1:, 2][moving]
    th0 = pts[:-1, 2][moving]
    sign = np.sign(pts[1:, 3][moving])
    centres = np.array([(d.x_m, d.y_m) for d in x.discs])
    radii = np.array([d.radius_m for d in x.discs]) + m.radius_m
    reach = m.params.others_speed_max_mps * m.dt_s * t  # (T,)
    rel = centres[None, :, :] - xy[:, None, :]  # (T, J, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])
    maybe = dist < radii[None, :] + reach[:, None]
    if not maybe.any():
        return None
    mid = th0 + 0.5 * np.angle(np.exp(1j * (th1 - th0)))
    for th in (th0, mid, th1):
        ahead = sign[:, None] * (
            np.cos(th)[:, None] * rel[..., 0] + np.sin(th)[:, None] * rel[..., 1]
        )
        if np.any(maybe & (ahead + reach[:, None] > 0.0)):
            j = int(np.nonzero((maybe & (ahead + reach[:, None] > 0.0)).any(axis=0))[0][0])
            return f"would close on a body at {dist.min():.2f} m (disc {j})"
    return None
