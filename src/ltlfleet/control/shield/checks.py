"""The four admissibility rules of the safety shield, for many candidates at once.

:func:`first_violation` checks one command exactly, in plain Python on the
simulator's own step function (the common case: the strategy's command passes);
:func:`violations` takes the rollouts of C candidate commands (see
:func:`ltlfleet.control.shield.rollout.rollouts`) and returns, per candidate, the
first rule its rollout breaks (0 when admissible): 1 static obstacle, 2 workspace
boundary, 3 trap region, 4 at fault against a body. Rule 3 is checked here against
the trap-rule regions of the current Büchi set; :func:`trap_entry` re-checks a chosen
rollout exactly, tracking the region and Büchi set along it (a braking rollout may
cross more than one region).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import Command, UnicycleParams, limit_acceleration, step_unicycle
from ltlfleet.geometry import Box, MovingDisc, Point, Pose
from ltlfleet.geometry.arrays import ShapeSet
from ltlfleet.planning.traps import avoid_regions

if TYPE_CHECKING:
    from ltlfleet.planning import Task
    from ltlfleet.world import Workspace

__all__ = ["RULES", "first_violation", "near_traps", "rollout_rows", "trap_entry", "violations"]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

RULES = ("", "static obstacle", "workspace boundary", "trap region", "would close on a body")
_TOL = 1e-9


def violations(
    pts: FloatArray,
    *,
    static: ShapeSet,
    traps: ShapeSet,
    workspace: Workspace,
    floor_m: float,
    radius_m: float,
    discs: tuple[MovingDisc, ...],
    reach_per_tick_m: float,
) -> IntArray:
    """Per candidate (rows of ``pts``, shape (C, T+1, 4)), the first rule broken or 0.

    Static obstacles and the boundary may be approached up to ``floor_m`` (footprint
    plus margin) and centre on the boundary; a rollout already closer or outside may
    move as long as it does not get worse. A body may be anywhere within
    ``reach_per_tick_m * t`` of its sensed centre at step t; where it could touch the
    robot, the robot's velocity must not close on any such point.
    """
    c, t1 = pts.shape[0], pts.shape[1]
    flat = pts[:, :, 0:2].reshape(-1, 2)
    out = np.zeros(c, dtype=np.int64)
    out[_approaches(static.distances(flat).reshape(c, t1), floor_m)] = 1
    b = workspace.bounds
    x, y = pts[:, :, 0], pts[:, :, 1]
    beyond = np.maximum(
        np.maximum(b.xmin_m - x, x - b.xmax_m), np.maximum(b.ymin_m - y, y - b.ymax_m)
    )
    bad = ((beyond[:, 1:] > 0.0) & (beyond[:, 1:] > beyond[:, :-1] + _TOL)).any(axis=1)
    out[bad & (out == 0)] = 2
    if not traps.empty:
        bad = traps.contains(flat).reshape(c, t1)[:, 1:].any(axis=1)
        out[bad & (out == 0)] = 3
    if discs:
        bad = _at_fault(pts, discs, radius_m, reach_per_tick_m)
        out[bad & (out == 0)] = 4
    return out


def near_traps(xy: FloatArray, traps: ShapeSet, floor_m: float) -> npt.NDArray[np.bool_]:
    """Per rollout (rows of ``xy``, shape (C, T+1, 2)): whether the centre comes nearer
    than ``floor_m`` to a trap region and nearer than it already was (rule 3 with a
    margin, the mixed-initiative controller's d_s while a person drives)."""
    if traps.empty:
        return np.zeros(xy.shape[0], dtype=np.bool_)
    return _approaches(traps.distances(xy.reshape(-1, 2)).reshape(xy.shape[0], xy.shape[1]),
                       floor_m)


def _approaches(d: FloatArray, floor_m: float) -> npt.NDArray[np.bool_]:
    """Per row of distances along a rollout (C, T+1): whether it comes nearer than
    ``floor_m`` at some step and nearer than at the step before."""
    return np.asarray(((d[:, 1:] < floor_m) & (d[:, 1:] < d[:, :-1] - _TOL)).any(axis=1))


def _at_fault(
    pts: FloatArray, discs: tuple[MovingDisc, ...], radius_m: float, reach_per_tick_m: float
) -> npt.NDArray[np.bool_]:
    """Rule 4 for every candidate: could its velocity close on a body touching it?"""
    xy = pts[:, 1:, 0:2]  # (C, T, 2)
    th1 = pts[:, 1:, 2]
    th0 = pts[:, :-1, 2]
    v = pts[:, 1:, 3]
    centres = np.array([(q.x_m, q.y_m) for q in discs])
    radii = np.array([q.radius_m for q in discs]) + radius_m
    reach = reach_per_tick_m * np.arange(1, xy.shape[1] + 1)  # (T,)
    rel = centres[None, None, :, :] - xy[:, :, None, :]  # (C, T, J, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])
    maybe = (dist < radii[None, None, :] + reach[None, :, None]) & (v != 0.0)[:, :, None]
    if not maybe.any():
        return np.zeros(pts.shape[0], dtype=bool)
    sign = np.sign(v)[:, :, None]
    mid = th0 + 0.5 * np.angle(np.exp(1j * (th1 - th0)))
    closing = np.zeros(maybe.shape, dtype=bool)
    for th in (th0, mid, th1):
        ahead = sign * (np.cos(th)[:, :, None] * rel[..., 0] + np.sin(th)[:, :, None] * rel[..., 1])
        closing |= ahead + reach[None, :, None] > 0.0
    out: npt.NDArray[np.bool_] = (maybe & closing).any(axis=(1, 2))
    return out


def trap_entry(
    task: Task,
    workspace: Workspace,
    region: int | None,
    buchi: frozenset[int],
    xy: FloatArray | list[tuple[float, float]],
) -> str | None:
    """The region of the trap rule that the rollout ``xy`` (rows after the first) enters.

    Tracks region and Büchi set along the rollout as the agent would, applying
    :func:`ltlfleet.planning.avoid_regions` at every region change; None if none.
    """
    for px, py in xy:
        here = workspace.region_index_at(Point(float(px), float(py)))
        if here is None or here == region:
            continue
        if here in workspace.blocked:
            return f"blocked region {workspace.regions[here].name}"
        if here in avoid_regions(task, buchi, region):
            return f"trap region {workspace.regions[here].name}"
        buchi = task.advance(buchi, here)
        region = here
    return None


Row = tuple[float, float, float, float]  # x, y, theta, v


def rollout_rows(pose: Pose, cmd: Command, bounds: UnicycleParams, dt_s: float) -> list[Row]:
    """One command's rollout, exactly as the simulator and the shield would drive it.

    Rows (x, y, theta, v): now, after one tick of ``cmd``, then the braking steps
    (:func:`~ltlfleet.dynamics.limit_acceleration` toward 0, w = 0) until stopped.
    """
    rows: list[Row] = [(pose.x_m, pose.y_m, pose.theta_rad, cmd.v_mps)]
    p = step_unicycle(pose, cmd, dt_s=dt_s, params=bounds)
    rows.append((p.x_m, p.y_m, p.theta_rad, cmd.v_mps))
    u = cmd
    if bounds.a_max_mps2 is not None:
        while u.v_mps != 0.0 and len(rows) < 1000:
            u = limit_acceleration(u, Command(), bounds, dt_s)
            p = step_unicycle(p, u, dt_s=dt_s, params=bounds)
            rows.append((p.x_m, p.y_m, p.theta_rad, u.v_mps))
    return rows


def first_violation(
    rows: list[Row],
    *,
    static: ShapeSet,
    task: Task,
    workspace: Workspace,
    region: int | None,
    buchi: frozenset[int],
    floor_m: float,
    radius_m: float,
    discs: tuple[MovingDisc, ...],
    reach_per_tick_m: float,
) -> str | None:
    """Why the rollout ``rows`` is not admissible (the rules of :func:`violations`, the
    trap rule tracked exactly along the rollout), or None."""
    if not static.empty:
        d = static.distances(np.array([r[0:2] for r in rows]))
        for t in range(1, len(rows)):
            if d[t] < floor_m and d[t] < d[t - 1] - _TOL:
                return RULES[1]
    b = workspace.bounds
    before = _beyond(b, rows[0])
    for r in rows[1:]:
        now = _beyond(b, r)
        if now > 0.0 and now > before + _TOL:
            return RULES[2]
        before = now
    why = trap_entry(task, workspace, region, buchi, [(r[0], r[1]) for r in rows[1:]])
    if why is not None:
        return why
    for t in range(1, len(rows)):
        if _closes(rows[t - 1], rows[t], t * reach_per_tick_m, discs, radius_m):
            return RULES[4]
    return None


def _beyond(b: Box, r: Row) -> float:
    return max(b.xmin_m - r[0], r[0] - b.xmax_m, b.ymin_m - r[1], r[1] - b.ymax_m)


def _closes(
    prev: Row, row: Row, reach_m: float, discs: tuple[MovingDisc, ...], radius_m: float
) -> bool:
    """Rule 4 at one rollout point (plain Python; see :func:`violations`)."""
    v = row[3]
    if v == 0.0:
        return False
    th0, th1 = prev[2], row[2]
    mid = th0 + 0.5 * math.remainder(th1 - th0, 2 * math.pi)
    sign = 1.0 if v > 0 else -1.0
    for d in discs:
        rx, ry = d.x_m - row[0], d.y_m - row[1]
        if math.hypot(rx, ry) >= d.radius_m + radius_m + reach_m:
            continue
        for th in (th0, mid, th1):
            if sign * (math.cos(th) * rx + math.sin(th) * ry) + reach_m > 0.0:
                return True
    return False
