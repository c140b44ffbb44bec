"""The four admissibility rules of the safety shield, for many candidates at once.

:func:`violations` takes the rollouts of C candidate commands (see
:func:`ltlfleet.control.shield_rollout.rollouts`) and returns, per candidate, the
first rule its rollout breaks (0 when admissible): 1 static obstacle, 2 workspace
boundary, 3 trap region, 4 at fault against a body. Rule 3 is checked here against
the trap-rule regions of the current Büchi set; :func:`trap_entry` re-checks a chosen
rollout exactly, tracking the region and Büchi set along it (a braking rollout may
cross more than one region).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from ltlfleet.geometry import MovingDisc, Point
from ltlfleet.geometry.arrays import ShapeSet
from ltlfleet.planning.traps import avoid_regions

if TYPE_CHECKING:
    from ltlfleet.planning import Task
    from ltlfleet.world import Workspace

__all__ = ["RULES", "trap_entry", "violations"]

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
    d = static.distances(flat).reshape(c, t1)
    bad = ((d[:, 1:] < floor_m) & (d[:, 1:] < d[:, :-1] - _TOL)).any(axis=1)
    out[bad] = 1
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
    task: Task, workspace: Workspace, region: int | None, buchi: frozenset[int], xy: FloatArray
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
