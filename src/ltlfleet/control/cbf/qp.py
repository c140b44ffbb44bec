"""The CBF quadratic programme, solved with OSQP (the one module that imports ``osqp``).

    minimise   (u - u_nom)^T W (u - u_nom),   W = diag(weight_v, weight_w)
    subject to a_j . u >= b_j                  (every barrier row, see barriers.py)
               v_lo <= v <= v_hi,  |w| <= w_max (input and acceleration bounds)

The problem has a fixed shape per robot (:func:`~ltlfleet.control.cbf.barriers.n_rows`
barrier slots plus the two bounds), so :func:`build_qp` sets OSQP up once and
:meth:`CbfQp.solve` only updates the data (``q``, ``A`` values, ``l``, ``u``) and
solves warm-started from the last solution. The solver object is the only mutable
state; it is owned by one robot's strategy and touched in a fixed order, so a run
stays reproducible.

A solution is accepted only when OSQP reports it solved and it satisfies every row
and bound to ``_FEAS_TOL``; anything else (primal infeasible, iteration cap, an
inaccurate answer) is a failure the caller handles (the ``cbf`` strategy brakes).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ltlfleet.control.cbf.barriers import Barriers
from ltlfleet.dynamics import Command
from ltlfleet.errors import ScenarioError
from ltlfleet.world.config import CbfParams

__all__ = ["CbfQp", "QpResult", "build_qp"]

FloatArray = npt.NDArray[np.float64]
_INF = 1e30  # OSQP's infinity
_FEAS_TOL = 1e-6


@dataclass(frozen=True, slots=True)
class QpResult:
    """The filtered command (None when the QP failed), OSQP's status and iterations."""

    command: Command | None
    status: str
    iterations: int


def _osqp() -> Any:
    try:
        return importlib.import_module("osqp")
    except ModuleNotFoundError:
        raise ScenarioError(
            "the cbf strategy needs the OSQP solver: pip install 'ltlfleet[baselines]'"
        ) from None


class CbfQp:
    """One robot's OSQP problem; build it with :func:`build_qp`."""

    def __init__(self, rows: int, params: CbfParams) -> None:
        osqp = _osqp()
        sparse = importlib.import_module("scipy.sparse")
        self.rows = rows
        self._w = np.array([params.weight_v, params.weight_w])
        dense = np.ones((rows + 2, 2))
        dense[rows, 1] = dense[rows + 1, 0] = 0.0  # the bounds rows: identity
        a = sparse.csc_matrix(dense)
        a.sort_indices()
        # data order (CSC): column 0 = barrier rows' v, the v bound; column 1 = rows' w, w bound
        self._solver = osqp.OSQP()
        self._solver.setup(
            P=sparse.csc_matrix(np.diag(2.0 * self._w)), q=np.zeros(2), A=a,
            l=np.full(rows + 2, -_INF), u=np.full(rows + 2, _INF), verbose=False,
            warm_starting=True, polishing=False, eps_abs=params.eps, eps_rel=params.eps,
            max_iter=params.max_iter,
        )  # fmt: skip
        self._solved = osqp.SolverStatus.OSQP_SOLVED

    def solve(
        self, rows: Barriers, u_nom: Command, v_range: tuple[float, float], w_max: float
    ) -> QpResult:
        """The command closest to ``u_nom`` (in W) that keeps every row and bound."""
        n = self.rows
        if rows.a.shape != (n, 2):
            raise ValueError(f"expected {n} barrier rows, got {rows.a.shape[0]}")
        data = np.concatenate([rows.a[:, 0], [1.0], rows.a[:, 1], [1.0]])
        lo = np.concatenate([np.maximum(rows.b, -_INF), [v_range[0], -w_max]])
        hi = np.concatenate([np.full(n, _INF), [v_range[1], w_max]])
        nom = np.array([u_nom.v_mps, u_nom.w_radps])
        self._solver.update(q=-2.0 * self._w * nom, Ax=data, l=lo, u=hi)
        res = self._solver.solve(raise_error=False)
        status, iters = str(res.info.status), int(res.info.iter)
        if res.info.status_val != self._solved or res.x is None:
            return QpResult(None, status, iters)
        x = np.asarray(res.x, dtype=np.float64)
        if not np.isfinite(x).all() or (rows.a @ x < rows.b - _FEAS_TOL).any():
            return QpResult(None, f"{status} (rows violated)", iters)
        v = float(np.clip(x[0], v_range[0], v_range[1]))  # within eps of the box already
        w = float(np.clip(x[1], -w_max, w_max))
        if abs(v - x[0]) > _FEAS_TOL or abs(w - x[1]) > _FEAS_TOL:
            return QpResult(None, f"{status} (bounds violated)", iters)
        return QpResult(Command(v, w), status, iters)


def build_qp(rows: int, params: CbfParams) -> CbfQp:
    """Set up one robot's QP for ``rows`` barrier slots (osqp imported here, lazily)."""
    return CbfQp(rows, params)
