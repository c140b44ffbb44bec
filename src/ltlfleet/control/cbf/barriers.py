"""Discrete-time control barrier functions of a unicycle, as affine rows in (v, w).

The constrained point is the *look-ahead point* q = p + l (cos th, sin th), ``l`` ahead
of the axle. Its velocity is affine in the input u = (v, w):

    q' = J(th) u,   J(th) = [[cos th, -l sin th], [sin th, l cos th]]

so over one tick q moves by ``dt J(th) u`` (first order: the exact arc differs by
O(dt^2 w (v + l w))). Every barrier is a distance from q minus a radius,

    h(x) = dist(q, set) - R   (R includes the footprints, a margin and ``l``),

so h >= 0 keeps the footprint that far off the set: the centre is within ``l`` of q.
The discrete-time CBF condition h(x_{k+1}) >= (1 - gamma) h(x_k) (Agrawal and Sreenath
2017) is kept where h >= 0; inside the margin (h < 0, e.g. after someone else's command
put the robot there) it is relaxed to h(x_{k+1}) >= h(x_k) -- no deeper -- because the
rate gamma |h| of recovery is often beyond a slow-turning robot. Both read
h(x_{k+1}) >= h(x_k) - gamma max(h(x_k), 0), linearised at x_k:

    dt grad_h . (J u - v_set) >= -gamma max(h, 0),

with v_set the set's sensed velocity (a person or robot is predicted to move on at it;
static obstacles and the bounds have none). A distance to a convex set is convex, so
the linearisation is a lower bound: a u that satisfies the row keeps the condition
exactly for the Euler step of q (boxes, discs, the half-planes of the bounds; a
non-convex polygon obstacle is only approximated).

Everything here is pure numpy; :mod:`ltlfleet.control.cbf.qp` solves the QP.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import UnicycleParams
from ltlfleet.geometry import Box, MovingDisc, Pose, Shape
from ltlfleet.geometry.arrays import ShapeSet, shape_set
from ltlfleet.world import Workspace
from ltlfleet.world.config import CbfParams

__all__ = ["Barriers", "CbfMap", "barriers", "cbf_map", "lookahead_point", "n_rows"]

FloatArray = npt.NDArray[np.float64]
_Row = tuple[FloatArray, float, float, str]


@dataclass(frozen=True, slots=True, eq=False)
class CbfMap:
    """What a robot's CBF filter knows for the whole run; build it with :func:`cbf_map`."""

    boxes: FloatArray  # (K, 4) static obstacle boxes (obstacle shapes, blocked regions)
    polygons: tuple[ShapeSet, ...]  # one set per non-box obstacle shape
    arena: Box
    bounds: UnicycleParams
    radius_m: float
    dt_s: float
    params: CbfParams


def cbf_map(
    workspace: Workspace, bounds: UnicycleParams, radius_m: float, dt_s: float, params: CbfParams
) -> CbfMap:
    """A robot's CBF data: the static obstacles (as the shield takes them) and its limits."""
    shapes: list[Shape] = list(workspace.obstacles)
    shapes += [workspace.regions[i].shape for i in sorted(workspace.blocked)]
    boxes = shape_set(s for s in shapes if isinstance(s, Box)).boxes
    polys = tuple(shape_set([s]) for s in shapes if not isinstance(s, Box))
    return CbfMap(boxes, polys, workspace.bounds, bounds, radius_m, dt_s, params)


def n_rows(params: CbfParams) -> int:
    """The number of barrier rows of every tick's problem (slots; unused ones are free)."""
    return params.max_bodies + params.max_obstacles + 4


@dataclass(frozen=True, slots=True)
class Barriers:
    """Rows ``a @ u >= b`` on u = (v, w), the barrier values ``h`` now, and what each is.

    Always :func:`n_rows` rows; an unused slot has ``a = 0``, ``b = -inf`` and label "".
    """

    a: FloatArray
    b: FloatArray
    h: FloatArray
    labels: tuple[str, ...]


def lookahead_point(pose: Pose, lookahead_m: float) -> tuple[float, float]:
    """q = p + l (cos th, sin th).

    >>> lookahead_point(Pose(1.0, 2.0, 0.0), 0.1)
    (1.1, 2.0)
    """
    return (
        pose.x_m + lookahead_m * math.cos(pose.theta_rad),
        pose.y_m + lookahead_m * math.sin(pose.theta_rad),
    )


def barriers(
    m: CbfMap,
    pose: Pose,
    robots: Sequence[MovingDisc] = (),
    people: Sequence[MovingDisc] = (),
) -> Barriers:
    """This tick's rows: the nearest sensed bodies, the nearest static obstacles in range
    and the four sides of the workspace bounds (each group as ``params`` switches it)."""
    p = m.params
    q = np.array(lookahead_point(pose, p.lookahead_m))
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    jac = np.array([[c, -p.lookahead_m * s], [s, p.lookahead_m * c]])
    back = np.array([-c, -s])  # pushed straight back where a gradient is undefined
    bodies = [(d, p.robot_margin_m, "robot") for d in robots] if p.robots else []
    bodies += [(d, p.person_margin_m, "person") for d in people] if p.people else []
    body_rows: list[_Row] = []  # (grad, h, the set's speed along grad, label)
    for d, margin, kind in bodies:
        rel = q - (d.x_m, d.y_m)
        dist = float(np.hypot(*rel))
        grad = rel / dist if dist > 1e-9 else back
        h = dist - (m.radius_m + d.radius_m + margin + p.lookahead_m)
        body_rows.append((grad, h, float(grad @ (d.vx_mps, d.vy_mps)), kind))
    body_rows.sort(key=lambda r: r[1])  # the nearest bodies get the slots
    slotted = list(enumerate(body_rows[: p.max_bodies]))
    slotted += list(enumerate(_static_rows(m, q, back), start=p.max_bodies))
    a = np.zeros((n_rows(p), 2))
    b = np.full(n_rows(p), -np.inf)
    h_now = np.full(n_rows(p), np.inf)
    labels = [""] * n_rows(p)
    for k, (grad, h, speed, label) in slotted:
        a[k] = m.dt_s * (grad @ jac)
        b[k] = -p.gamma * max(h, 0.0) + m.dt_s * speed  # inside the margin: no deeper
        h_now[k] = h
        labels[k] = label
    return Barriers(a, b, h_now, tuple(labels))


def _static_rows(m: CbfMap, q: FloatArray, back: FloatArray) -> list[_Row]:
    """Rows of the nearest static obstacles within range, then of the four bounds."""
    p = m.params
    floor = m.radius_m + p.obstacle_margin_m + p.lookahead_m
    out: list[_Row] = []
    if p.obstacles:
        near = _nearest_points(m, q)
        rel = q[None, :] - near
        dist = np.hypot(rel[:, 0], rel[:, 1])
        order = np.argsort(dist, kind="stable")
        for k in order[: p.max_obstacles]:
            if dist[k] > p.obstacle_range_m:
                break
            grad = rel[k] / dist[k] if dist[k] > 1e-9 else back
            out.append((grad, float(dist[k]) - floor, 0.0, "obstacle"))
    if p.boundary:
        box, edge = m.arena, p.boundary_margin_m + p.lookahead_m
        sides = (
            ((1.0, 0.0), q[0] - box.xmin_m), ((-1.0, 0.0), box.xmax_m - q[0]),
            ((0.0, 1.0), q[1] - box.ymin_m), ((0.0, -1.0), box.ymax_m - q[1]),
        )  # fmt: skip
        out += [(np.array(g), float(d) - edge, 0.0, "boundary") for g, d in sides]
    return out


def _nearest_points(m: CbfMap, q: FloatArray) -> FloatArray:
    """The nearest point of every static obstacle to q, shape (K, 2) (q itself inside)."""
    parts = []
    if m.boxes.shape[0]:
        parts.append(np.clip(q[None, :], m.boxes[:, 0:2], m.boxes[:, 2:4]))
    for poly in m.polygons:
        if poly.contains(q[None, :])[0]:
            parts.append(q[None, :].copy())
            continue
        a, e = poly.polygons[0]
        d = e - a
        t = np.clip(((q - a) * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300), 0, 1)
        pts = a + t[:, None] * d
        k = int(np.argmin(np.hypot(pts[:, 0] - q[0], pts[:, 1] - q[1])))
        parts.append(pts[k : k + 1])
    return np.concatenate(parts) if parts else np.zeros((0, 2))
