"""Limited-range sensing: a robot sees other robots and people only inside B(p_i, R_i).

A detection is a :class:`SensedDisc` -- what a range sensor with tracking gives: the
disc's kind, identity, centre, planar velocity and radius. A body is sensed when its
centre lies within the robot's sensing radius (the paper's R_i = 0.8 m).

:func:`pairwise_distances` and :func:`detections_from_distances` do the work for all
robots at once with numpy (one distance matrix per tick), so that sensing costs
O(N^2) vector operations rather than O(N^2) Python calls.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
import numpy.typing as npt

from ltlfleet.geometry import MovingDisc, Point

if TYPE_CHECKING:
    from ltlfleet.sim.world import SimModel, WorldState

__all__ = [
    "Detections",
    "SensedDisc",
    "detections_for_all",
    "detections_from_distances",
    "pairwise_distances",
    "sense",
]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class SensedDisc:
    """A sensed robot or person: centre, velocity (m/s, world frame) and radius."""

    kind: Literal["robot", "person"]
    name: str
    position: Point
    vx_mps: float
    vy_mps: float
    radius_m: float

    @property
    def disc(self) -> MovingDisc:
        """This body as the moving disc the geometry and the controllers take."""
        return MovingDisc(self.position.x_m, self.position.y_m, self.radius_m, self.vx_mps,
                          self.vy_mps)  # fmt: skip


@dataclass(frozen=True, slots=True)
class Detections:
    """Everything one robot senses in one tick, nearest first."""

    robots: tuple[SensedDisc, ...]
    people: tuple[SensedDisc, ...]


EMPTY = Detections((), ())


def pairwise_distances(a_xy: FloatArray, b_xy: FloatArray) -> FloatArray:
    """Centre distances, shape (len(a), len(b))."""
    if a_xy.shape[0] == 0 or b_xy.shape[0] == 0:
        return np.zeros((a_xy.shape[0], b_xy.shape[0]))
    diff = a_xy[:, None, :] - b_xy[None, :, :]
    out: FloatArray = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
    return out


def _discs(
    kind: Literal["robot", "person"],
    idx: npt.NDArray[np.intp],
    names: tuple[str, ...],
    xy: FloatArray,
    vel: FloatArray,
    radii: FloatArray,
) -> tuple[SensedDisc, ...]:
    return tuple(
        SensedDisc(
            kind,
            names[j],
            Point(float(xy[j, 0]), float(xy[j, 1])),
            float(vel[j, 0]),
            float(vel[j, 1]),
            float(radii[j]),
        )
        for j in idx
    )


def detections_from_distances(
    i: int,
    sensing_radius_m: float,
    robot_dist: FloatArray,
    people_dist: FloatArray,
    robots: tuple[tuple[str, ...], FloatArray, FloatArray, FloatArray],
    people: tuple[tuple[str, ...], FloatArray, FloatArray, FloatArray],
) -> Detections:
    """Detections of robot ``i`` from precomputed distance rows.

    ``robots`` and ``people`` are ``(names, xy, velocity, radii)`` arrays for every
    body; ``robot_dist[i]`` and ``people_dist[i]`` are robot ``i``'s distance rows.
    Robot ``i`` never senses itself.
    """
    row = robot_dist[i]
    hits = np.nonzero(row <= sensing_radius_m)[0]
    hits = hits[hits != i]
    r_found: tuple[SensedDisc, ...] = ()
    if hits.size:
        hits = hits[np.argsort(row[hits], kind="stable")]
        r_found = _discs("robot", hits, *robots)
    p_found: tuple[SensedDisc, ...] = ()
    if people_dist.shape[1]:
        prow = people_dist[i]
        phits = np.nonzero(prow <= sensing_radius_m)[0]
        if phits.size:
            phits = phits[np.argsort(prow[phits], kind="stable")]
            p_found = _discs("person", phits, *people)
    if not r_found and not p_found:
        return EMPTY
    return Detections(r_found, p_found)


def detections_for_all(
    sensing_radii_m: FloatArray,
    robot_dist: FloatArray,
    people_dist: FloatArray,
    robots: tuple[tuple[str, ...], FloatArray, FloatArray, FloatArray],
    people: tuple[tuple[str, ...], FloatArray, FloatArray, FloatArray],
) -> list[Detections]:
    """Detections of every robot at once; robots that sense nothing share ``EMPTY``.

    Same result as calling :func:`detections_from_distances` for each robot, but the
    range test is one vector comparison, so a sparse fleet costs little per robot.
    ``robot_dist`` must hold inf on its diagonal.
    """
    n = robot_dist.shape[0]
    r = sensing_radii_m[:, None]
    seen = (robot_dist <= r).any(axis=1)
    if people_dist.shape[1]:
        seen |= (people_dist <= r).any(axis=1)
    out = [EMPTY] * n
    for i in np.nonzero(seen)[0]:
        out[i] = detections_from_distances(
            int(i), float(sensing_radii_m[i]), robot_dist, people_dist, robots, people
        )
    return out


def sense(world: WorldState, model: SimModel, robot: int) -> Detections:
    """What robot ``robot`` senses in ``world``: others and people inside its radius.

    A convenience for one robot (tests, tools); the runner senses everyone at once
    with :func:`detections_for_all`.
    """
    rxy = world.robot_xy()
    pxy = world.person_xy()
    rd = pairwise_distances(rxy, rxy)
    np.fill_diagonal(rd, np.inf)
    pd = pairwise_distances(rxy, pxy)
    return detections_from_distances(
        robot,
        model.robots[robot].sensing_radius_m,
        rd,
        pd,
        (model.robot_names, rxy, world.robot_velocity(), model.robot_radii),
        (model.person_names, pxy, world.person_velocity(), model.person_radii),
    )
