"""The unicycle of the paper's eq. (2), integrated exactly for constant inputs.

x' = v cos(theta), y' = v sin(theta), theta' = w, with |v| <= v_max, |w| <= w_max,
and optionally |v_k - v_(k-1)| <= a_max * dt (a real base cannot stop at once):
:func:`limit_acceleration` applies that bound; the simulator applies it to every
command, after :func:`saturate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from ltlfleet.geometry import Pose, wrap_angle


@dataclass(frozen=True, slots=True)
class Command:
    """A velocity command: linear speed (m/s) and turn rate (rad/s)."""

    v_mps: float = 0.0
    w_radps: float = 0.0


STOP = Command()


@dataclass(frozen=True, slots=True)
class UnicycleParams:
    """Input bounds of a unicycle; the paper's Rosie robots use 0.35 m/s and 0.35 rad/s.

    ``a_max_mps2`` bounds the change of the linear speed per second (None: the speed
    may change at once, the paper's model).
    """

    v_max_mps: float = 0.35
    w_max_radps: float = 0.35
    a_max_mps2: float | None = None

    def __post_init__(self) -> None:
        if self.v_max_mps <= 0 or self.w_max_radps <= 0:
            raise ValueError("input bounds must be positive")
        if self.a_max_mps2 is not None and not self.a_max_mps2 > 0:
            raise ValueError("a_max_mps2 must be positive (or None: no bound)")


def saturate(cmd: Command, params: UnicycleParams) -> Command:
    """Clip a command into the input set |v| <= v_max, |w| <= w_max."""
    v = min(params.v_max_mps, max(-params.v_max_mps, cmd.v_mps))
    w = min(params.w_max_radps, max(-params.w_max_radps, cmd.w_radps))
    return Command(v, w)


def speed_window(v_prev_mps: float, params: UnicycleParams, dt_s: float) -> tuple[float, float]:
    """The linear speeds reachable in one tick from ``v_prev_mps``: [lo, hi] inside ±v_max.

    >>> speed_window(0.5, UnicycleParams(1.0, 1.0, a_max_mps2=2.0), 0.125)
    (0.25, 0.75)
    """
    vm = params.v_max_mps
    if params.a_max_mps2 is None:
        return -vm, vm
    dv = params.a_max_mps2 * dt_s
    lo = max(-vm, v_prev_mps - dv)
    hi = min(vm, v_prev_mps + dv)
    if lo > hi:  # v_prev beyond the bounds (they changed): the nearest bound
        edge = vm if v_prev_mps > 0 else -vm
        return edge, edge
    return lo, hi


def limit_acceleration(
    prev: Command, cmd: Command, params: UnicycleParams, dt_s: float
) -> Command:
    """``cmd`` with its linear speed moved at most ``a_max_mps2 * dt_s`` from ``prev``'s.

    The identity when ``params.a_max_mps2`` is None. The turn rate is not bounded.

    >>> limit_acceleration(Command(0.5), Command(0.0), UnicycleParams(a_max_mps2=2.0), 0.125)
    Command(v_mps=0.25, w_radps=0.0)
    """
    if params.a_max_mps2 is None:
        return cmd
    lo, hi = speed_window(prev.v_mps, params, dt_s)
    v = min(hi, max(lo, cmd.v_mps))
    return cmd if v == cmd.v_mps else Command(v, cmd.w_radps)


def step_unicycle(pose: Pose, cmd: Command, *, dt_s: float, params: UnicycleParams) -> Pose:
    """Advance a pose by dt_s under the (saturated) constant command, exactly.

    For w != 0 the robot moves on a circular arc of radius v / w; for w == 0 on a line.
    Both are one formula: the chord of the arc, of length ``v dt sinc(w dt / 2)``, in
    the direction of the mean heading. It stays exact to rounding for every w (the
    difference of sines of the textbook form loses digits as w dt -> 0: a step with
    w dt = 1e-5 came out 3e-12 m longer than v dt, which the speed bound forbids).
    """
    u = saturate(cmd, params)
    theta0 = pose.theta_rad
    dtheta = u.w_radps * dt_s
    half = dtheta / 2.0
    chord = u.v_mps * dt_s * (math.sin(half) / half if half != 0.0 else 1.0)
    dx = chord * math.cos(theta0 + half)
    dy = chord * math.sin(theta0 + half)
    return Pose(pose.x_m + dx, pose.y_m + dy, wrap_angle(theta0 + dtheta))


class MotionModel(Protocol):
    """The seam for other bases (e.g. omnidirectional): a pure step function."""

    def __call__(
        self, pose: Pose, cmd: Command, *, dt_s: float, params: UnicycleParams
    ) -> Pose: ...
