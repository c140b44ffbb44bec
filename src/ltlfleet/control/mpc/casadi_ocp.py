"""The CasADi seam: builds the NLP of eq. (3) once and solves it (the only casadi import).

Decision variables are ordered stage-wise ``[x_0, u_0, x_1, u_1, ..., x_N]`` and the
constraints stage-wise ``[gap_0, path_0, gap_1, path_1, ..., path_N]`` so that fatrop's
Riccati-based interior point method can exploit the OCP structure (given manually: nx, nu,
ng per stage). IPOPT solves the very same NLP, as fallback and for comparison.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from ltlfleet.control.mpc.layout import DISC_FIELDS, OcpLayout
from ltlfleet.control.mpc.smooth_distance import (
    HalfPlane,
    Scalar,
    beta_from_smoothing,
    disc_signed_distance,
    polygon_signed_distance,
    soft_positive,
)
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.world.config import MpcParams

BIG_M = 1.0e3  # relaxes the terminal constraint when the terminal flag is 0
INFLUENCE_SMOOTHING_PER_M = 0.05  # rounding of the cut-off of the 1/dist penalty, 1/m


class _CasadiOps:
    def sqrt(self, x: Scalar) -> Scalar:
        return ca.sqrt(x)

    def exp(self, x: Scalar) -> Scalar:
        return ca.exp(x)

    def log(self, x: Scalar) -> Scalar:
        return ca.log(x)

    def fmax(self, a: Scalar, b: Scalar) -> Scalar:
        return ca.fmax(a, b)


_OPS = _CasadiOps()


@dataclass(frozen=True, slots=True)
class RawSolution:
    """What came back from the NLP solver, as plain numbers."""

    w: NDArray[np.float64]
    cost: float
    success: bool
    status: str
    iterations: int


@dataclass(frozen=True, slots=True)
class CasadiOcp:
    """A built solver: an opaque casadi.Function plus the constant constraint bounds."""

    solver_name: str
    function: Any  # casadi.Function (untyped library)
    lbg: NDArray[np.float64]
    ubg: NDArray[np.float64]
    n_w: int


def unicycle_step(x: Scalar, u: Scalar, dt_s: float) -> Scalar:
    """Exact zero-order-hold unicycle step, as in dynamics.step_unicycle.

    ``dx = v dt sinc(w dt / 2) cos(theta + w dt / 2)``; sinc by its Taylor series to x^8
    (|w dt / 2| <= 1 rad gives an error below 3e-6; the defaults give ~1e-15).
    """
    half = u[1] * dt_s / 2.0
    h2 = half * half
    sinc = 1.0 - h2 / 6.0 + h2 * h2 / 120.0 - h2 * h2 * h2 / 5040.0 + h2**4 / 362880.0
    return ca.vertcat(
        x[0] + u[0] * dt_s * sinc * ca.cos(x[2] + half),
        x[1] + u[0] * dt_s * sinc * ca.sin(x[2] + half),
        x[2] + u[1] * dt_s,
    )


def _planes(p: Scalar, off: int, k: int) -> list[HalfPlane]:
    return [(p[off + 3 * j], p[off + 3 * j + 1], p[off + 3 * j + 2]) for j in range(k)]


def _inverse(s: Scalar, prm: MpcParams, cut: Scalar | None = None) -> Scalar:
    """``1 / dist`` of eq. (3) on the smooth positive distance of signed distance ``s``.

    With ``influence_m > 0`` the penalty is shifted down by ``1 / influence_m`` and cut at
    zero (smoothly), so shapes further than ``influence_m`` do not bias the tracking; the
    gradient nearer than that is the paper's ``-w / dist^2``. A moving disc brings its
    own shift ``cut`` (a parameter: ``1 / influence_m`` for people,
    ``1 / robot_influence_m`` for robots).
    """
    inv = 1.0 / soft_positive(s, prm.dist_floor_m, _OPS)
    if cut is None:
        if prm.influence_m <= 0.0:
            return inv
        cut = 1.0 / prm.influence_m
    elif prm.influence_m <= 0.0 and prm.robot_influence_m <= 0.0:
        return inv
    return soft_positive(inv - cut, INFLUENCE_SMOOTHING_PER_M, _OPS)


def _penalties(
    xk: Scalar, t_s: float, p: Scalar, lay: OcpLayout, prm: MpcParams
) -> tuple[Scalar, list[Scalar]]:
    """Obstacle + trap penalty at one stage, and the hard clearance rows."""
    beta = beta_from_smoothing(prm.smoothing_m)
    px, py = xk[0], xk[1]
    cost: Scalar = 0.0
    clearance: list[Scalar] = []
    for i in range(lay.max_obstacles):
        o = lay.off_discs + DISC_FIELDS * i
        cx = p[o] + p[o + 2] * t_s
        cy = p[o + 1] + p[o + 3] * t_s
        s = disc_signed_distance(px, py, cx, cy, p[o + 4], 0.1 * prm.dist_floor_m, _OPS)
        cost = cost + prm.w_obstacle * p[o + 5] * _inverse(s, prm, p[o + 6])
        clearance.append((px - cx) ** 2 + (py - cy) ** 2 - p[o + 4] ** 2)
    for i in range(lay.max_static):
        o = lay.off_static + lay.shape_fields * i
        s = polygon_signed_distance(px, py, _planes(p, o, lay.max_planes), beta, _OPS)
        active = p[o + 3 * lay.max_planes]
        cost = cost + prm.w_obstacle * active * _inverse(s, prm)
        clearance.append(s)
    for i in range(lay.max_traps):
        o = lay.off_traps + lay.shape_fields * i
        s = polygon_signed_distance(px, py, _planes(p, o, lay.max_planes), beta, _OPS)
        active = p[o + 3 * lay.max_planes]
        cost = cost + prm.w_trap * active * _inverse(s, prm)
        clearance.append(s)
    return cost, clearance


def build_ocp(prm: MpcParams, bounds: UnicycleParams, lay: OcpLayout, solver: str) -> CasadiOcp:
    """Build the NLP of eq. (3) and its solver once (fatrop or ipopt)."""
    n, dt = lay.steps, lay.dt_s
    p = ca.SX.sym("p", lay.n_params)
    xs = [ca.SX.sym(f"x{k}", 3) for k in range(n + 1)]
    us = [ca.SX.sym(f"u{k}", 2) for k in range(n)]
    target = p[lay.off_target : lay.off_target + 2]
    w: list[Scalar] = []
    g: list[Scalar] = []
    lbg: list[float] = []
    ubg: list[float] = []
    ng: list[int] = []
    cost: Scalar = 0.0
    for k in range(n + 1):
        w.append(xs[k])
        rows: list[Scalar] = []
        lo: list[float] = []
        hi: list[float] = []
        if k < n:
            w.append(us[k])
            g.append(xs[k + 1] - unicycle_step(xs[k], us[k], dt))
            lbg += [0.0] * 3
            ubg += [0.0] * 3
            e = xs[k][0:2] - target
            cost = cost + dt * (
                prm.q_position * ca.sumsqr(e) + prm.r_v * us[k][0] ** 2 + prm.r_w * us[k][1] ** 2
            )
            rows.append(us[k])
            lo += [-bounds.v_max_mps, -bounds.w_max_radps]
            hi += [bounds.v_max_mps, bounds.w_max_radps]
        if k == 0:
            rows.append(xs[0] - p[0:3])
            lo += [0.0] * 3
            hi += [0.0] * 3
        else:
            pen, clear = _penalties(xs[k], k * dt, p, lay, prm)
            cost = cost + dt * pen
            o = lay.off_workspace  # hard arena bounds on the centre (relaxed to contain x_0)
            rows += [xs[k][0] - p[o], p[o + 2] - xs[k][0], xs[k][1] - p[o + 1],
                     p[o + 3] - xs[k][1]]
            lo += [0.0] * 4
            hi += [ca.inf] * 4
            if prm.hard_clearance:
                rows += clear
                lo += [0.0] * len(clear)
                hi += [ca.inf] * len(clear)
        if k == n:
            e = xs[n][0:2] - target
            cost = cost + prm.q_terminal * ca.sumsqr(e)
            terminal = _terminal_rows(xs[n], p, lay)
            rows += terminal
            lo += [-ca.inf] * len(terminal)
            hi += [0.0] * len(terminal)
        g += rows
        lbg += lo
        ubg += hi
        ng.append(sum(int(r.shape[0]) for r in rows))
    nlp = {"x": ca.vertcat(*w), "f": cost, "g": ca.vertcat(*g), "p": p}
    fn = ca.nlpsol(f"mpc_{solver}", solver, nlp, _solver_options(prm, solver, n, ng))
    return CasadiOcp(solver, fn, np.asarray(lbg), np.asarray(ubg), int(nlp["x"].shape[0]))


def _terminal_rows(xn: Scalar, p: Scalar, lay: OcpLayout) -> list[Scalar]:
    """The terminal set of eq. (3): ``a . x_N <= b`` for every half-plane (rows ``<= 0``).

    With the terminal flag (the parameter after the planes) at 0, :data:`BIG_M` relaxes
    every row: no terminal constraint.
    """
    o = lay.off_terminal
    relax = BIG_M * (1.0 - p[o + 3 * lay.max_planes])
    return [ax * xn[0] + ay * xn[1] - b - relax for ax, ay, b in _planes(p, o, lay.max_planes)]


def _solver_options(prm: MpcParams, solver: str, n: int, ng: list[int]) -> dict[str, Any]:
    """``nlpsol`` options: fatrop with the stage structure (``ng`` rows per stage), or ipopt."""
    opts: dict[str, Any] = {"print_time": False, "verbose": False}
    if prm.jit:
        # Opt-in: compile the NLP callbacks to C (needs a C compiler; takes seconds). CasADi
        # writes a transient C file into the working directory and removes it after.
        opts.update({"jit": True, "compiler": "shell",
                     "jit_name": "ltlfleet_mpc_jit",
                     "jit_options": {"flags": ["-O1"], "verbose": False}})
    if solver == "fatrop":
        opts.update({
            "structure_detection": "manual", "N": n, "nx": [3] * (n + 1),
            "nu": [2] * n + [0], "ng": ng,
            "fatrop": {"print_level": 0, "max_iter": prm.max_iter, "tol": 1e-6,
                       "mu_init": prm.mu_init},
        })
    elif solver == "ipopt":
        opts.update({"ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": prm.max_iter, "tol": 1e-6,
        }})
    else:
        raise ValueError(f"unknown solver {solver!r}")
    return opts


def solve_ocp(ocp: CasadiOcp, params: NDArray[np.float64], w0: NDArray[np.float64]) -> RawSolution:
    """One NLP solve; solver exceptions become an unsuccessful RawSolution, never a raise."""
    try:
        res = ocp.function(x0=w0, p=params, lbg=ocp.lbg, ubg=ocp.ubg)
        stats = ocp.function.stats()
    except RuntimeError as exc:  # casadi raises RuntimeError on evaluation failures
        return RawSolution(np.full(ocp.n_w, np.nan), float("nan"), False, str(exc), 0)
    wv = np.asarray(res["x"], dtype=np.float64).ravel()
    cost = float(res["f"])
    ok = bool(stats.get("success", False)) and bool(np.all(np.isfinite(wv)))
    iters = int(stats.get("iter_count", 0) or 0)
    return RawSolution(wv, cost, ok, str(stats.get("return_status", "")), iters)
