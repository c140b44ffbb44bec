"""People as conflicts: ``local-comm`` replans when it senses a person in its way.

A person broadcasts nothing, but the paper's robots replan "whenever obstacles are
detected" (section III-B; section V's experiment has the human as an unknown moving
obstacle). :func:`person_conflicts` gives a sensed person the same form as a
neighbour's broadcast: its *predicted* local trajectory (constant velocity from where
it is sensed, every ``step_m``, until it leaves the robot's sensing disc or for
``horizon_s``; a person standing still is its position), and the regions it passes.
A person in conflict (a common region with the robot's own local trajectory) always
outranks the robot -- it does not yield -- so the robot runs Algorithm 1 around the
common regions and replans, as for a higher-priority robot.

A person walking away from the robot is not in its way: only people whose distance to
the robot is falling (closing speed above ``closing_mps``) or who stand within
``near_m`` of it count.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ltlfleet.coordination.conflicts import Conflict, conflict_regions
from ltlfleet.coordination.messages import LocalTrajectory
from ltlfleet.coordination.trajectory import path_regions
from ltlfleet.geometry import MovingDisc, Point, point_segment_distance
from ltlfleet.world.regions import Workspace

__all__ = [
    "MeetingRule", "crossing_ahead", "meeting_regions", "person_conflicts", "person_trajectory",
]


def person_trajectory(
    ws: Workspace, name: str, person: MovingDisc, here: Point, *, sensing_radius_m: float,
    step_m: float, horizon_s: float, time_s: float = 0.0,
) -> LocalTrajectory | None:
    """The person's predicted local trajectory, as a broadcast it cannot make itself
    (None when no point of it lies in a region). Potential ``-inf``: it outranks every
    robot.
    """
    speed = math.hypot(person.vx_mps, person.vy_mps)
    pts = [Point(person.x_m, person.y_m)]
    if speed > 1e-6:
        dt = step_m / speed
        for k in range(1, max(1, math.ceil(horizon_s / dt)) + 1):
            p = person.centre_at(k * dt)
            pts.append(p)
            if p.distance_to(here) > sensing_radius_m:
                break
    inside = [p for p in pts if ws.region_index_at(p) is not None]
    if not inside:
        return None
    regions = path_regions(ws, inside)
    names = tuple(ws.regions[r].name for r in regions)
    return LocalTrajectory(name, time_s, 0, tuple((p.x_m, p.y_m) for p in pts), names,
                           -math.inf, "plan")


@dataclass(frozen=True, slots=True)
class MeetingRule:
    """When a person's predicted path *meets* the robot's in space and time.

    The robot is taken to reach the point at arc length s of its trajectory between
    ``s / speed_mps`` and ``s / speed_mps + slack_s`` seconds from now (it may turn or
    pause first); the person is extrapolated at its sensed velocity. They meet where
    the person's disc, at some instant of that window within ``horizon_s``, comes
    closer than ``reach_m`` (the robot's footprint plus a margin) to the point.
    """

    speed_mps: float
    reach_m: float
    slack_s: float = 1.0


def meeting_regions(
    ws: Workspace, me: LocalTrajectory, person: MovingDisc, rule: MeetingRule, *,
    step_m: float, horizon_s: float,
) -> frozenset[str]:
    """The regions of ``me`` where the person would meet the robot (empty: it would not)."""
    hits: set[str] = set()
    speed = max(rule.speed_mps, 1e-6)
    for k, (x, y) in enumerate(me.points):
        t0 = k * step_m / speed
        if t0 > horizon_s:
            break
        t1 = min(horizon_s, t0 + rule.slack_s)
        p = Point(x, y)
        gap = point_segment_distance(p, person.centre_at(t0), person.centre_at(t1))
        if gap < rule.reach_m + person.radius_m:
            r = ws.region_index_at(p)
            if r is not None:
                hits.add(ws.regions[r].name)
    return frozenset(hits)


def person_conflicts(
    ws: Workspace, me: LocalTrajectory, people: Sequence[tuple[str, MovingDisc]], *,
    sensing_radius_m: float, step_m: float, horizon_s: float, closing_mps: float = 0.05,
    near_m: float = 0.0, meeting: MeetingRule | None = None,
) -> tuple[Conflict, ...]:
    """Conflicts of the robot's trajectory ``me`` with the sensed people in its way.

    Without ``meeting`` the conflict regions are the regions the two paths share; with
    it, only those where the two would meet in space and time (:func:`meeting_regions`):
    a person who crosses the robot's way well before or after it gets there, or who
    walks behind a robot that drives away, is not in its way.
    """
    hx, hy = me.position
    here = Point(hx, hy)
    out = []
    for name, d in people:
        dx, dy = d.x_m - hx, d.y_m - hy
        dist = math.hypot(dx, dy)
        closing = -(d.vx_mps * dx + d.vy_mps * dy) / dist if dist > 0 else 0.0
        if closing < closing_mps and dist - d.radius_m > near_m:
            continue
        traj = person_trajectory(ws, name, d, here, sensing_radius_m=sensing_radius_m,
                                 step_m=step_m, horizon_s=horizon_s, time_s=me.time_s)
        if traj is None:
            continue
        common = conflict_regions(me, traj) if meeting is None else meeting_regions(
            ws, me, d, meeting, step_m=step_m, horizon_s=horizon_s)
        if common:
            out.append(Conflict(name, common, traj))
    return tuple(sorted(out, key=lambda c: c.other))


def crossing_ahead(
    here: Point, goal: Point, person: MovingDisc, *, way_m: float, keep_m: float,
    horizon_s: float, dt_s: float = 0.1,
) -> bool:
    """Whether a person will cross the robot's way ``here -> goal`` without coming at it.

    True when the person's constant-velocity prediction over ``horizon_s`` comes within
    ``way_m`` of the segment but never within ``keep_m`` of ``here``: the robot can let
    them pass by waiting where it is (turned towards its goal), instead of backing off
    and turning round again (``comm-free``).
    """
    crosses = False
    for k in range(max(1, math.ceil(horizon_s / dt_s)) + 1):
        c = person.centre_at(k * dt_s)
        if c.distance_to(here) < keep_m:
            return False
        crosses = crosses or point_segment_distance(c, here, goal) < way_m
    return crosses
