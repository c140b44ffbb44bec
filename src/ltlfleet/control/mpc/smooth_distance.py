"""Smooth, strictly positive distances for the MPC penalties of eq. (3).

The paper penalises ``w / dist(xi, A)``. The exact distance to a box or polygon is not
differentiable on the boundary and is 0 inside, so ``1 / dist`` is undefined there and its
gradient vanishes where the optimiser needs it most. We use instead

* a signed distance ``s``: for a convex shape given by outward half-planes
  ``a_j . p <= b_j`` (``|a_j| = 1``), the log-sum-exp smooth maximum of ``a_j . p - b_j``
  (exact on faces, within ``log(K) / beta`` of the max everywhere, negative inside);
  for a disc, ``sqrt(|p - c|^2 + eps^2) - r``;
* a smooth positive part ``d = (s + sqrt(s^2 + 4 f^2)) / 2`` with the floor ``f``
  (``dist_floor_m``): ``d -> s`` far outside, ``d = f`` on the boundary, and ``d`` decreases
  smoothly and monotonically inside, so ``1 / d`` is finite, never changes sign, and keeps
  pushing outwards from deep inside (``1/d ~ |s| / f^2``).

The formulas are written once against a tiny :class:`Ops` protocol so that the same code
builds the CasADi expressions (in :mod:`ltlfleet.control.mpc.casadi_ocp`) and evaluates with
numpy (here), which is what the tests compare against exact geometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

# Scalars are numpy floats or CasADi SX/MX expressions; the latter are untyped.
Scalar = Any


class Ops(Protocol):
    """The elementary functions the smooth distances need."""

    def sqrt(self, x: Scalar) -> Scalar: ...
    def exp(self, x: Scalar) -> Scalar: ...
    def log(self, x: Scalar) -> Scalar: ...
    def fmax(self, a: Scalar, b: Scalar) -> Scalar: ...


class _NumpyOps:
    def sqrt(self, x: Scalar) -> Scalar:
        return np.sqrt(x)

    def exp(self, x: Scalar) -> Scalar:
        return np.exp(x)

    def log(self, x: Scalar) -> Scalar:
        return np.log(x)

    def fmax(self, a: Scalar, b: Scalar) -> Scalar:
        return np.maximum(a, b)


NUMPY_OPS: Ops = _NumpyOps()

# A half-plane (a_x, a_y, b): the shape lies in a_x * x + a_y * y <= b.
HalfPlane = tuple[Scalar, Scalar, Scalar]


def smooth_max(values: Sequence[Scalar], beta_per_m: float, ops: Ops) -> Scalar:
    """Log-sum-exp smooth maximum, shifted by the hard max for numerical safety.

    The shift cancels analytically (the result is exactly ``log(sum(exp(beta v))) / beta``),
    so the expression stays smooth even though ``fmax`` is not.
    """
    if not values:
        raise ValueError("smooth_max of nothing")
    m = values[0]
    for v in values[1:]:
        m = ops.fmax(m, v)
    total = ops.exp(beta_per_m * (values[0] - m))
    for v in values[1:]:
        total = total + ops.exp(beta_per_m * (v - m))
    return m + ops.log(total) / beta_per_m


def soft_positive(s: Scalar, floor_m: float, ops: Ops) -> Scalar:
    """Smooth positive part of a signed distance: ``(s + sqrt(s^2 + 4 f^2)) / 2`` > 0.

    >>> round(float(soft_positive(0.0, 0.05, NUMPY_OPS)), 6)
    0.05
    >>> round(float(soft_positive(2.0, 0.05, NUMPY_OPS)), 3)
    2.001
    """
    return 0.5 * (s + ops.sqrt(s * s + 4.0 * floor_m * floor_m))


def polygon_signed_distance(
    x: Scalar, y: Scalar, planes: Sequence[HalfPlane], beta_per_m: float, ops: Ops
) -> Scalar:
    """Smooth signed distance to a convex shape given by its outward half-planes."""
    return smooth_max([ax * x + ay * y - b for ax, ay, b in planes], beta_per_m, ops)


def disc_signed_distance(
    x: Scalar, y: Scalar, cx: Scalar, cy: Scalar, radius_m: Scalar, eps_m: float, ops: Ops
) -> Scalar:
    """Smooth signed distance to a disc: ``sqrt(|p - c|^2 + eps^2) - r``."""
    dx = x - cx
    dy = y - cy
    return ops.sqrt(dx * dx + dy * dy + eps_m * eps_m) - radius_m


def polygon_smooth_distance(
    x: Scalar, y: Scalar, planes: Sequence[HalfPlane], *, beta_per_m: float, floor_m: float,
    ops: Ops = NUMPY_OPS,
) -> Scalar:
    """The strictly positive distance used in the penalty ``w / d`` for a convex shape."""
    return soft_positive(polygon_signed_distance(x, y, planes, beta_per_m, ops), floor_m, ops)


def disc_smooth_distance(
    x: Scalar, y: Scalar, cx: Scalar, cy: Scalar, radius_m: Scalar, *, floor_m: float,
    ops: Ops = NUMPY_OPS,
) -> Scalar:
    """The strictly positive distance used in the penalty ``w / d`` for a disc."""
    eps = 0.1 * floor_m
    return soft_positive(disc_signed_distance(x, y, cx, cy, radius_m, eps, ops), floor_m, ops)


def beta_from_smoothing(smoothing_m: float) -> float:
    """The log-sum-exp sharpness for a smoothing length in metres."""
    if not (smoothing_m > 0 and math.isfinite(smoothing_m)):
        raise ValueError("smoothing length must be positive")
    return 1.0 / smoothing_m
