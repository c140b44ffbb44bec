"""ORCA for one disc robot (van den Berg, Guy, Lin, Manocha 2011) and its unicycle form.

The one module that imports ``pyrvo`` (PyPI, extra ``baselines``), lazily: ``import
ltlfleet`` never loads it. docs/baselines.md describes the ``orca`` strategy built on it.

* :class:`OrcaSolver` -- a pyrvo simulator holding the static obstacles (obstacle shapes,
  blocked regions and, optionally, the workspace boundary), built once per robot. Each
  :meth:`OrcaSolver.solve` puts the robot and the bodies it senses in as agents, runs one
  ORCA step and reads back the robot's new velocity and its ORCA half-planes. Nothing is
  carried from one call to the next, so a call is a function of its arguments.
* :func:`unicycle_command` -- the ORCA velocity as unicycle inputs: turn toward it, drive
  forward at ``|u| cos(err)`` (never backward), and, with ``clip_to_lines``, clip that speed
  into the interval of forward speeds whose velocity along the heading keeps every ORCA
  half-plane (when that interval is empty the unclipped speed is used).
* :func:`preferred_velocity` and :func:`perturbation` -- the velocity the robot would take
  alone (toward its waypoint, slowing down near it) and the small seeded random vector that
  breaks exactly symmetric cases (two robots head-on on one line).

Conventions of pyrvo (RVO2): obstacles are polygons with vertices counter-clockwise, a
polygon that encloses the agents (the workspace boundary) clockwise; an ORCA line is a
point and a direction in velocity space, the permitted velocities lie on its left.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ltlfleet.dynamics import Command, UnicycleParams, speed_window
from ltlfleet.errors import MissingExtraError
from ltlfleet.geometry import Point, Pose, wrap_angle
from ltlfleet.world import Workspace
from ltlfleet.world.config import NominalParams, OrcaParams

__all__ = [
    "HalfPlane",
    "OrcaBody",
    "OrcaResult",
    "OrcaSolver",
    "Vec",
    "import_pyrvo",
    "least_violating_speed",
    "obstacle_polygons",
    "orca_step",
    "perturbation",
    "preferred_velocity",
    "speed_interval",
    "unicycle_command",
]

Vec = tuple[float, float]
Polygon2 = tuple[Vec, ...]

_EPS = 1e-9


def import_pyrvo() -> Any:
    """The ``pyrvo`` module, or :class:`MissingExtraError` naming the extra to install."""
    try:
        import pyrvo
    except ImportError:
        raise MissingExtraError("pyrvo", "baselines") from None
    return pyrvo


@dataclass(frozen=True, slots=True)
class OrcaBody:
    """Another body as ORCA sees it: centre, velocity (world frame) and radius."""

    position: Vec
    velocity: Vec
    radius_m: float


@dataclass(frozen=True, slots=True)
class HalfPlane:
    """An ORCA constraint in velocity space: the permitted velocities ``v`` lie on the left
    of the line through ``point`` along ``direction`` (``det(direction, v - point) >= 0``)."""

    point: Vec
    direction: Vec

    def slack(self, v: Vec) -> float:
        """How far inside (>= 0) or outside (< 0) the half-plane ``v`` lies, m/s."""
        d, p = self.direction, self.point
        return d[0] * (v[1] - p[1]) - d[1] * (v[0] - p[0])


@dataclass(frozen=True, slots=True)
class OrcaResult:
    """The robot's new ORCA velocity and the half-planes it was chosen in."""

    velocity: Vec
    lines: tuple[HalfPlane, ...]


def _ccw(points: Sequence[Point]) -> Polygon2:
    pts = [(p.x_m, p.y_m) for p in points]
    area2 = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1], strict=True))
    return tuple(pts if area2 > 0 else reversed(pts))


def obstacle_polygons(workspace: Workspace, *, boundary: bool) -> tuple[Polygon2, ...]:
    """The workspace's static obstacles as pyrvo polygons (counter-clockwise): obstacle
    shapes, then blocked regions, then -- with ``boundary`` -- the bounds box, clockwise.

    >>> from ltlfleet.world.grid import grid_workspace
    >>> ws = grid_workspace(1, 2, 1.0)
    >>> obstacle_polygons(ws, boundary=True)[-1]
    ((0.0, 1.0), (2.0, 1.0), (2.0, 0.0), (0.0, 0.0))
    """
    shapes = list(workspace.obstacles) + [workspace.regions[i].shape
                                          for i in sorted(workspace.blocked)]  # fmt: skip
    out = [_ccw(s.vertices()) for s in shapes]
    if boundary:
        out.append(tuple(reversed(_ccw(workspace.bounds.vertices()))))
    return tuple(out)


class OrcaSolver:
    """ORCA for one robot among sensed bodies and fixed obstacles, through pyrvo.

    Built once per robot; every :meth:`solve` runs a fresh pyrvo simulator (the
    obstacles, then the robot as agent 0, then the other bodies), so the answer depends on
    its arguments only. A fresh one, not one reused with ``clear_agents``: pyrvo 0.4.3's
    agent k-d tree keeps the cleared agents (it only grows), so a reused simulator reads
    freed agents.
    """

    def __init__(self, polygons: Sequence[Polygon2], params: OrcaParams, dt_s: float) -> None:
        self._pyrvo = import_pyrvo()
        self.params = params
        self.dt_s = dt_s
        self.polygons = tuple(polygons)

    def _simulator(self) -> Any:
        sim = self._pyrvo.RVOSimulator()
        sim.set_time_step(self.dt_s)
        for poly in self.polygons:
            sim.add_obstacle(poly)
        sim.process_obstacles()
        return sim

    def solve(
        self,
        position: Vec,
        velocity: Vec,
        preferred: Vec,
        *,
        radius_m: float,
        max_speed_mps: float,
        others: Sequence[OrcaBody],
    ) -> OrcaResult:
        """The robot's ORCA velocity (|u| <= ``max_speed_mps``) and its ORCA half-planes.

        ``radius_m`` is the robot's radius as ORCA sees it (margin included); every other
        body keeps its own velocity (pyrvo computes one for it too; it is not read).
        """
        p, sim = self.params, self._simulator()
        args = (p.neighbour_distance_m, p.max_neighbours, p.time_horizon_s,
                p.time_horizon_obstacles_s)  # fmt: skip
        sim.add_agent(position, *args, radius_m, max_speed_mps, velocity)
        sim.set_agent_pref_velocity(0, preferred)
        for body in others:
            fast = max(max_speed_mps, math.hypot(*body.velocity))
            k = sim.add_agent(body.position, *args, body.radius_m, fast, body.velocity)
            sim.set_agent_pref_velocity(k, body.velocity)
        sim.do_step()
        u = sim.get_agent_velocity(0).to_tuple()
        lines = []
        for i in range(sim.get_agent_num_orca_lines(0)):
            direction, point = sim.get_agent_orca_line(0, i)
            lines.append(HalfPlane((float(point[0]), float(point[1])),
                                   (float(direction[0]), float(direction[1]))))  # fmt: skip
        return OrcaResult((float(u[0]), float(u[1])), tuple(lines))


def preferred_velocity(
    pose: Pose, target: Point, *, speed_mps: float, arrive_radius_m: float,
    slow_radius_m: float,
) -> Vec:  # fmt: skip
    """Toward ``target`` at ``speed_mps``, ramping down inside ``slow_radius_m``; zero
    within ``arrive_radius_m`` (the nominal controller's stopping rule).

    >>> preferred_velocity(Pose(0, 0), Point(2, 0), speed_mps=0.35, arrive_radius_m=0.15,
    ...                    slow_radius_m=0.3)
    (0.35, 0.0)
    """
    dx, dy = target.x_m - pose.x_m, target.y_m - pose.y_m
    dist = math.hypot(dx, dy)
    if dist <= arrive_radius_m:
        return (0.0, 0.0)
    speed = speed_mps * min(1.0, dist / slow_radius_m)
    return (speed * dx / dist, speed * dy / dist)


def perturbation(seed: int, index: int, tick: int, size_mps: float) -> Vec:
    """A random velocity of length at most ``size_mps``, a function of (seed, robot index,
    tick) alone: the same run perturbs the same way, whatever order robots decide in.

    >>> perturbation(1, 0, 5, 0.01) == perturbation(1, 0, 5, 0.01)
    True
    """
    if size_mps <= 0.0:
        return (0.0, 0.0)
    rng = np.random.default_rng([seed, index, tick])
    angle, frac = rng.uniform(0.0, 2.0 * math.pi), rng.uniform(0.0, 1.0)
    return (size_mps * frac * math.cos(angle), size_mps * frac * math.sin(angle))


def speed_interval(
    lines: Sequence[HalfPlane], heading: Vec, lo: float = 0.0, hi: float = math.inf
) -> tuple[float, float] | None:
    """The speeds ``s`` in ``[lo, hi]`` with ``s * heading`` inside every half-plane, or None.

    >>> speed_interval([HalfPlane((0.2, 0.0), (0.0, 1.0))], (1.0, 0.0))  # v_x <= 0.2
    (0.0, 0.2)
    """
    for line in lines:
        (dx, dy), (px, py) = line.direction, line.point
        a = dx * heading[1] - dy * heading[0]  # slack(s h) = s a - b
        b = dx * py - dy * px
        if abs(a) < _EPS:
            if b > _EPS:
                return None
        elif a > 0:
            lo = max(lo, b / a)
        else:
            hi = min(hi, b / a)
    if lo > hi + _EPS:
        return None
    return (lo, max(lo, hi))  # an interval shorter than rounding is one speed


def unicycle_command(
    pose: Pose,
    orca: OrcaResult,
    *,
    bounds: UnicycleParams,
    last_v_mps: float,
    dt_s: float,
    heading_gain: float,
    clip_to_lines: bool = True,
) -> Command:
    """The ORCA velocity ``u`` as unicycle inputs (docs/baselines.md, the conversion).

    Turn rate ``heading_gain * err`` (clipped to ``w_max``), ``err`` the angle from the
    heading to ``u``; speed ``|u| cos(err)`` along the heading, at least 0, within ``v_max``
    and the acceleration window. With ``clip_to_lines`` the speed is clipped into those
    that keep every ORCA half-plane (:func:`speed_interval`); when there are none, the
    least violating one is taken (:func:`least_violating_speed`).

    >>> r = OrcaResult((0.3, 0.0), ())
    >>> unicycle_command(Pose(0, 0, 0), r, bounds=UnicycleParams(), last_v_mps=0.0,
    ...                  dt_s=0.1, heading_gain=1.5)
    Command(v_mps=0.3, w_radps=0.0)
    """
    ux, uy = orca.velocity
    speed = math.hypot(ux, uy)
    err = 0.0 if speed < 1e-6 else wrap_angle(math.atan2(uy, ux) - pose.theta_rad)
    w_max = bounds.w_max_radps
    w = min(w_max, max(-w_max, heading_gain * err))
    lo, hi = speed_window(last_v_mps, bounds, dt_s)
    lo, hi = max(lo, 0.0), min(hi, bounds.v_max_mps)
    v = min(hi, max(lo, speed * math.cos(err)))
    if clip_to_lines and orca.lines:
        heading = (math.cos(pose.theta_rad), math.sin(pose.theta_rad))
        feasible = speed_interval(orca.lines, heading, lo, hi)
        if feasible is not None:
            v = min(feasible[1], max(feasible[0], v))
        else:
            v = least_violating_speed(orca.lines, heading, lo, hi)
    return Command(v, w)


def orca_step(
    solver: OrcaSolver,
    pose: Pose,
    target: Point,
    *,
    virtual_velocity: Vec,
    last_v_mps: float,
    others: Sequence[OrcaBody],
    radius_m: float,
    bounds: UnicycleParams,
    nominal: NominalParams,
    dt_s: float,
    noise: Vec = (0.0, 0.0),
) -> tuple[Command, Vec]:
    """One ORCA decision of a unicycle robot: its command and its new virtual velocity.

    The preferred velocity points at ``target`` (:func:`preferred_velocity` with the
    nominal controller's radii), plus ``noise`` (:func:`perturbation`) unless the robot has
    arrived. ORCA sees the robot as a holonomic disc of radius ``radius_m`` plus
    ``radius_margin_m`` whose current velocity is ``virtual_velocity``: the ORCA velocity it
    chose last tick, which the unicycle tracks (as in NH-ORCA, Alonso-Mora et al. 2010),
    rather than the executed ``v (cos th, sin th)``, with which a robot that stops to turn
    freezes in a crowd; the margin covers the tracking error. The others are as sensed.
    When ORCA's velocity is slower than ``deadlock_speed_mps`` while the preferred one is
    not (a deadlock: the permitted velocities form a cone pointing away from the goal),
    ORCA is solved again with the preferred velocity turned 90 degrees to the right.
    """
    p = solver.params
    pref = preferred_velocity(pose, target, speed_mps=bounds.v_max_mps,
                              arrive_radius_m=nominal.arrive_radius_m,
                              slow_radius_m=nominal.slow_radius_m)  # fmt: skip
    if pref != (0.0, 0.0):
        pref = (pref[0] + noise[0], pref[1] + noise[1])
    def solve(preferred: Vec) -> OrcaResult:
        return solver.solve(
            (pose.x_m, pose.y_m), virtual_velocity, preferred,
            radius_m=radius_m + p.radius_margin_m, max_speed_mps=bounds.v_max_mps,
            others=others,
        )  # fmt: skip

    result = solve(pref)
    stuck = math.hypot(*result.velocity) < p.deadlock_speed_mps
    if stuck and math.hypot(*pref) > 2.0 * p.deadlock_speed_mps:
        result = solve((pref[1], -pref[0]))  # the right-hand rule
    cmd = unicycle_command(
        pose, result, bounds=bounds, last_v_mps=last_v_mps, dt_s=dt_s,
        heading_gain=p.heading_gain, clip_to_lines=p.clip_to_lines,
    )  # fmt: skip
    return cmd, result.velocity


def least_violating_speed(
    lines: Sequence[HalfPlane], heading: Vec, lo: float, hi: float
) -> float:
    """The speed in ``[lo, hi]`` whose velocity along ``heading`` violates the ORCA
    half-planes least (maximises the smallest slack; the lowest such speed on a tie).

    >>> lines = [HalfPlane((0.2, 0.0), (0.0, 1.0)), HalfPlane((0.3, 0.0), (0.0, -1.0))]
    >>> round(least_violating_speed(lines, (1.0, 0.0), 0.0, 0.35), 6)  # v<=0.2 and v>=0.3
    0.25
    """
    coef = [(ln.direction[0] * heading[1] - ln.direction[1] * heading[0],
             ln.direction[0] * ln.point[1] - ln.direction[1] * ln.point[0])
            for ln in lines]  # fmt: skip  # slack(s) = s a - b
    cands = {lo, hi}
    for i, (a1, b1) in enumerate(coef):
        for a2, b2 in coef[i + 1 :]:
            if abs(a1 - a2) > _EPS:
                s = (b1 - b2) / (a1 - a2)
                if lo < s < hi:
                    cands.add(s)
    return max(sorted(cands), key=lambda s: min(s * a - b for a, b in coef))
