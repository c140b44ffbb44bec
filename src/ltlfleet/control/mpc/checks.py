"""Checks and alternative initial guesses for the MPC (pure numpy, no solver).

eq. (3) is non-convex: from a warm start that runs straight through a person who has
just appeared in the sensing disc, the solver may converge to a local minimum that
passes *through* the (softly penalised) disc. :func:`penetration_m` measures how deep a
predicted trajectory enters any obstacle or trap; when it is positive the MPC re-solves
from the guesses of :func:`restart_guesses` (stop, back off, swerve) and keeps the best.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ltlfleet.control.mpc.problem import MpcProblem, halfplanes
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Pose, Shape


def _shape_depth(xy: NDArray[np.float64], shape: Shape, inflate_m: float) -> float:
    """Deepest penetration of the points into the (inflated) convex hull of the shape."""
    rows = np.asarray(halfplanes(shape, inflate_m=inflate_m))
    s = xy @ rows[:, :2].T - rows[:, 2]  # (K, planes), all <= 0 inside
    return float(max(0.0, -np.min(np.max(s, axis=1))))


def penetration_m(xs: NDArray[np.float64], dt_s: float, problem: MpcProblem) -> float:
    """Largest overlap (m) of the predicted footprint with a disc, a static shape or a
    trap region along the predicted states ``xs`` (N+1, 3); 0 if the prediction is clear.

    Obstacles use their true radii (no clearance margin), traps the robot's centre.
    """
    xy = xs[1:, :2]
    if xy.shape[0] == 0:
        return 0.0
    t = dt_s * np.arange(1, xs.shape[0])
    worst = 0.0
    for d in problem.moving:
        cx = d.x_m + d.vx_mps * t
        cy = d.y_m + d.vy_mps * t
        gap = np.hypot(xy[:, 0] - cx, xy[:, 1] - cy) - d.radius_m - problem.robot_radius_m
        worst = max(worst, float(-np.min(gap)))
    for shape in problem.static:
        worst = max(worst, _shape_depth(xy, shape, problem.robot_radius_m))
    for shape in problem.traps:
        worst = max(worst, _shape_depth(xy, shape, 0.0))
    return worst


def rollout(state: Pose, cmd: Command, steps: int, dt_s: float, bounds: UnicycleParams
            ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """States and inputs of holding ``cmd`` for the horizon (headings unwrapped)."""
    xs = np.empty((steps + 1, 3))
    xs[0] = (state.x_m, state.y_m, state.theta_rad)
    pose = state
    for k in range(steps):
        pose = step_unicycle(pose, cmd, dt_s=dt_s, params=bounds)
        xs[k + 1] = (pose.x_m, pose.y_m, xs[k, 2] + cmd.w_radps * dt_s)
    us = np.tile([cmd.v_mps, cmd.w_radps], (steps, 1))
    return xs, us


def restart_guesses(state: Pose, steps: int, dt_s: float, bounds: UnicycleParams
                    ) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Stand still, back off straight or turning, swerve forwards left or right."""
    v, w = bounds.v_max_mps, bounds.w_max_radps
    cmds = [Command(0.0, 0.0), Command(-v, 0.0), Command(-v, w), Command(-v, -w),
            Command(0.5 * v, w), Command(0.5 * v, -w)]
    out = [rollout(state, c, steps, dt_s, bounds) for c in cmds]
    assert all(math.isfinite(float(g[0][-1, 0])) for g in out)
    return out


def tracking_guess(state: Pose, target_x_m: float, target_y_m: float, steps: int, dt_s: float,
                   bounds: UnicycleParams) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A cold-start guess: turn towards the target and drive, slowing down near it."""
    xs = np.empty((steps + 1, 3))
    us = np.empty((steps, 2))
    xs[0] = (state.x_m, state.y_m, state.theta_rad)
    pose = state
    for k in range(steps):
        dx, dy = target_x_m - pose.x_m, target_y_m - pose.y_m
        err = math.remainder(math.atan2(dy, dx) - pose.theta_rad, 2 * math.pi)
        w = max(-bounds.w_max_radps, min(bounds.w_max_radps, 1.5 * err))
        v = min(bounds.v_max_mps, math.hypot(dx, dy) / (4 * dt_s)) * max(0.0, math.cos(err))
        cmd = Command(v, w)
        pose = step_unicycle(pose, cmd, dt_s=dt_s, params=bounds)
        xs[k + 1] = (pose.x_m, pose.y_m, xs[k, 2] + w * dt_s)
        us[k] = (v, w)
    return xs, us
