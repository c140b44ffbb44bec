"""The communication-free model predictive controller of the paper's eq. (3).

Build once per robot with :func:`build_mpc` (this compiles the CasADi NLP for a fixed
number of obstacle, static-shape and trap slots), then call
``solver.solve(state, problem, warm) -> MpcResult`` every tick. The solve never raises on
numerical trouble: a failed or invalid solve returns the safe stop ``Command(0, 0)`` with
the status recorded, so the runtime can log an event.

Order of attempts per tick: the primary solver (fatrop by default) with the terminal
constraint ``xi(T) in X_des`` when X_des is reachable within the horizon
(``dist <= reach_fraction * v_max * T``); if that fails, the same solver with only the
terminal cost; if that fails and ``fallback_ipopt`` is set, IPOPT with the terminal cost.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ltlfleet.control.mpc import casadi_ocp
from ltlfleet.control.mpc.checks import penetration_m, restart_guesses, tracking_guess
from ltlfleet.control.mpc.layout import (
    OcpLayout,
    clip_guess_to_workspace,
    pack_parameters,
)
from ltlfleet.control.mpc.problem import (
    MpcProblem,
    MpcResult,
    MpcStatus,
    MpcWarmStart,
    shape_distance,
)
from ltlfleet.dynamics import Command, UnicycleParams, saturate
from ltlfleet.errors import SolverError
from ltlfleet.geometry import MovingDisc, Pose, wrap_angle
from ltlfleet.world.config import MpcParams

__all__ = [
    "MovingDisc",
    "MpcProblem",
    "MpcResult",
    "MpcSolver",
    "MpcStatus",
    "MpcWarmStart",
    "build_mpc",
]


@dataclass(frozen=True, slots=True)
class MpcSolver:
    """A built MPC for one robot: parameters, input bounds, slot layout and NLP solvers."""

    params: MpcParams
    bounds: UnicycleParams
    layout: OcpLayout
    primary: Any  # casadi_ocp.CasadiOcp
    fallback: Any | None  # casadi_ocp.CasadiOcp for IPOPT, or None

    def solve(
        self, state: Pose, problem: MpcProblem, warm: MpcWarmStart | None
    ) -> MpcResult:
        """Solve eq. (3) from ``state``; never raises on numerical failure."""
        return solve(self, state, problem, warm)


def build_mpc(
    params: MpcParams,
    bounds: UnicycleParams,
    *,
    max_obstacles: int = 4,
    max_static: int = 4,
    max_traps: int = 8,
) -> MpcSolver:
    """Compile the NLP (and the IPOPT fallback) for fixed slot counts; call once per robot."""
    if min(max_obstacles, max_static, max_traps) < 0:
        raise ValueError("slot counts must be non-negative")
    layout = OcpLayout(
        steps=params.steps,
        dt_s=params.horizon_s / params.steps,
        max_obstacles=max_obstacles,
        max_static=max_static,
        max_traps=max_traps,
        max_planes=params.max_planes,
    )
    primary = casadi_ocp.build_ocp(params, bounds, layout, params.solver)
    fallback = None
    if params.fallback_ipopt and params.solver != "ipopt":
        fallback = casadi_ocp.build_ocp(params, bounds, layout, "ipopt")
    return MpcSolver(params, bounds, layout, primary, fallback)


def _finite_problem(state: Pose, problem: MpcProblem) -> bool:
    nums = [state.x_m, state.y_m, state.theta_rad, problem.target.x_m, problem.target.y_m,
            problem.robot_radius_m]
    for d in problem.moving:
        nums += [d.x_m, d.y_m, d.vx_mps, d.vy_mps, d.radius_m]
    return all(math.isfinite(v) for v in nums)


def _initial_guess(
    layout: OcpLayout, state: Pose, warm: MpcWarmStart | None
) -> NDArray[np.float64]:
    """Interleave a (warm) trajectory into w; the first state is replaced by the actual one."""
    n = layout.steps
    if warm is not None and warm.states.shape == (n + 1, 3) and warm.inputs.shape == (n, 2) \
            and np.all(np.isfinite(warm.states)) and np.all(np.isfinite(warm.inputs)):
        xs = np.array(warm.states, dtype=np.float64)
        us = np.array(warm.inputs, dtype=np.float64)
        # Keep headings continuous with the measured one (the warm start may be unwrapped).
        shift = state.theta_rad - xs[0, 2]
        xs[:, 2] += math.remainder(shift, 2 * math.pi)
        xs[0] = (state.x_m, state.y_m, state.theta_rad)
    else:
        xs = np.tile([state.x_m, state.y_m, state.theta_rad], (n + 1, 1))
        us = np.zeros((n, 2))
    w = np.empty(5 * n + 3)
    for k in range(n):
        w[5 * k : 5 * k + 3] = xs[k]
        w[5 * k + 3 : 5 * k + 5] = us[k]
    w[5 * n :] = xs[n]
    return w


def _split(layout: OcpLayout, w: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    n = layout.steps
    xs = np.vstack([w[5 * k : 5 * k + 3] for k in range(n + 1)])
    us = np.vstack([w[5 * k + 3 : 5 * k + 5] for k in range(n)])
    return xs, us


def _shifted(xs: NDArray[np.float64], us: NDArray[np.float64]) -> MpcWarmStart:
    """The solution moved one step ahead, for the next tick's initial guess."""
    xs2 = np.vstack([xs[1:], xs[-1:]])
    us2 = np.vstack([us[1:], us[-1:]])
    return MpcWarmStart(xs2, us2)


def terminal_reachable(params: MpcParams, bounds: UnicycleParams, state: Pose,
                       problem: MpcProblem) -> bool:
    """Whether xi(T) in X_des is asked as a hard constraint: X_des close enough.

    A cheap sufficient-looking test: the distance to X_des (plus the terminal margin) must
    be covered at ``reach_fraction * v_max`` in the time left after turning towards the
    region's centre (forwards or backwards, whichever needs less turning) at ``w_max``.
    """
    region = problem.target_region
    if region is None:
        return False
    d = shape_distance(state.point, region) + params.terminal_margin_m
    if d <= params.terminal_margin_m:
        return True
    c = region.centre
    err = abs(wrap_angle(math.atan2(c.y_m - state.y_m, c.x_m - state.x_m) - state.theta_rad))
    turn_s = min(err, math.pi - err) / bounds.w_max_radps
    return d <= params.reach_fraction * bounds.v_max_mps * (params.horizon_s - turn_s)


def _stop(status: MpcStatus, message: str) -> MpcResult:
    return MpcResult(command=Command(0.0, 0.0), status=status, message=message)


def solve(
    solver: MpcSolver, state: Pose, problem: MpcProblem, warm: MpcWarmStart | None
) -> MpcResult:
    """Solve eq. (3) once (see the module docstring for the order of attempts)."""
    if not _finite_problem(state, problem):
        return _stop(MpcStatus.INVALID_INPUT, "non-finite state or obstacle")
    prm = solver.params
    reach = terminal_reachable(prm, solver.bounds, state, problem)
    attempts: list[tuple[Any, bool, MpcStatus]] = []
    if reach:
        attempts.append((solver.primary, True, MpcStatus.SOLVED))
    attempts.append((solver.primary, False,
                     MpcStatus.SOLVED_SOFT_TERMINAL if reach else MpcStatus.SOLVED))
    if solver.fallback is not None:
        attempts.append((solver.fallback, False, MpcStatus.SOLVED_FALLBACK))
    if warm is None:
        lay = solver.layout
        warm = MpcWarmStart(*tracking_guess(state, problem.target.x_m, problem.target.y_m,
                                            lay.steps, lay.dt_s, solver.bounds))
    w0 = _initial_guess(solver.layout, state, warm)
    messages: list[str] = []
    iterations = 0
    for ocp, terminal_on, ok_status in attempts:
        try:
            p = _pack(solver, state, problem, terminal_on)
        except SolverError as exc:
            return _stop(MpcStatus.INVALID_INPUT, str(exc))
        if not np.all(np.isfinite(p)):
            return _stop(MpcStatus.INVALID_INPUT, "non-finite shape parameters")
        raw = casadi_ocp.solve_ocp(ocp, p, clip_guess_to_workspace(solver.layout, p, w0))
        iterations += raw.iterations
        if not raw.success:
            messages.append(f"{ocp.solver_name}: {raw.status}")
            continue
        best = _Candidate.of(solver, raw, problem, terminal_on, ok_status)
        if best.depth_m > 0.0 and prm.restarts:
            best, extra = _restart(solver, state, problem, best)
            iterations += extra
        return best.result(solver, iterations, "; ".join(messages))
    return MpcResult(command=Command(0.0, 0.0), status=MpcStatus.FAILED, iterations=iterations,
                     message="; ".join(messages))


def _pack(solver: MpcSolver, state: Pose, problem: MpcProblem, terminal_on: bool
          ) -> NDArray[np.float64]:
    prm = solver.params
    return pack_parameters(
        solver.layout, state, problem, terminal_on=terminal_on,
        clearance_m=prm.clearance_m, trap_margin_m=prm.trap_margin_m,
        terminal_margin_m=prm.terminal_margin_m, workspace_margin_m=prm.workspace_margin_m,
        influence_m=prm.influence_m, robot_influence_m=prm.robot_influence_m,
        crossing_influence_m=prm.crossing_influence_m,
    )


@dataclass(frozen=True, slots=True)
class _Candidate:
    """A successful solve with its predicted penetration into obstacles and traps."""

    raw: casadi_ocp.RawSolution
    depth_m: float
    terminal_on: bool
    status: MpcStatus

    @staticmethod
    def of(solver: MpcSolver, raw: casadi_ocp.RawSolution, problem: MpcProblem,
           terminal_on: bool, status: MpcStatus) -> _Candidate:
        xs, _ = _split(solver.layout, raw.w)
        depth = penetration_m(xs, solver.layout.dt_s, problem)
        return _Candidate(raw, depth if depth > 1e-3 else 0.0, terminal_on, status)

    def key(self) -> tuple[float, float]:
        return (self.depth_m, self.raw.cost)

    def result(self, solver: MpcSolver, iterations: int, message: str) -> MpcResult:
        xs, us = _split(solver.layout, self.raw.w)
        cmd = saturate(Command(float(us[0, 0]), float(us[0, 1])), solver.bounds)
        predicted = tuple(Pose(float(x), float(y), wrap_angle(float(t))) for x, y, t in xs)
        inputs = tuple(Command(float(v), float(om)) for v, om in us)
        return MpcResult(
            command=cmd, status=self.status, predicted=predicted, inputs=inputs,
            iterations=iterations, cost=self.raw.cost, terminal_enforced=self.terminal_on,
            message=message, warm=_shifted(xs, us), penetration_m=self.depth_m,
        )


def _restart(solver: MpcSolver, state: Pose, problem: MpcProblem, best: _Candidate
             ) -> tuple[_Candidate, int]:
    """Re-solve from stop / back-off / swerve guesses, in that order, until a prediction
    is clear; keep the least penetrating, then cheapest, solution (with the terminal cost
    only, the least constrained problem)."""
    lay = solver.layout
    p = _pack(solver, state, problem, False)
    iterations = 0
    for xs, us in restart_guesses(state, lay.steps, lay.dt_s, solver.bounds):
        w0 = _initial_guess(lay, state, MpcWarmStart(xs, us))
        raw = casadi_ocp.solve_ocp(solver.primary, p, clip_guess_to_workspace(lay, p, w0))
        iterations += raw.iterations
        if not raw.success:
            continue
        cand = _Candidate.of(solver, raw, problem, False, best.status)
        if cand.key() < best.key():
            best = cand
        if best.depth_m == 0.0:
            break  # the guesses are in order of preference: the first clear one wins
    return best, iterations
