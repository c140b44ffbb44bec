"""The fixed parameter layout of the MPC solver, and packing a problem into it (numpy).

The structure of the optimal control problem (horizon, number of obstacle, static-shape
and trap slots, half-planes per shape) is fixed when the solver is built; every tick only
the numeric parameter vector changes. Unused slots are padded with inactive, far-away
dummies (weight 0), so the cost does not depend on them at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ltlfleet.control.mpc.problem import HalfPlaneRow, MpcProblem, halfplanes
from ltlfleet.errors import SolverError
from ltlfleet.geometry import Pose, Shape

FAR_M = 1.0e3
# A padding half-plane: 0 * x + 0 * y - FAR <= 0 always holds and never wins a smooth max.
_PAD_PLANE: HalfPlaneRow = (0.0, 0.0, FAR_M)
# A dummy shape: its only live half-plane says "the shape is FAR metres away".
_DUMMY_PLANE: HalfPlaneRow = (0.0, 0.0, -FAR_M)

RELAX_ROOM_M = 0.02
EDGE_M = 0.005  # a relaxed arena bound never lets the centre closer than this to the edge
DISC_FIELDS = 7  # cx, cy, vx, vy, radius, active, 1/influence (0: no cut-off)
WORKSPACE_FIELDS = 5  # xmin, ymin, xmax, ymax, active


@dataclass(frozen=True, slots=True)
class OcpLayout:
    """Sizes and offsets of the parameter vector ``p`` of the built solver."""

    steps: int
    dt_s: float
    max_obstacles: int
    max_static: int
    max_traps: int
    max_planes: int

    @property
    def shape_fields(self) -> int:
        return 3 * self.max_planes + 1

    @property
    def off_x0(self) -> int:
        return 0

    @property
    def off_target(self) -> int:
        return 3

    @property
    def off_terminal(self) -> int:
        return 5

    @property
    def off_workspace(self) -> int:
        return self.off_terminal + 3 * self.max_planes + 1

    @property
    def off_discs(self) -> int:
        return self.off_workspace + WORKSPACE_FIELDS

    @property
    def off_static(self) -> int:
        return self.off_discs + DISC_FIELDS * self.max_obstacles

    @property
    def off_traps(self) -> int:
        return self.off_static + self.shape_fields * self.max_static

    @property
    def n_params(self) -> int:
        return self.off_traps + self.shape_fields * self.max_traps


def _planes_block(rows: tuple[HalfPlaneRow, ...], max_planes: int, what: str) -> list[float]:
    if len(rows) > max_planes:
        raise SolverError(f"{what} has {len(rows)} edges; the MPC was built for {max_planes}")
    padded = list(rows) + [_PAD_PLANE] * (max_planes - len(rows))
    return [c for row in padded for c in row]


def pack_parameters(
    layout: OcpLayout,
    state: Pose,
    problem: MpcProblem,
    *,
    terminal_on: bool,
    clearance_m: float,
    trap_margin_m: float,
    terminal_margin_m: float,
    workspace_margin_m: float = 0.05,
    influence_m: float = 0.0,
    robot_influence_m: float = 0.0,
    crossing_influence_m: float = 0.0,
) -> NDArray[np.float64]:
    """The parameter vector for one solve; raises SolverError if a slot count is exceeded.

    ``influence_m`` (people) and ``robot_influence_m`` (discs listed in
    ``problem.robots``) and ``crossing_influence_m`` (``problem.beside``) set where each
    disc's 1/dist penalty is cut off (0: never).
    """
    k = layout.max_planes
    p: list[float] = [state.x_m, state.y_m, state.theta_rad]
    p += [problem.target.x_m, problem.target.y_m]
    if problem.target_region is not None:
        p += _planes_block(
            halfplanes(problem.target_region, inflate_m=-terminal_margin_m), k, "X_des"
        )
    else:
        p += _planes_block((), k, "X_des")
    p.append(1.0 if (terminal_on and problem.target_region is not None) else 0.0)
    ws = problem.workspace
    if ws is not None:
        # The centre stays workspace_margin_m inside the arena; the bounds are widened
        # to contain the current position, so standing still is always feasible.
        m = workspace_margin_m
        p += [_relaxed_low(ws.xmin_m, m, state.x_m), _relaxed_low(ws.ymin_m, m, state.y_m),
              -_relaxed_low(-ws.xmax_m, m, -state.x_m), -_relaxed_low(-ws.ymax_m, m, -state.y_m),
              1.0]
    else:
        p += [-FAR_M, -FAR_M, FAR_M, FAR_M, 0.0]
    if len(problem.moving) > layout.max_obstacles:
        raise SolverError(
            f"{len(problem.moving)} moving obstacles; the MPC has {layout.max_obstacles} slots"
        )
    for j, d in enumerate(problem.moving):
        radius = d.radius_m + problem.robot_radius_m + clearance_m
        reach = (crossing_influence_m if j in problem.beside
                 else robot_influence_m if j in problem.robots else influence_m)
        p += [d.x_m, d.y_m, d.vx_mps, d.vy_mps, radius, 1.0, _cut(reach)]
    for i in range(layout.max_obstacles - len(problem.moving)):
        p += [FAR_M + 10.0 * i, FAR_M, 0.0, 0.0, 0.0, 0.0, 0.0]
    p += _shapes_block(problem.static, layout.max_static, k,
                       problem.robot_radius_m + clearance_m, "static obstacle")
    p += _shapes_block(problem.traps, layout.max_traps, k, trap_margin_m, "trap region")
    out = np.asarray(p, dtype=np.float64)
    assert out.shape == (layout.n_params,)
    return out


def _cut(influence_m: float) -> float:
    """The penalty offset ``1 / influence`` of a disc (0 without a cut-off)."""
    return 1.0 / influence_m if influence_m > 0.0 else 0.0


def _shapes_block(
    shapes: tuple[Shape, ...], slots: int, k: int, inflate_m: float, what: str
) -> list[float]:
    if len(shapes) > slots:
        raise SolverError(f"{len(shapes)} {what}s; the MPC was built for {slots}")
    out: list[float] = []
    for shape in shapes:
        out += _planes_block(halfplanes(shape, inflate_m=inflate_m), k, what)
        out.append(1.0)
    for _ in range(slots - len(shapes)):
        out += _planes_block((_DUMMY_PLANE,), k, what)
        out.append(0.0)
    return out


def _relaxed_low(edge_m: float, margin_m: float, x0_m: float) -> float:
    """The lower arena bound on the predicted centre, given the current centre ``x0_m``.

    ``edge + margin`` if the robot is that far inside; otherwise relaxed to contain
    ``x0`` with ``RELAX_ROOM_M`` of room (so that the interior-point iterates do not start
    on the bound) -- but never beyond ``edge + EDGE_M`` while the robot is inside the
    arena. Relaxing by a fixed room below the *current* position each tick would let the
    robot creep out of the arena 2 cm per tick (seen while passing in a 1 m corridor).
    """
    inner = edge_m + margin_m
    relaxed = x0_m - RELAX_ROOM_M
    if relaxed >= inner:
        return inner
    if x0_m >= edge_m + EDGE_M:
        return min(inner, max(relaxed, edge_m + EDGE_M))
    return relaxed


def clip_guess_to_workspace(
    layout: OcpLayout, params: NDArray[np.float64], w0: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Move the initial guess's positions (stages >= 1) strictly inside the arena bounds."""
    o = layout.off_workspace
    if params[o + 4] == 0.0:
        return w0
    xmin, ymin, xmax, ymax = (float(v) for v in params[o : o + 4])
    eps = min(1e-3, (xmax - xmin) / 4, (ymax - ymin) / 4)
    out = w0.copy()
    for k in range(1, layout.steps + 1):
        out[5 * k] = min(max(out[5 * k], xmin + eps), xmax - eps)
        out[5 * k + 1] = min(max(out[5 * k + 1], ymin + eps), ymax - eps)
    return out
