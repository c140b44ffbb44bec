"""The steering problem P(xi_n, xi_s, tau_s) of Algorithm 1, solved exactly and fast.

Given a tree node ``xi_n = (x, y, theta)``, a sample ``xi_s`` and a steering time
``tau_s``, find the constant input ``u = (v, w)`` with ``|v| <= v_max`` (or
``0 <= v <= v_max`` without reversing) and ``|w| <= w_max`` whose end state ``xi_r``
after ``tau_s`` seconds of the unicycle (eq. 2) is closest to the sample. The cost is

    J(v, w) = |p_r - p_s|^2 + (k_theta * wrap(theta_r - theta_s))^2,

the squared position distance plus an optional heading term with weight
``k_theta`` in metres per radian (``heading_weight_m_per_rad``; 0 gives the pure
position problem, the paper's ``||xi_r - xi_s||`` corresponds to 1 m/rad).

Why it is exact: for a fixed turn rate ``w`` the end heading ``theta + w tau`` does
not depend on ``v`` and the end position is *linear* in ``v``::

    p_r(v, w) = p_n + v * g(w),   g(w) = [sin(th + w tau) - sin th, cos th - cos(th + w tau)] / w

(``g(0) = tau [cos th, sin th]``). So ``min_v J`` is the projection of ``p_s - p_n``
onto ``g(w)``, clipped to the speed bounds: a closed form. What remains is the 1-D
function ``f(w) = min_v J(v, w)`` on ``[-w_max, w_max]``, which can have more than
one local minimum (clipping, the heading term, long ``tau``). We evaluate ``f`` on a
coarse uniform grid that contains both endpoints and ``w = 0``, then refine the
best grid cell by successive parabolic interpolation (falling back to golden-section
search when a parabola degenerates or leaves the cell); the endpoints and ``w = 0``
are always candidates. The result is within the search tolerance of the global
optimum whenever the grid resolves the basins (at least 9 points, and at most 0.2 rad
of end heading apart; the tests compare with a brute-force grid over ``(v, w)``).
Pure scalar math, no numpy: a few tens of microseconds per call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Pose, wrap_angle

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True, slots=True)
class SteerResult:
    """The reachable end state ``xi_r``, the constant input ``u*`` and the cost ``J``."""

    pose: Pose
    command: Command
    cost: float


@dataclass(frozen=True, slots=True)
class SteerParams:
    """Input bounds and options of the steering problem.

    ``allow_reverse`` selects the input set ``|v| <= v_max`` (True, the paper's U_i)
    or ``0 <= v <= v_max``. ``grid_points`` is the minimum coarse grid size over w
    (odd, so that w = 0 is on it); the grid is made finer when needed so that
    neighbouring grid points differ by at most ``max_turn_step_rad`` in end heading
    ``w * tau`` (long steering times wind the arc and make f(w) multimodal);
    ``w_tol_radps`` is the golden-section stopping width.
    """

    v_max_mps: float
    w_max_radps: float
    tau_s: float
    heading_weight_m_per_rad: float = 0.0
    allow_reverse: bool = True
    grid_points: int = 9
    w_tol_radps: float = 1e-4
    max_turn_step_rad: float = 0.2

    def __post_init__(self) -> None:
        if self.v_max_mps <= 0 or self.w_max_radps <= 0 or self.tau_s <= 0:
            raise ValueError("v_max, w_max and tau must be positive")
        if self.grid_points < 3 or self.grid_points % 2 == 0:
            raise ValueError("grid_points must be odd and >= 3")
        if self.heading_weight_m_per_rad < 0 or self.w_tol_radps <= 0:
            raise ValueError("heading weight must be >= 0 and tolerance > 0")
        if self.max_turn_step_rad <= 0:
            raise ValueError("max_turn_step_rad must be positive")

    @property
    def grid_size(self) -> int:
        """The number of coarse grid points over w actually used (odd)."""
        need = math.ceil(2.0 * self.w_max_radps * self.tau_s / self.max_turn_step_rad) + 1
        n = max(self.grid_points, need)
        return n if n % 2 == 1 else n + 1


def _direction(theta: float, w: float, tau: float) -> tuple[float, float]:
    """g(w): the end displacement per unit speed after tau under turn rate w."""
    d = w * tau
    if abs(d) < 1e-6:
        half = d / 2.0
        factor = tau * (1.0 - half * half / 6.0)
        return factor * math.cos(theta + half), factor * math.sin(theta + half)
    return (
        (math.sin(theta + d) - math.sin(theta)) / w,
        (math.cos(theta) - math.cos(theta + d)) / w,
    )


class _Problem:
    """One steering instance; ``eval`` returns (cost, v) for a turn rate w."""

    __slots__ = ("c0", "dx", "dy", "k2", "s0", "tau", "th_err0", "v_hi", "v_lo")

    def __init__(self, start: Pose, sample: Pose, p: SteerParams) -> None:
        self.dx = sample.x_m - start.x_m
        self.dy = sample.y_m - start.y_m
        self.s0 = math.sin(start.theta_rad)
        self.c0 = math.cos(start.theta_rad)
        self.th_err0 = start.theta_rad - sample.theta_rad
        self.k2 = p.heading_weight_m_per_rad**2
        self.v_lo = -p.v_max_mps if p.allow_reverse else 0.0
        self.v_hi = p.v_max_mps
        self.tau = p.tau_s

    def eval(self, w: float) -> tuple[float, float]:
        tau = self.tau
        d = w * tau
        if abs(d) < 1e-6:  # g(w) by its series near w = 0 (see _direction)
            half = d / 2.0
            f = tau * (1.0 - half * half / 6.0)
            ch, sh = math.cos(half), math.sin(half)
            gx = f * (self.c0 * ch - self.s0 * sh)
            gy = f * (self.s0 * ch + self.c0 * sh)
        else:
            cd, sd = math.cos(d), math.sin(d)
            gx = (self.s0 * cd + self.c0 * sd - self.s0) / w
            gy = (self.c0 - (self.c0 * cd - self.s0 * sd)) / w
        v = (gx * self.dx + gy * self.dy) / (gx * gx + gy * gy)
        v = self.v_hi if v > self.v_hi else (self.v_lo if v < self.v_lo else v)
        ex, ey = self.dx - v * gx, self.dy - v * gy
        cost = ex * ex + ey * ey
        if self.k2 > 0.0:
            dth = (self.th_err0 + d + math.pi) % (2.0 * math.pi) - math.pi
            cost += self.k2 * dth * dth
        return cost, v


def _golden(prob: _Problem, lo: float, hi: float, tol: float) -> tuple[float, float, float]:
    """Golden-section minimum of prob.eval on [lo, hi]: (cost, v, w)."""
    c = hi - _GOLDEN * (hi - lo)
    d = lo + _GOLDEN * (hi - lo)
    fc, vc = prob.eval(c)
    fd, vd = prob.eval(d)
    while hi - lo > tol:
        if fc <= fd:
            hi, d, fd, vd = d, c, fc, vc
            c = hi - _GOLDEN * (hi - lo)
            fc, vc = prob.eval(c)
        else:
            lo, c, fc, vc = c, d, fd, vd
            d = lo + _GOLDEN * (hi - lo)
            fd, vd = prob.eval(d)
    return (fc, vc, c) if fc <= fd else (fd, vd, d)


def _parabolic(
    prob: _Problem, pts: list[tuple[float, float, float]], lo: float, hi: float, tol: float
) -> tuple[float, float, float] | None:
    """Successive parabolic interpolation from three (w, cost, v) points bracketing a minimum.

    Returns the best (cost, v, w) once a step is shorter than ``tol``, or None when the
    parabola degenerates or leaves the bracket (the caller then uses golden section).
    """
    for _ in range(12):
        (w1, f1, _), (w2, f2, _), (w3, f3, _) = sorted(pts)
        den = (w2 - w1) * (f2 - f3) - (w2 - w3) * (f2 - f1)
        if den == 0.0:
            return None
        num = (w2 - w1) ** 2 * (f2 - f3) - (w2 - w3) ** 2 * (f2 - f1)
        w = w2 - 0.5 * num / den
        if not (lo <= w <= hi) or den > 0.0:  # den < 0 for a convex parabola
            return None
        f, v = prob.eval(w)
        best = min(pts, key=lambda q: q[1])
        if abs(w - best[0]) < tol:
            return (f, v, w) if f <= best[1] else (best[1], best[2], best[0])
        pts = sorted([*pts, (w, f, v)], key=lambda q: q[1])[:3]
    return None


def _vertex_beyond(pts: list[tuple[float, float, float]], bound: float) -> bool:
    """Whether f keeps falling up to ``bound``: the three grid points next to it decrease
    towards it and their parabola is straight, concave, or convex with its vertex past it."""
    (w1, f1, _), (w2, f2, _), (w3, f3, _) = pts
    falling = f1 < f2 < f3 if bound <= w1 else f3 < f2 < f1
    if not falling:
        return False
    den = (w2 - w1) * (f2 - f3) - (w2 - w3) * (f2 - f1)
    if den >= 0.0:  # straight or concave and falling towards the bound
        return True
    num = (w2 - w1) ** 2 * (f2 - f3) - (w2 - w3) ** 2 * (f2 - f1)
    w = w2 - 0.5 * num / den
    return w <= bound if bound <= w1 else w >= bound


def end_pose(start: Pose, v_mps: float, w_radps: float, tau_s: float) -> Pose:
    """The exact unicycle end pose after tau_s under the constant input (v, w)."""
    gx, gy = _direction(start.theta_rad, w_radps, tau_s)
    return Pose(
        start.x_m + v_mps * gx,
        start.y_m + v_mps * gy,
        wrap_angle(start.theta_rad + w_radps * tau_s),
    )


def steer(start: Pose, sample: Pose, params: SteerParams) -> SteerResult:
    """Solve P(xi_n = start, xi_s = sample, tau_s): the reachable state closest to the sample.

    >>> r = steer(Pose(0, 0, 0), Pose(1, 0, 0), SteerParams(0.35, 0.35, 0.5))
    >>> round(r.pose.x_m, 4), round(r.command.v_mps, 3), round(r.command.w_radps, 6)
    (0.175, 0.35, 0.0)
    """
    prob = _Problem(start, sample, params)
    w_max = params.w_max_radps
    n = params.grid_size
    step = 2.0 * w_max / (n - 1)
    grid = [-w_max + k * step for k in range(n)]
    grid[n // 2] = 0.0
    vals = [prob.eval(w) for w in grid]
    best_k = min(range(n), key=lambda k: vals[k][0])
    best_cost, best_v = vals[best_k]
    best_w = grid[best_k]
    lo = grid[max(best_k - 1, 0)]
    hi = grid[min(best_k + 1, n - 1)]
    mid = min(max(best_k, 1), n - 2)  # the trio around the best point, kept on the grid
    trio = [(grid[k], vals[k][0], vals[k][1]) for k in (mid - 1, mid, mid + 1)]
    refined = _parabolic(prob, trio, lo, hi, params.w_tol_radps)
    if refined is None and best_k in (0, n - 1) and _vertex_beyond(trio, grid[best_k]):
        refined = (best_cost, best_v, best_w)  # convex and still falling at the bound
    cost, v, w = refined if refined is not None else _golden(prob, lo, hi, params.w_tol_radps)
    if cost < best_cost:
        best_cost, best_v, best_w = cost, v, w
    return SteerResult(
        pose=end_pose(start, best_v, best_w, params.tau_s),
        command=Command(best_v, best_w),
        cost=best_cost,
    )
