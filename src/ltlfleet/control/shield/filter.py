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
   region tracked along the rollout (the one trap rule of shield, MPC and MIC); while a
   person drives, keeps the centre ``trap_floor_m`` (the MIC's d_s) off those regions
   too, or does not get closer, except while evading a body;
4. is never *at fault* against a sensed robot or person that might be touching it
   then: body j may be anywhere within ``others_speed_max_mps * t`` of where it was
   sensed; wherever it is, the robot's own velocity must not close on it (for the
   headings at the start, middle and end of the step).

The shield applies the strategy's command if it is admissible, else the admissible
candidate closest to it, else the braking step. The braking step's rollout is the tail
of the last applied command's rollout, so it stays admissible (induction; the base is
a robot at rest): stopping is always there as the fallback.

*Active* (evasion). When a sensed body that moves (faster than
``min_threat_speed_mps``) toward the robot would touch it within ``evade_horizon_s``
-- both extrapolated at constant velocity, the robot under the strategy's command --
the shield ranks a lattice of constant (v, w) arcs by the predicted gap (up to
``evade_margin_m``), then by closeness to the strategy's command and to the last one,
and applies the best admissible one, until the strategy's command keeps the margin:
the robot gets out of the way when there is room.

Everything is pure: :class:`ShieldMap` is fixed per robot, :class:`ShieldInput` is
this tick's state, and the result says what was done and why (the agent turns
interventions into ``shield`` events).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Literal

import numpy as np
import numpy.typing as npt

from ltlfleet.control.shield.checks import (
    RULES,
    first_violation,
    near_traps,
    rollout_rows,
    violations,
)
from ltlfleet.control.shield.rollout import arcs, rollouts
from ltlfleet.dynamics import (
    Command,
    UnicycleParams,
    limit_acceleration,
    saturate,
    speed_window,
)
from ltlfleet.geometry import MovingDisc, Pose, Shape
from ltlfleet.geometry.arrays import ShapeSet, shape_set
from ltlfleet.planning.traps import avoid_regions

if TYPE_CHECKING:
    from ltlfleet.planning import Task
    from ltlfleet.world import Workspace
    from ltlfleet.world.config import ShieldParams

_HOLDING_MPS = 0.02  # a strategy's speed below this: it holds the robot still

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
    the sensed robots and people (centre, radius, velocity; ``robots`` says which)."""

    pose: Pose
    last: Command
    region: int | None
    buchi: frozenset[int]
    discs: tuple[MovingDisc, ...] = ()
    robots: frozenset[int] = frozenset()  # indices into discs of the bodies that are robots
    evading: bool = False  # the shield evaded last tick (the evasion carries on, hysteresis)
    trap_floor_m: float = 0.0  # keep the centre this far off trap regions (MIC's d_s),
    # except while evading a body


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
    bounds: UnicycleParams,
    params: ShieldParams,
    *,
    radius_m: float,
    other_radius_m: float,
    dt_s: float,
) -> float:
    """The sensing radius the guarantee needs against bodies of ``other_radius_m``.

    A body first sensed at the rim must not be able to touch the robot before its
    rollout has stopped: both radii, the distance the robot and the body cover in one
    tick, what the body covers while the robot brakes, and the braking distance.

    >>> from ltlfleet.world.config import ShieldParams
    >>> p = ShieldParams(others_speed_max_mps=0.6)
    >>> round(required_sensing_radius_m(UnicycleParams(0.4), p, radius_m=0.15,
    ...                                 other_radius_m=0.25, dt_s=0.1), 3)
    0.5
    """
    v = bounds.v_max_mps
    a = bounds.a_max_mps2
    t_brake = 0.0 if a is None else v / a
    d_brake = 0.0 if a is None else v * v / (2.0 * a)
    s = params.others_speed_max_mps
    return radius_m + other_radius_m + (v + s) * dt_s + s * t_brake + d_brake


def shield(m: ShieldMap, x: ShieldInput, proposed: Command) -> ShieldResult:
    """The command to apply instead of ``proposed`` (see the module docstring)."""
    prop = limit_acceleration(x.last, saturate(proposed, m.bounds), m.bounds, m.dt_s)
    why = _why_not(m, x, prop)
    movers = _movers(m, x, holding=abs(prop.v_mps) < _HOLDING_MPS)
    threat = False
    if movers:
        gap = _predicted_gaps(m, x, np.array([[prop.v_mps, prop.w_radps]]), movers)
        # starts when the strategy's command, held, is predicted to end in a contact;
        # once under way, ends when it keeps the margin
        threat = bool(gap[0] < (m.params.evade_margin_m if x.evading else 0.0))
    if why is None and not threat:
        return ShieldResult(prop, "pass")
    if threat:  # out of a body's way the trap margin may be used (never a trap region)
        x = replace(x, trap_floor_m=0.0)
    cands, order = _ranked(m, x, prop, evade=threat)
    rules = _violations(m, x, cands)
    for k in order:
        if rules[k]:
            continue
        cmd = Command(float(cands[k, 0]), float(cands[k, 1]))
        if cmd == prop and why is None:
            return ShieldResult(prop, "pass")
        if _why_not(m, x, cmd) is not None:  # the exact check has the last word
            continue
        if threat:
            return ShieldResult(cmd, "evade", "a body closes in")
        return ShieldResult(cmd, "limit", why or "")
    return ShieldResult(brake_command(m, x.last), "stop", why or "no admissible command")


def _why_not(m: ShieldMap, x: ShieldInput, cmd: Command) -> str | None:
    """Why ``cmd`` is not admissible (exact, on the simulator's step), or None."""
    rows = rollout_rows(x.pose, cmd, m.bounds, m.dt_s)
    if x.trap_floor_m > 0.0 and near_traps(
        np.array([r[0:2] for r in rows])[None], m.avoid_shapes(x.buchi, x.region),
        x.trap_floor_m,
    )[0]:
        return RULES[3]
    return first_violation(
        rows,
        static=m.static,
        task=m.task,
        workspace=m.workspace,
        region=x.region,
        buchi=x.buchi,
        floor_m=m.radius_m + m.params.obstacle_margin_m,
        radius_m=m.radius_m,
        discs=x.discs,
        reach_per_tick_m=m.params.others_speed_max_mps * m.dt_s,
    )


def _violations(m: ShieldMap, x: ShieldInput, first: FloatArray) -> npt.NDArray[np.int64]:
    pts = rollouts(x.pose, first, m.bounds, m.dt_s)
    traps = m.avoid_shapes(x.buchi, x.region)
    out = violations(
        pts,
        static=m.static,
        traps=traps,
        workspace=m.workspace,
        floor_m=m.radius_m + m.params.obstacle_margin_m,
        radius_m=m.radius_m,
        discs=x.discs,
        reach_per_tick_m=m.params.others_speed_max_mps * m.dt_s,
    )
    if x.trap_floor_m > 0.0:
        out[near_traps(pts[:, :, 0:2], traps, x.trap_floor_m) & (out == 0)] = 3
    return out


def _ranked(
    m: ShieldMap, x: ShieldInput, prop: Command, *, evade: bool
) -> tuple[FloatArray, npt.NDArray[np.intp]]:
    """Candidate first-tick commands (C, 2) and their order, best first.

    A lattice of speed targets and turn rates (plus the strategy's own), each speed
    moved into what the acceleration bound allows this tick; ranked by predicted gap
    up to the evasion margin when evading, then by closeness to the strategy's command.
    """
    vm, wm = m.bounds.v_max_mps, m.bounds.w_max_radps
    speeds = sorted({-vm, -vm / 2, 0.0, vm / 2, vm, prop.v_mps})
    turns = sorted({-wm, -wm / 2, 0.0, wm / 2, wm, prop.w_radps})
    targets = np.array([(v, w) for v in speeds for w in turns], dtype=np.float64)
    lo, hi = speed_window(x.last.v_mps, m.bounds, m.dt_s)
    first = targets.copy()
    first[:, 0] = np.clip(targets[:, 0], lo, hi)
    close = np.abs(targets[:, 0] - prop.v_mps) / vm + np.abs(targets[:, 1] - prop.w_radps) / wm
    if evade:
        # gaps in 1 cm bins, ties to the command closest to the strategy's and to the last
        # one applied (an evasion under way carries on instead of chattering)
        gap = np.minimum(_predicted_gaps(m, x, targets, list(x.discs)), m.params.evade_margin_m)
        keep = (
            np.abs(targets[:, 0] - x.last.v_mps) / vm + np.abs(targets[:, 1] - x.last.w_radps) / wm
        )
        return first, np.lexsort((close + keep, -np.floor(gap / 0.01)))
    return first, np.argsort(close, kind="stable")


def _movers(m: ShieldMap, x: ShieldInput, *, holding: bool) -> list[MovingDisc]:
    """Sensed bodies that move toward the robot fast enough to be evaded.

    Robots only while the strategy holds this robot still (and ``evade_robots``): a
    robot closing in runs the same shield and stops before it could be at fault, and
    two moving robots that both evade back away from each other in turn.
    """
    p = x.pose
    floor = m.params.min_threat_speed_mps
    if not m.params.evade:
        return []
    skip = x.robots if not (m.params.evade_robots and holding) else frozenset()
    return [
        d for k, d in enumerate(x.discs)
        if k not in skip and math.hypot(d.vx_mps, d.vy_mps) >= floor
        and d.vx_mps * (p.x_m - d.x_m) + d.vy_mps * (p.y_m - d.y_m) > 0.0
    ]  # fmt: skip


def _predicted_gaps(
    m: ShieldMap, x: ShieldInput, targets: FloatArray, discs: list[MovingDisc]
) -> FloatArray:
    """Smallest predicted footprint gap to ``discs`` along each candidate arc.

    Bodies move at their sensed velocity; an arc stops where it would leave the
    workspace, touch a static obstacle or enter a region of the trap rule.
    """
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
    # an arc that would break a hard rule stops at its last good point
    first_bad = np.where(bad.any(axis=1), bad.argmax(axis=1), k1)
    idx = np.minimum(np.arange(k1)[None, :], first_bad[:, None] - 1)
    xy = np.take_along_axis(xy, idx[:, :, None], axis=1)
    if not discs:
        return np.full(c, np.inf)
    times = np.arange(k1) * p.evade_step_s
    centres = np.array([(d.x_m, d.y_m) for d in discs])
    vel = np.array([(d.vx_mps, d.vy_mps) for d in discs])
    radii = np.array([d.radius_m for d in discs]) + m.radius_m
    body = centres[None, :, :] + times[:, None, None] * vel[None, :, :]  # (K+1, J, 2)
    diff = xy[:, :, None, :] - body[None, :, :, :]
    gap = np.hypot(diff[..., 0], diff[..., 1]) - radii[None, None, :]
    out: FloatArray = gap.min(axis=(1, 2))
    return out
