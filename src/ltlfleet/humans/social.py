"""The social-force pedestrian model: people who steer to goals and avoid what they see.

After Helbing & Molnár, "Social force model for pedestrian dynamics", Phys. Rev. E 51,
4282 (1995), with their *elliptical* specification of the repulsion (in the
relative-velocity form of Johansson, Helbing & Shukla, Adv. Complex Syst. 10, 271,
2007) and the anisotropic weight of Helbing, Farkas & Vicsek, "Simulating dynamical
features of escape panic", Nature 407, 487 (2000), without the latter's body (contact)
forces. Per unit mass, person i feels

* a **driving** force ``(v0 * e_i - v_i) / tau`` toward its goal (desired speed
  ``v0``, unit direction ``e_i`` to the goal, relaxation time ``tau``);
* from every other person and every robot j a **repulsion**
  ``A * exp((r_i + r_j - b) / B) * w(phi)`` along ``grad b``, where ``b`` is the
  semi-minor axis of the ellipse through i with foci at j and at j moved by
  ``y = (v_j - v_i) * anticipation_s`` (:func:`_semi_minor`), so a body closing in
  is avoided early; ``w(phi) = lam + (1 - lam) (1 + cos phi) / 2`` with ``phi`` the
  angle between i's direction of motion and the direction to j: what lies ahead counts
  fully, what lies behind by ``lam``. One ``A, B`` pair for people, another for robots
  (people see robots in this model);
* from every static obstacle and each side of the workspace boundary a **wall**
  repulsion ``A_w * exp((r_i - d_iW) / B_w)`` away from the nearest point W;
* a share ``side_bias`` of each frontal repulsion turned to i's right (the
  pass-on-the-right convention) and a small seeded **fluctuation** (Helbing & Molnár's
  fluctuation term, standard deviation ``noise_mps2``): both break the exact symmetry
  of a head-on encounter (without them, two people on one line push each other
  straight back and stop face to face).

The velocity is integrated by explicit Euler and capped at ``speed_max_mps`` (1.3 v0 by
default, as in the 1995 paper). This module computes the force and the capped
velocity only; goals, pauses and the projection that keeps a person out of obstacles
and inside the bounds are in :mod:`ltlfleet.humans.walkers`. Plain floats, not numpy:
with 3-8 bodies per person the vector version was four times slower.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ltlfleet.geometry import Box, MovingDisc, Point, Shape

__all__ = ["SocialForce", "Surroundings", "social_acceleration", "social_velocity"]


@dataclass(frozen=True, slots=True)
class SocialForce:
    """A social-force pedestrian from ``start`` inside ``bounds``, outside ``obstacles``.

    ``goals`` are visited in order (cycling if ``loop``); with none, goals are drawn
    uniformly in the free workspace like :class:`~ltlfleet.humans.walkers.GoalSeeking`'s.
    A goal not reached within ``patience_s`` is given up (a person stuck behind an
    obstacle or a standing crowd picks the next one).
    """

    start: Point
    bounds: Box
    goals: tuple[Point, ...] = ()
    obstacles: tuple[Shape, ...] = ()
    speed_mps: float = 0.5
    speed_max_mps: float | None = None
    relaxation_s: float = 0.5
    people_strength_mps2: float = 2.0
    people_range_m: float = 0.3
    robot_strength_mps2: float = 3.0
    robot_range_m: float = 0.4
    wall_strength_mps2: float = 3.0
    wall_range_m: float = 0.15
    anisotropy: float = 0.35
    anticipation_s: float = 2.0
    side_bias: float = 0.2
    noise_mps2: float = 0.05
    goal_tolerance_m: float = 0.2
    patience_s: float = 60.0
    pause_s: float = 1.0
    loop: bool = True
    start_s: float = 0.0

    def __post_init__(self) -> None:
        positive = (self.speed_mps, self.relaxation_s, self.people_range_m,
                    self.robot_range_m, self.wall_range_m, self.goal_tolerance_m,
                    self.patience_s)  # fmt: skip
        if any(not x > 0 for x in positive):
            raise ValueError("social force: speeds, times and ranges must be positive")
        if min(self.people_strength_mps2, self.robot_strength_mps2,
               self.wall_strength_mps2, self.noise_mps2, self.pause_s) < 0:  # fmt: skip
            raise ValueError("social force: strengths, noise and pause must be >= 0")
        if self.anticipation_s < 0 or self.side_bias < 0:
            raise ValueError("social force: anticipation_s and side_bias must be >= 0")
        if not 0.0 <= self.anisotropy <= 1.0:
            raise ValueError("social force: anisotropy must lie in [0, 1]")
        if self.speed_max_mps is not None and self.speed_max_mps < self.speed_mps:
            raise ValueError("social force: speed_max_mps must be at least speed_mps")

    @property
    def cap_mps(self) -> float:
        return 1.3 * self.speed_mps if self.speed_max_mps is None else self.speed_max_mps


@dataclass(frozen=True, slots=True)
class Surroundings:
    """What a person sees at one tick: the other people and the robots, as moving discs."""

    people: tuple[MovingDisc, ...] = ()
    robots: tuple[MovingDisc, ...] = ()


def _closest_point(p: Point, shape: Shape) -> Point:
    """The point of ``shape``'s boundary (or of a box's closure) nearest to ``p``."""
    if isinstance(shape, Box):
        return Point(min(max(p.x_m, shape.xmin_m), shape.xmax_m),
                     min(max(p.y_m, shape.ymin_m), shape.ymax_m))  # fmt: skip
    best, best_d = shape.points[0], math.inf
    pts = shape.points
    for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
        dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
        ll = dx * dx + dy * dy
        t = 0.0 if ll == 0 else ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / ll
        t = min(1.0, max(0.0, t))
        q = Point(a.x_m + t * dx, a.y_m + t * dy)
        d = p.distance_to(q)
        if d < best_d:
            best, best_d = q, d
    return best


def _semi_minor(r: tuple[float, float], y: tuple[float, float]) -> tuple[float, float, float]:
    """The elliptical specification's ``b`` and its gradient with respect to ``r``.

    ``2 b = sqrt((|r| + |r - y|)^2 - |y|^2)``: the semi-minor axis of the ellipse with
    foci at the other's position and that position moved by ``y``, through our centre.
    With ``y = 0`` it is the plain distance ``|r|`` (the circular specification).
    """
    d1 = math.hypot(*r)
    ry = (r[0] - y[0], r[1] - y[1])
    d2 = math.hypot(*ry)
    b = 0.5 * math.sqrt(max((d1 + d2) ** 2 - (y[0] ** 2 + y[1] ** 2), 0.0))
    if b < 1e-9 or d1 < 1e-9 or d2 < 1e-9:
        return b, 0.0, 0.0
    k = (d1 + d2) / (4.0 * b)
    return b, k * (r[0] / d1 + ry[0] / d2), k * (r[1] / d1 + ry[1] / d2)


def _repulsion(
    p: Point, v: tuple[float, float], heading: tuple[float, float], radius: float,
    other: MovingDisc, strength: float, rng_m: float, spec: SocialForce,
) -> tuple[float, float]:  # fmt: skip
    r = (p.x_m - other.x_m, p.y_m - other.y_m)
    d = math.hypot(*r)
    if d < 1e-9 or strength == 0.0:
        return 0.0, 0.0
    t = spec.anticipation_s
    y = ((other.vx_mps - v[0]) * t, (other.vy_mps - v[1]) * t)
    b, gx, gy = _semi_minor(r, y)
    cos_phi = -(heading[0] * r[0] + heading[1] * r[1]) / d  # motion vs. direction to j
    lam = spec.anisotropy
    w = lam + (1.0 - lam) * (1.0 + cos_phi) / 2.0
    f = strength * math.exp((radius + other.radius_m - b) / rng_m) * w
    side = spec.side_bias * f * max(cos_phi, 0.0)  # to our right, for what is ahead
    return f * gx + side * heading[1], f * gy - side * heading[0]


def _walls(p: Point, radius: float, spec: SocialForce) -> tuple[float, float]:
    b = spec.bounds
    sides = (Point(b.xmin_m, p.y_m), Point(b.xmax_m, p.y_m),
             Point(p.x_m, b.ymin_m), Point(p.x_m, b.ymax_m))  # fmt: skip
    fx = fy = 0.0
    for w in sides + tuple(_closest_point(p, o) for o in spec.obstacles):
        dx, dy = p.x_m - w.x_m, p.y_m - w.y_m
        d = math.hypot(dx, dy)
        if d < 1e-9:
            continue
        f = spec.wall_strength_mps2 * math.exp((radius - d) / spec.wall_range_m)
        fx, fy = fx + f * dx / d, fy + f * dy / d
    return fx, fy


def social_acceleration(
    p: Point, v: tuple[float, float], goal: Point | None, radius: float,
    spec: SocialForce, seen: Surroundings,
) -> tuple[float, float]:  # fmt: skip
    """The deterministic social force per unit mass on a person at ``p`` moving at ``v``
    (no goal: the driving force brings the person to a stop)."""
    ex = ey = 0.0
    if goal is not None:
        gx, gy = goal.x_m - p.x_m, goal.y_m - p.y_m
        g = math.hypot(gx, gy)
        if g > 1e-9:
            ex, ey = gx / g, gy / g
    ax = (spec.speed_mps * ex - v[0]) / spec.relaxation_s
    ay = (spec.speed_mps * ey - v[1]) / spec.relaxation_s
    speed = math.hypot(*v)
    heading = (v[0] / speed, v[1] / speed) if speed > 1e-6 else (ex, ey)
    for group, a, b in ((seen.people, spec.people_strength_mps2, spec.people_range_m),
                        (seen.robots, spec.robot_strength_mps2, spec.robot_range_m)):  # fmt: skip
        for other in group:
            fx, fy = _repulsion(p, v, heading, radius, other, a, b, spec)
            ax, ay = ax + fx, ay + fy
    wx, wy = _walls(p, radius, spec)
    return ax + wx, ay + wy


def social_velocity(
    p: Point, v: tuple[float, float], goal: Point | None, radius: float,
    spec: SocialForce, seen: Surroundings, dt_s: float, rng: np.random.Generator,
) -> tuple[float, float]:  # fmt: skip
    """The velocity ``dt_s`` later: force plus fluctuation, Euler step, speed cap."""
    ax, ay = social_acceleration(p, v, goal, radius, spec, seen)
    if spec.noise_mps2 > 0.0:
        nx, ny = rng.normal(0.0, spec.noise_mps2, size=2)
        ax, ay = ax + float(nx), ay + float(ny)
    vx, vy = v[0] + ax * dt_s, v[1] + ay * dt_s
    s = math.hypot(vx, vy)
    cap = spec.cap_mps
    if s > cap:
        vx, vy = vx * cap / s, vy * cap / s
    return vx, vy
