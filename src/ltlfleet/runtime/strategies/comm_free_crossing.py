"""When a ``comm-free`` robot waits where it is, turned towards its goal, for what crosses
its way ahead, rather than letting the MPC back it off.

A person crossing the way without coming at the robot is let pass (people do not react
to robots). A robot crossing it is let pass if it reaches the crossing first
(:func:`~ltlfleet.coordination.crossing.reaches_crossing_first`). The two judge alike,
so one waits, and the other, which would otherwise predict the waiting robot driving on
into its way, predicts it standing (:func:`waits_for_me`) and drives on past it.
Before this rule both MPCs predicted the other driving into them and backed off, each
lost the other from its 0.8 m sensing disc, came back and met again: eval ``grid-0010``
of seed 23, robot0 spent 13 s in one cell on a perpendicular crossing that the nominal
controller makes in 3 s.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ltlfleet.coordination.crossing import MIN_CROSSING_SIN, reaches_crossing_first
from ltlfleet.coordination.people import crossing_ahead
from ltlfleet.geometry import MovingDisc, Point, point_segment_distance
from ltlfleet.runtime.strategies import AgentContext, Observation, SensedDisc
from ltlfleet.runtime.strategies.comm_free_problem import extrapolate

__all__ = ["LET_PASS_KEEP_M", "MOVING_MPS", "ROBOT_KEEP_M", "beside_the_way", "clear_of_way",
           "leaving", "let_pass", "receding", "waits_for_me"]

LET_PASS_KEEP_M = 0.35
"""A crossing person passes this far from the footprint at least, or the MPC drives."""
ROBOT_KEEP_M = 0.1
"""The same for a crossing robot (it runs the same MPC and shield)."""
MOVING_MPS = 0.1
"""A robot slower than this is not crossing anyone's way; a robot that drives slower
than this (turning on the spot, say) counts as setting off at full speed."""


class _Way(NamedTuple):
    """A robot's way for the next few seconds: from ``here`` to ``goal`` at ``speed_mps``."""

    here: Point
    goal: Point
    speed_mps: float
    name: str


def let_pass(ctx: AgentContext, obs: Observation,
             tracked: tuple[tuple[SensedDisc, float], ...], target: int) -> bool:
    """Whether the robot waits, aimed at region ``target``: something is sensed this tick,
    every disc sensed this tick crosses the way ahead without coming at the robot, each
    robot among them reaches the crossing first or has passed it and drives away, and so
    would every robot only held in view, where it is extrapolated to."""
    now = tuple(d for d, seen in tracked if seen == obs.time_s)
    if not now:
        return False
    here, goal = obs.pose.point, ctx.centres[target]
    for d, seen in tracked:
        if d.kind == "robot" and seen < obs.time_s:
            way_m = _way_m(ctx, d.radius_m)
            if not leaving(ctx, here, goal, extrapolate(d, seen, obs.time_s).disc, way_m):
                return False
    speed = obs.last_command.v_mps
    speed = speed if speed >= MOVING_MPS else ctx.bounds.v_max_mps
    for d in now:
        way_m = _way_m(ctx, d.radius_m)
        if d.kind == "person":
            if not crossing_ahead(here, goal, d.disc, way_m=way_m,
                                  keep_m=ctx.footprint_radius_m + d.radius_m + LET_PASS_KEEP_M,
                                  horizon_s=ctx.mpc.horizon_s):
                return False
        elif not (_waits_for(ctx, _Way(here, goal, speed, ctx.name), d.disc, d.name, way_m)
                  or leaving(ctx, here, goal, d.disc, way_m)):
            return False
    return True


def beside_the_way(ctx: AgentContext, obs: Observation,
                   discs: tuple[SensedDisc, ...], goal: Point,
                   waiting: frozenset[str]) -> frozenset[str]:
    """The robots among ``discs`` beside the way to ``goal`` rather than on it: those in
    ``waiting`` (:func:`waits_for_me`), those that drive away from this robot and those
    that stand clear of its way (:func:`clear_of_way`). The MPC does not pass them by the
    right-hand rule and keeps the smaller berth ``crossing_influence_m`` from them."""
    here = obs.pose.point
    return waiting | {d.name for d in discs if d.kind == "robot" and (
        receding(here, d.disc) or clear_of_way(ctx, here, goal, d))}


def clear_of_way(ctx: AgentContext, here: Point, goal: Point, other: SensedDisc) -> bool:
    """Whether robot ``other`` stands (slower than :data:`MOVING_MPS`) clear of the way
    from ``here`` to ``goal``: its footprint, grown by the clearance, stays
    :data:`ROBOT_KEEP_M` off the line the robot's own footprint sweeps. It blocks nothing,
    so it is not passed by the right-hand rule (which would aim a passing distance beside
    it and back the robot off first)."""
    return (math.hypot(other.vx_mps, other.vy_mps) < MOVING_MPS
            and point_segment_distance(other.position, here, goal)
            >= _way_m(ctx, other.radius_m) + ROBOT_KEEP_M)


def _way_m(ctx: AgentContext, radius_m: float) -> float:
    """How near the way a body of ``radius_m`` comes before it is on it: the two radii
    plus the MPC's clearance (centre to centre)."""
    return ctx.footprint_radius_m + radius_m + ctx.mpc.clearance_m


def receding(here: Point, other: MovingDisc) -> bool:
    """Whether ``other`` drives away from ``here`` (at :data:`MOVING_MPS` at least)."""
    rx, ry = other.x_m - here.x_m, other.y_m - here.y_m
    return (math.hypot(other.vx_mps, other.vy_mps) >= MOVING_MPS
            and other.vx_mps * rx + other.vy_mps * ry > 0.0)


def waits_for_me(ctx: AgentContext, obs: Observation, d: SensedDisc) -> bool:
    """Whether robot ``d`` waits for this one by :func:`let_pass` (this one reaches their
    crossing first): the MPC is then to predict it standing, and not to pass it by the
    right-hand rule (it is beside the way, not on it)."""
    speed = math.hypot(d.vx_mps, d.vy_mps)
    mine = obs.last_command.v_mps
    if d.kind != "robot" or speed < MOVING_MPS or mine < MOVING_MPS:
        return False
    horizon_s = ctx.mpc.horizon_s
    goal = Point(d.position.x_m + d.vx_mps * horizon_s, d.position.y_m + d.vy_mps * horizon_s)
    th = obs.pose.theta_rad
    me = MovingDisc(obs.pose.x_m, obs.pose.y_m, ctx.footprint_radius_m,
                    mine * math.cos(th), mine * math.sin(th))
    return _waits_for(ctx, _Way(d.position, goal, speed, d.name), me, ctx.name,
                      _way_m(ctx, d.radius_m))


def leaving(ctx: AgentContext, here: Point, goal: Point, other: MovingDisc,
            way_m: float) -> bool:
    """Whether robot ``other`` drives away from ``here`` across the way to ``goal`` (at
    least :data:`~ltlfleet.coordination.crossing.MIN_CROSSING_SIN` off its direction),
    never coming within :data:`ROBOT_KEEP_M` of the footprint: the way is clear once it
    has gone, sooner than a back-off and a return would take. A robot driving on along
    the way is followed by the MPC instead."""
    ux, uy = goal.x_m - here.x_m, goal.y_m - here.y_m
    sin = abs(ux * other.vy_mps - uy * other.vx_mps) / max(
        math.hypot(ux, uy) * math.hypot(other.vx_mps, other.vy_mps), 1e-12)
    return (receding(here, other) and sin >= MIN_CROSSING_SIN
            and crossing_ahead(here, goal, other, way_m=way_m, keep_m=way_m + ROBOT_KEEP_M,
                               horizon_s=ctx.mpc.horizon_s))


def _waits_for(ctx: AgentContext, robot: _Way, other: MovingDisc, other_name: str,
               way_m: float) -> bool:
    """Whether ``robot`` waits for robot ``other``: it crosses the way ahead without
    coming within :data:`ROBOT_KEEP_M` of the footprint and reaches the crossing first."""
    here, goal, speed, name = robot
    way = (goal.x_m - here.x_m, goal.y_m - here.y_m)
    there = Point(other.x_m, other.y_m)
    velocity = (other.vx_mps, other.vy_mps)
    return math.hypot(*velocity) >= MOVING_MPS and reaches_crossing_first(
        here, way, speed, there, velocity, me=name, other=other_name,
    ) and crossing_ahead(here, goal, other, way_m=way_m, keep_m=way_m + ROBOT_KEEP_M,
                         horizon_s=ctx.mpc.horizon_s)
