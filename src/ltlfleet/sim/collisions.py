"""Distances and collisions at one tick, for all robots at once (numpy).

A *collision* is a footprint overlap: two robots closer than the sum of their radii,
a robot and a person closer than the sum of theirs, or a robot whose footprint
touches a static obstacle (an obstacle shape or a blocked region), or whose centre
leaves the workspace bounds (a footprint may overhang the boundary: the arena's edge
is a line on the floor, not a wall). :func:`step_geometry` computes every distance the
simulator needs in one pass -- the same matrices serve sensing, collision checks and the report's
minimum distances -- so a tick costs a few vector operations, not N^2 Python calls.

Distances are centre to centre between robots and people, and centre to boundary
for obstacles (0 inside).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ltlfleet.geometry import Box, Point, Shape, distance_point_shape
from ltlfleet.sim.sensing import pairwise_distances
from ltlfleet.world import Workspace

__all__ = [
    "CLOSING_EPS_MPS",
    "ObstacleField",
    "StepGeometry",
    "closing_speeds",
    "obstacle_closing_speeds",
    "obstacle_field",
    "step_geometry",
]

CLOSING_EPS_MPS = 1e-3  # a robot closes on something when its closing speed exceeds this
_PROBE_S = 1e-3  # time step of the finite difference along a robot's own velocity

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, slots=True, eq=False)
class ObstacleField:
    """Static obstacles as arrays: boxes vectorised, other shapes kept as shapes."""

    boxes: FloatArray  # (K, 4): xmin, ymin, xmax, ymax
    others: tuple[Shape, ...]
    bounds: Box

    @property
    def empty(self) -> bool:
        return self.boxes.shape[0] == 0 and not self.others

    def distances(self, xy: FloatArray) -> FloatArray:
        """Distance from each point to the nearest obstacle (inf without obstacles)."""
        n = xy.shape[0]
        out = np.full(n, np.inf)
        if self.boxes.shape[0]:
            x = xy[:, 0:1]
            y = xy[:, 1:2]
            b = self.boxes
            dx = np.maximum(np.maximum(b[None, :, 0] - x, 0.0), x - b[None, :, 2])
            dy = np.maximum(np.maximum(b[None, :, 1] - y, 0.0), y - b[None, :, 3])
            out = np.minimum(out, np.hypot(dx, dy).min(axis=1))
        for shape in self.others:
            d = np.array(
                [distance_point_shape(Point(float(px), float(py)), shape) for px, py in xy]
            )
            out = np.minimum(out, d)
        return out

    def outside_bounds(self, xy: FloatArray, radii: FloatArray) -> BoolArray:
        """Whether each footprint pokes out of the workspace bounds."""
        b = self.bounds
        out: BoolArray = (
            (xy[:, 0] - radii < b.xmin_m)
            | (xy[:, 0] + radii > b.xmax_m)
            | (xy[:, 1] - radii < b.ymin_m)
            | (xy[:, 1] + radii > b.ymax_m)
        )
        return out

    def inside_margin(self, xy: FloatArray) -> FloatArray:
        """Distance from each point to the workspace bounds, negative outside them."""
        b = self.bounds
        x, y = xy[:, 0], xy[:, 1]
        out: FloatArray = np.minimum(
            np.minimum(x - b.xmin_m, b.xmax_m - x), np.minimum(y - b.ymin_m, b.ymax_m - y)
        )
        return out


def closing_speeds(xy: FloatArray, vel: FloatArray, other_xy: FloatArray) -> FloatArray:
    """(N, M): how fast robot i's *own* velocity closes on point j (m/s, negative: away).

    The component of ``vel[i]`` along the unit vector from ``xy[i]`` to ``other_xy[j]``;
    0 where the two coincide. The other body's motion plays no part: this is what decides
    whether robot i is at fault in a contact (docs/report.md).
    """
    d = other_xy[None, :, :] - xy[:, None, :]
    norm = np.hypot(d[..., 0], d[..., 1])
    dot = (d * vel[:, None, :]).sum(axis=2)
    out: FloatArray = np.divide(dot, norm, out=np.zeros_like(dot), where=norm > 0)
    return out


def obstacle_closing_speeds(
    field: ObstacleField, xy: FloatArray, vel: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """How fast each robot's own velocity closes on static obstacles and on the bounds.

    Rates of decrease (m/s) of the distance to the nearest obstacle and of the margin
    inside the workspace bounds along ``vel``, by a short finite difference.
    """
    ahead = xy + vel * _PROBE_S
    to_obstacle = (field.distances(xy) - field.distances(ahead)) / _PROBE_S
    to_obstacle = np.nan_to_num(to_obstacle, nan=0.0, posinf=0.0, neginf=0.0)
    to_bounds = (field.inside_margin(xy) - field.inside_margin(ahead)) / _PROBE_S
    return to_obstacle, to_bounds


def obstacle_field(workspace: Workspace) -> ObstacleField:
    """The static obstacles of a workspace: its obstacle shapes and blocked regions."""
    shapes: list[Shape] = list(workspace.obstacles)
    shapes += [workspace.regions[i].shape for i in sorted(workspace.blocked)]
    boxes = [(s.xmin_m, s.ymin_m, s.xmax_m, s.ymax_m) for s in shapes if isinstance(s, Box)]
    others = tuple(s for s in shapes if not isinstance(s, Box))
    arr = np.array(boxes, dtype=np.float64).reshape(-1, 4)
    arr.setflags(write=False)
    return ObstacleField(arr, others, workspace.bounds)


@dataclass(frozen=True, slots=True, eq=False)
class StepGeometry:
    """Distances and overlaps at one tick.

    ``robot_dist`` (N, N) with inf on the diagonal, ``person_dist`` (N, P),
    ``obstacle_dist`` (N,); the ``*_contact`` arrays say which footprints overlap.
    """

    robot_dist: FloatArray
    person_dist: FloatArray
    obstacle_dist: FloatArray
    robot_contact: BoolArray
    person_contact: BoolArray
    obstacle_contact: BoolArray


def step_geometry(
    robot_xy: FloatArray,
    robot_radii: FloatArray,
    person_xy: FloatArray,
    person_radii: FloatArray,
    obstacles: ObstacleField,
) -> StepGeometry:
    """All distances and footprint overlaps for one tick."""
    rd = pairwise_distances(robot_xy, robot_xy)
    np.fill_diagonal(rd, np.inf)
    pd = pairwise_distances(robot_xy, person_xy)
    od = obstacles.distances(robot_xy)
    r_contact = rd < (robot_radii[:, None] + robot_radii[None, :])
    p_contact = pd < (robot_radii[:, None] + person_radii[None, :])
    o_contact = (od < robot_radii) | obstacles.outside_bounds(robot_xy, np.zeros_like(robot_radii))
    return StepGeometry(rd, pd, od, r_contact, p_contact, o_contact)
