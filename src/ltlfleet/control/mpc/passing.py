"""Which point the MPC tracks when a disc is in the way: the right-hand passing rule.

Eq. (3) tracks X_des, a region; *which* point of it is tracked is a design choice. The
centre is the natural one, but it makes two robots meeting head-on on one line a
symmetric standoff: each predicts the other driving into it, each backs off, both come
back at the same time, forever (and, with the hard terminal condition, each is asked to
end its horizon inside the region the other one occupies). Offsetting the tracked centre
sideways is not enough: the offset is bounded by the region, and the pull of the
terminal condition still points through the other robot.

The rule here is the road rule: when a sensed disc is *in the way* -- ahead of the robot
towards X_des, and laterally closer to that way than a passing distance -- the tracked
point becomes a *passing point* beside the disc, on the robot's right: at the disc's
position along the way, a passing distance to the right of the disc. Every robot
applying the same rule moves to its own right, so two robots meeting head-on pass each
other left shoulder to left shoulder, without communicating. While passing, the
terminal condition ``xi(T) in X_des`` is not asked (the terminal cost pulls towards the
passing point instead); once the disc is beside or behind, the centre of X_des is
tracked again.

The passing point is clamped into the arena and discarded (the centre is kept) if it
falls inside a static obstacle or a trap region, each grown by the robot's footprint --
the MPC's trap and obstacle penalties are not weakened, so passing never aims the robot
into a trap. ``band_m`` asks more room than that (comm-free asks it of a robot that was
not passing last tick: the point moves with the robot, and at a bare threshold the
rule flipped every tick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ltlfleet.control.mpc.problem import shape_distance
from ltlfleet.geometry import Box, MovingDisc, Point, Pose, Shape

__all__ = ["PassingRule", "in_the_way", "passing_point"]


@dataclass(frozen=True, slots=True)
class PassingRule:
    """Sizes of the passing rule.

    ``gap_m`` is added to the sum of the two radii (plus ``clearance_m``) to give the
    passing distance: the lateral offset between the centres aimed for while passing.
    ``margin_m`` keeps the passing point this far inside the arena (the arena's edge is a
    line on the floor: only the centre must stay inside, the footprint may overhang).
    """

    robot_radius_m: float
    clearance_m: float = 0.05
    gap_m: float = 0.3
    margin_m: float = 0.1


def _pass_distance(rule: PassingRule, disc: MovingDisc) -> float:
    return disc.radius_m + rule.robot_radius_m + rule.clearance_m + rule.gap_m


def in_the_way(
    pose: Pose, goal: Point, moving: tuple[MovingDisc, ...], rule: PassingRule
) -> tuple[MovingDisc, float, float] | None:
    """The nearest disc ahead (towards ``goal``) laterally closer to the way than its
    passing distance, with its (along, lateral) coordinates; ``None`` if there is none.

    Lateral coordinates are positive to the right of the way. A disc beyond the goal
    (further along than the goal plus its passing distance) is not in the way.
    """
    dx, dy = goal.x_m - pose.x_m, goal.y_m - pose.y_m
    dist = math.hypot(dx, dy)
    if dist < 1e-9:
        return None
    ux, uy = dx / dist, dy / dist
    best: tuple[MovingDisc, float, float] | None = None
    for d in moving:
        rx, ry = d.x_m - pose.x_m, d.y_m - pose.y_m
        along = rx * ux + ry * uy
        lateral = rx * uy - ry * ux  # right-hand normal (uy, -ux)
        reach = _pass_distance(rule, d)
        if along <= 0.0 or abs(lateral) >= reach or along > dist + reach:
            continue
        if best is None or along < best[1]:
            best = (d, along, lateral)
    return best


def _blocked(p: Point, shapes: tuple[Shape, ...], radius_m: float) -> bool:
    return any(shape_distance(p, s) <= radius_m for s in shapes)


def passing_point(
    pose: Pose, goal: Point, moving: tuple[MovingDisc, ...], rule: PassingRule, *,
    workspace: Box | None = None, static: tuple[Shape, ...] = (), traps: tuple[Shape, ...] = (),
    band_m: float = 0.0,
) -> Point | None:
    """The point to track instead of ``goal`` while passing a disc in the way, or
    ``None`` when nothing is in the way (or the passing point is not admissible).

    The point lies beside the disc (same coordinate along the way), a passing distance
    to the right of it, clamped into ``workspace`` shrunk by ``margin_m``; it is rejected
    if it is within the footprint (plus ``band_m``) of a static shape or a trap region.
    """
    found = in_the_way(pose, goal, moving, rule)
    if found is None:
        return None
    disc, along, lateral = found
    dx, dy = goal.x_m - pose.x_m, goal.y_m - pose.y_m
    dist = math.hypot(dx, dy)
    ux, uy = dx / dist, dy / dist
    side = lateral + _pass_distance(rule, disc)  # our lateral target: right of the disc
    x = pose.x_m + along * ux + side * uy
    y = pose.y_m + along * uy - side * ux
    if workspace is not None:
        inset = rule.margin_m
        lo_x, hi_x = workspace.xmin_m + inset, workspace.xmax_m - inset
        lo_y, hi_y = workspace.ymin_m + inset, workspace.ymax_m - inset
        if lo_x <= hi_x:
            x = min(max(x, lo_x), hi_x)
        if lo_y <= hi_y:
            y = min(max(y, lo_y), hi_y)
    p = Point(x, y)
    if _blocked(p, static + traps, rule.robot_radius_m + band_m):
        return None
    return p
