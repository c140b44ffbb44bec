"""Rollouts for the safety shield: the exact one-tick-then-brake rollout and arc fans.

:func:`rollouts` is what the shield's guarantee is checked on: one tick of each
candidate command, then the braking steps the shield itself would apply next (speed
toward 0 by ``a_max_mps2 * dt`` per tick, w = 0), so that next tick's braking rollout
is this one's tail (to rounding).

:func:`arcs` predicts many candidate commands at once for the evasion (numpy, exact
arcs per step, the speed ramping toward its target at ``a_max_mps2``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import UnicycleParams
from ltlfleet.geometry import Pose

__all__ = ["MAX_BRAKE_STEPS", "arcs", "rollouts"]

FloatArray = npt.NDArray[np.float64]

MAX_BRAKE_STEPS = 1000


def rollouts(pose: Pose, first: FloatArray, bounds: UnicycleParams, dt_s: float) -> FloatArray:
    """Rollouts of C candidate commands ``first[c] = (v, w)``: shape (C, T + 1, 4).

    Rows (x, y, theta, v): row 0 is now (with the candidate's v), row 1 after one tick
    of the candidate, then the braking steps (speed toward 0 by ``a_max_mps2 * dt`` per
    tick, w = 0), padded with the stopped pose. Without an acceleration bound T = 1.
    The first step is the exact arc of :func:`~ltlfleet.dynamics.step_unicycle`.

    >>> rollouts(Pose(0.0, 0.0, 0.0), np.array([[0.25, 0.0]]), UnicycleParams(), 0.5).tolist()
    [[[0.0, 0.0, 0.0, 0.25], [0.125, 0.0, 0.0, 0.25]]]
    """
    v1 = np.clip(first[:, 0], -bounds.v_max_mps, bounds.v_max_mps)
    w = np.clip(first[:, 1], -bounds.w_max_radps, bounds.w_max_radps)
    c = first.shape[0]
    a = bounds.a_max_mps2
    dv = 0.0 if a is None else a * dt_s
    n_brake = 0 if a is None else int(min(MAX_BRAKE_STEPS, np.ceil(np.abs(v1).max() / dv)))
    out = np.empty((c, n_brake + 2, 4))
    out[:, 0, 0], out[:, 0, 1], out[:, 0, 2], out[:, 0, 3] = pose.x_m, pose.y_m, pose.theta_rad, v1
    x1, y1, th1 = _arc(np.full(c, pose.x_m), np.full(c, pose.y_m), np.full(c, pose.theta_rad),
                       v1, w, dt_s)  # fmt: skip
    th1 = np.angle(np.exp(1j * th1))
    out[:, 1, 0], out[:, 1, 1], out[:, 1, 2], out[:, 1, 3] = x1, y1, th1, v1
    cos, sin = np.cos(th1), np.sin(th1)
    v, x, y = v1, x1, y1
    for t in range(2, n_brake + 2):
        v = np.sign(v) * np.maximum(np.abs(v) - dv, 0.0)
        x = x + v * dt_s * cos
        y = y + v * dt_s * sin
        out[:, t, 0], out[:, t, 1], out[:, t, 2], out[:, t, 3] = x, y, th1, v
    return out


def _arc(
    x: FloatArray, y: FloatArray, th: FloatArray, v: FloatArray, w: FloatArray, dt_s: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """One exact unicycle step for arrays of states and constant commands."""
    dth = w * dt_s
    small = np.abs(dth) < 1e-6
    safe_w = np.where(small, 1.0, w)
    half = dth / 2.0
    lin = v * dt_s * (1.0 - half * half / 6.0)
    dx = np.where(small, lin * np.cos(th + half), v / safe_w * (np.sin(th + dth) - np.sin(th)))
    dy = np.where(small, lin * np.sin(th + half), -v / safe_w * (np.cos(th + dth) - np.cos(th)))
    return x + dx, y + dy, th + dth


def arcs(
    pose: Pose,
    v_now_mps: float,
    targets: FloatArray,
    bounds: UnicycleParams,
    step_s: float,
    steps: int,
) -> FloatArray:
    """Positions (C, steps + 1, 2) of C candidates ``targets[c] = (v, w)`` held constant.

    The speed starts at ``v_now_mps`` and ramps toward its target at ``a_max_mps2``
    (at once without a bound); the heading turns at w. Closed form: the position after
    the distance s(t) along a turn of w t is s sinc(w t / 2) in the direction of the
    mean heading -- exact for a constant speed, a prediction while the speed ramps.

    >>> arcs(Pose(0.0, 0.0, 0.0), 0.0, np.array([[0.5, 0.0]]), UnicycleParams(1.0, 1.0),
    ...      0.5, 2).round(3).tolist()
    [[[0.0, 0.0], [0.25, 0.0], [0.5, 0.0]]]
    """
    v_t = np.clip(targets[:, 0], -bounds.v_max_mps, bounds.v_max_mps)[:, None]
    w = np.clip(targets[:, 1], -bounds.w_max_radps, bounds.w_max_radps)[:, None]
    t = (np.arange(steps + 1) * step_s)[None, :]
    a = bounds.a_max_mps2
    if a is None:
        dist = v_t * t
    else:
        dv = v_t - v_now_mps
        t_ramp = np.abs(dv) / a
        acc = np.sign(dv) * a
        during = v_now_mps * t + 0.5 * acc * t * t
        after = v_now_mps * t_ramp + 0.5 * acc * t_ramp * t_ramp + v_t * (t - t_ramp)
        dist = np.where(t <= t_ramp, during, after)
    half = w * t / 2.0
    chord = dist * np.sinc(half / np.pi)
    heading = pose.theta_rad + half
    out = np.empty((targets.shape[0], steps + 1, 2))
    out[:, :, 0] = pose.x_m + chord * np.cos(heading)
    out[:, :, 1] = pose.y_m + chord * np.sin(heading)
    return out
