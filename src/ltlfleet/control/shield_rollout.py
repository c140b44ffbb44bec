"""Rollouts for the safety shield: the exact one-tick-then-brake rollout and arc fans.

:func:`rollout_points` is what the shield's guarantee is checked on: one tick of the
command, then the braking steps the shield itself would apply next (speed toward 0 by
``a_max_mps2 * dt`` per tick, w = 0), integrated with the simulator's own step
function, so that next tick's braking rollout is exactly this one's tail.

:func:`arcs` predicts many candidate commands at once for the evasion (numpy, exact
arcs per step, the speed ramping toward its target at ``a_max_mps2``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ltlfleet.dynamics import Command, UnicycleParams, limit_acceleration, step_unicycle
from ltlfleet.geometry import Pose

__all__ = ["MAX_BRAKE_STEPS", "arcs", "rollout_points"]

FloatArray = npt.NDArray[np.float64]

MAX_BRAKE_STEPS = 1000


def rollout_points(pose: Pose, cmd: Command, bounds: UnicycleParams, dt_s: float) -> FloatArray:
    """Rows (x, y, theta, v): now (v of ``cmd``), after one tick of ``cmd``, then braking.

    Without an acceleration bound the robot stops at once, so there are two rows.

    >>> rollout_points(Pose(0.0, 0.0, 0.0), Command(0.25), UnicycleParams(), 0.5).tolist()
    [[0.0, 0.0, 0.0, 0.25], [0.125, 0.0, 0.0, 0.25]]
    """
    rows = [(pose.x_m, pose.y_m, pose.theta_rad, cmd.v_mps)]
    p = step_unicycle(pose, cmd, dt_s=dt_s, params=bounds)
    rows.append((p.x_m, p.y_m, p.theta_rad, cmd.v_mps))
    u = cmd
    if bounds.a_max_mps2 is not None:
        for _ in range(MAX_BRAKE_STEPS):
            if u.v_mps == 0.0:
                break
            u = limit_acceleration(u, Command(), bounds, dt_s)
            p = step_unicycle(p, u, dt_s=dt_s, params=bounds)
            rows.append((p.x_m, p.y_m, p.theta_rad, u.v_mps))
    return np.array(rows, dtype=np.float64)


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
    (at once without a bound); each step is integrated as an exact arc.
    """
    v_t = np.clip(targets[:, 0], -bounds.v_max_mps, bounds.v_max_mps)
    w = np.clip(targets[:, 1], -bounds.w_max_radps, bounds.w_max_radps)
    c = targets.shape[0]
    out = np.empty((c, steps + 1, 2))
    x = np.full(c, pose.x_m)
    y = np.full(c, pose.y_m)
    th = np.full(c, pose.theta_rad)
    out[:, 0, 0], out[:, 0, 1] = x, y
    a = bounds.a_max_mps2
    dth = w * step_s
    small = np.abs(dth) < 1e-6
    safe_w = np.where(small, 1.0, w)
    for k in range(steps):
        if a is None:
            v = v_t
        else:
            lim = a * step_s * (k + 1)
            v = v_now_mps + np.clip(v_t - v_now_mps, -lim, lim)
        half = dth / 2.0
        lin = v * step_s * (1.0 - half * half / 6.0)
        dx = np.where(small, lin * np.cos(th + half), v / safe_w * (np.sin(th + dth) - np.sin(th)))
        dy = np.where(small, lin * np.sin(th + half), -v / safe_w * (np.cos(th + dth) - np.cos(th)))
        x, y, th = x + dx, y + dy, th + dth
        out[:, k + 1, 0], out[:, k + 1, 1] = x, y
    return out
