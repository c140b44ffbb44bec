"""The data of one MPC solve (eq. (3)): what the robot senses and where it must go.

Everything here is plain immutable data; :mod:`ltlfleet.control.mpc.controller` turns it into the
numeric parameter vector of the solver built once per robot.

Shapes enter the optimal control problem as convex sets of outward half-planes
``a . p <= b`` with unit normals. A non-convex polygon is replaced by its convex hull, which
is conservative for both obstacles and trap regions (the robot keeps further away).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import NDArray

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Box, MovingDisc, Point, Polygon, Pose, Shape

HalfPlaneRow = tuple[float, float, float]



@dataclass(frozen=True, slots=True)
class MpcProblem:
    """One instance of eq. (3).

    ``target`` is the point tracked by the quadratic cost (``X_des`` as a point, usually the
    centre of the next region of the plan); ``target_region`` (optional) is the region the
    terminal state is asked to lie in when it is reachable within the horizon. ``moving``
    holds the sensed robots and people (O_obs(t)), ``static`` the known obstacles (O),
    ``traps`` the regions of the robot's current trap set (G_i). ``workspace`` keeps the
    predicted positions inside the arena (soft). ``robot_radius_m`` inflates the
    obstacles (discs and shapes), so distances are measured from the robot's centre.
    ``robots`` lists the discs whose 1/dist penalty vanishes at ``robot_influence_m``
    instead of ``influence_m`` (comm-free: the sensed robots not in the way to the
    target; docs/mpc.md, cost), ``beside`` those cut off at ``crossing_influence_m``
    instead (comm-free: robots beside the way, which wait for this one, drive away or
    stand clear of it).
    """

    target: Point
    target_region: Shape | None = None
    moving: tuple[MovingDisc, ...] = ()
    static: tuple[Shape, ...] = ()
    traps: tuple[Shape, ...] = ()
    workspace: Box | None = None
    robot_radius_m: float = 0.0
    robots: frozenset[int] = frozenset()  # indices into ``moving`` of the sensed robots
    beside: frozenset[int] = frozenset()  # indices into ``moving``; overrides ``robots``


@dataclass(frozen=True, slots=True)
class MpcWarmStart:
    """A guess of the optimal trajectory: states (N+1, 3) and inputs (N, 2), read-only."""

    states: NDArray[np.float64]
    inputs: NDArray[np.float64]

    def __post_init__(self) -> None:
        self.states.setflags(write=False)
        self.inputs.setflags(write=False)


class MpcStatus(Enum):
    """Outcome of a solve; anything but SOLVED* means the command is a safe stop."""

    SOLVED = "solved"
    SOLVED_SOFT_TERMINAL = "solved-soft-terminal"
    SOLVED_FALLBACK = "solved-fallback-solver"
    FAILED = "failed"
    INVALID_INPUT = "invalid-input"

    @property
    def ok(self) -> bool:
        return self in (MpcStatus.SOLVED, MpcStatus.SOLVED_SOFT_TERMINAL,
                        MpcStatus.SOLVED_FALLBACK)


@dataclass(frozen=True, slots=True)
class MpcResult:
    """The command to apply now, the predicted trajectory, and how the solve went.

    Solve time is deliberately absent: the pure core reads no clock; measure it at the
    edge (runtime, benchmark). ``warm`` is the shifted solution to pass to the next solve.
    ``penetration_m`` is how deep the predicted footprint enters an obstacle or trap
    (0 when the prediction is clear).
    """

    command: Command
    status: MpcStatus
    predicted: tuple[Pose, ...] = ()
    inputs: tuple[Command, ...] = ()
    iterations: int = 0
    cost: float = math.nan
    terminal_enforced: bool = False
    message: str = ""
    penetration_m: float = 0.0
    warm: MpcWarmStart | None = field(default=None, compare=False)


def _convex_hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Andrew's monotone chain, counter-clockwise, without collinear points."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def halfplanes(shape: Shape, *, inflate_m: float = 0.0) -> tuple[HalfPlaneRow, ...]:
    """Outward unit half-planes ``(a_x, a_y, b)`` of the shape's convex hull, pushed out by
    ``inflate_m``.

    >>> halfplanes(Box(0.0, 0.0, 1.0, 2.0))
    ((1.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 2.0), (0.0, -1.0, 0.0))
    """
    if isinstance(shape, Box):
        return (
            (1.0, 0.0, shape.xmax_m + inflate_m),
            (-1.0, 0.0, -shape.xmin_m + inflate_m),
            (0.0, 1.0, shape.ymax_m + inflate_m),
            (0.0, -1.0, -shape.ymin_m + inflate_m),
        )
    assert isinstance(shape, Polygon)
    hull = _convex_hull([(p.x_m, p.y_m) for p in shape.points])
    rows: list[HalfPlaneRow] = []
    for (x0, y0), (x1, y1) in zip(hull, hull[1:] + hull[:1], strict=True):
        ex, ey = x1 - x0, y1 - y0
        length = math.hypot(ex, ey)
        ax, ay = ey / length, -ex / length  # outward normal of a CCW hull edge
        rows.append((ax, ay, ax * x0 + ay * y0 + inflate_m))
    return tuple(rows)


def shape_distance(p: Point, shape: Shape) -> float:
    """Exact Euclidean distance from a point to a shape's convex hull (0 inside)."""
    rows = halfplanes(shape)
    if all(ax * p.x_m + ay * p.y_m <= b for ax, ay, b in rows):
        return 0.0
    if isinstance(shape, Box):
        dx = max(shape.xmin_m - p.x_m, 0.0, p.x_m - shape.xmax_m)
        dy = max(shape.ymin_m - p.y_m, 0.0, p.y_m - shape.ymax_m)
        return math.hypot(dx, dy)
    hull = _convex_hull([(q.x_m, q.y_m) for q in shape.points])
    best = math.inf
    for (x0, y0), (x1, y1) in zip(hull, hull[1:] + hull[:1], strict=True):
        ex, ey = x1 - x0, y1 - y0
        t = max(0.0, min(1.0, ((p.x_m - x0) * ex + (p.y_m - y0) * ey) / (ex * ex + ey * ey)))
        best = min(best, math.hypot(p.x_m - x0 - t * ex, p.y_m - y0 - t * ey))
    return best
