"""Backing out of a passage, committed (``local-comm``; docs/coordination.md, "Passage retreat").

A robot that yields to a robot while it stands in a passage region (a cut vertex of the
free-region graph, :func:`~ltlfleet.coordination.standoff.cut_regions`) and whose
Algorithm-1 tree finds no way round (no leaf, or no plan from the leaf around O_conf:
the tree cannot reach beyond the corridor) does not hold where it is. It backs out
along the passage to the nearest *refuge* away from the robot it yields to, the
*keeper* (:func:`~ltlfleet.coordination.standoff.refuge_route` with
:func:`~ltlfleet.coordination.standoff.my_side`: never through, never towards the
keeper; never into a trap region; of equally near refuges the one farthest off the
keeper's line; nor towards any other robot heard or sensed), and waits there until
the pair is out of conflict.

From the first tick of the retreat until then it lists the keeper in ``yields_to``
(:func:`committed_to`): a commitment the keeper reads from the broadcast.
:func:`~ltlfleet.coordination.priority.outranks` reads ``yields_to`` before the key, so
neither the passage depth (which grows as the yielder backs through the corridor's
middle), nor ageing, nor the starving exception flips the pair mid-retreat, and
:func:`~ltlfleet.runtime.strategies.local_comm_jam.blockers` does not make the keeper
defer to a robot that already yields to it. The commitment is bounded
(:func:`commitment_s`), so no cycle it takes part in lasts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ltlfleet.control.nominal import two_way_command
from ltlfleet.coordination import Conflict
from ltlfleet.coordination.motion import detour_point
from ltlfleet.coordination.standoff import cut_regions, my_side, off_its_line, refuge_route
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point
from ltlfleet.runtime.strategies import AgentContext, Observation
from ltlfleet.runtime.strategies.local_comm_exchange import received
from ltlfleet.runtime.strategies.local_comm_motion import guard

__all__ = ["RETREAT_BASE_S", "RETREAT_PER_MOVE_S", "Retreat", "blocked", "commitment_s",
           "committed_to", "plan_retreat", "renewed", "step"]

RETREAT_BASE_S = 20.0
"""The commitment lasts this long beyond :data:`RETREAT_PER_MOVE_S` per move of the route."""
RETREAT_PER_MOVE_S = 6.0
"""Time allowed per move of the refuge route (1 m cells at 0.5 m/s, reversing allowed)."""
_REACHED_M = 0.15  # in the refuge: this near its centre (out of the passage's mouth)
_VIA_MARGIN_M = 0.03  # the clearance margin local_comm's plan follower asks of a line


@dataclass(frozen=True, slots=True)
class Retreat:
    """A committed retreat: whom it makes way for, regions still to enter, the bound."""

    keeper: str
    route: tuple[int, ...]
    until_s: float


def commitment_s(moves: int) -> float:
    """How long a retreat of ``moves`` moves (and the wait in its refuge) commits."""
    return RETREAT_BASE_S + RETREAT_PER_MOVE_S * moves


def committed_to(r: Retreat | None, now_s: float) -> tuple[str, ...]:
    """The keeper while the commitment holds (for ``yields_to``), else ()."""
    return (r.keeper,) if r is not None and now_s < r.until_s else ()


def renewed(old: Retreat | None, new: Retreat, now_s: float) -> Retreat:
    """``new``, keeping the running bound of a commitment to the same keeper (a retreat
    begun again on the way does not stretch the bound)."""
    if old is not None and old.keeper == new.keeper and now_s < old.until_s:
        return replace(new, until_s=min(new.until_s, old.until_s))
    return new


def plan_retreat(ctx: AgentContext, obs: Observation, higher: list[Conflict],
                 leaf: int | None = None) -> Retreat | None:
    """The retreat from the nearest higher-priority robot, if the robot stands in a
    passage, the tree's leaf (region ``leaf``, None: no leaf) lies in a passage too, and
    a refuge is reachable on its side without losing the task; else None (a leaf out of
    the passage is a place to wait at, as Algorithm 1 has it)."""
    region = obs.region
    robots = [c for c in higher if c.message.potential_m != -math.inf]  # people: -inf
    cuts = cut_regions(ctx.ts)
    if region is None or region not in cuts or not robots or (leaf is not None
                                                                and leaf not in cuts):
        return None
    here = obs.pose.point
    keeper = min(robots, key=lambda c: (Point(*c.message.position).distance_to(here), c.other))
    at = Point(*keeper.message.position)
    vel = next(((d.vx_mps, d.vy_mps) for d in obs.robots if d.name == keeper.other), (0.0, 0.0))
    traps = ctx.task.trap_regions(obs.buchi)
    sides = [my_side(ctx.centres, here, p) for p in (at, *_others(obs, keeper.other))]
    route = refuge_route(
        ctx.ts, region, ctx.workspace.index_of(keeper.message.regions[0]), cuts,
        lambda a, b: b not in traps and all(side(a, b) for side in sides),
        off_its_line(ctx.centres, here, at, *vel),
    )
    if not route or not ctx.task.keeps_task(obs.buchi, route):
        return None
    return Retreat(keeper.other, route, obs.time_s + commitment_s(len(route)))


def _others(obs: Observation, keeper: str) -> tuple[Point, ...]:
    """Where the robots other than ``keeper`` stand, heard or sensed: the retreat never
    backs towards one of them either (:func:`plan_retreat`). In seed-23 corridor-0033 a
    robot yielding to one behind it in a room backed into a six-cell corridor towards a
    robot standing in it, nose to nose; both stood until the commitment ran out, 66 s."""
    heard = {m.robot: Point(*m.points[0]) for m in received(obs)}
    heard.update({d.name: d.position for d in obs.robots})
    return tuple(p for name, p in sorted(heard.items()) if name != keeper)


def blocked(ctx: AgentContext, obs: Observation, r: Retreat) -> bool:
    """Whether a robot other than the keeper, heard or sensed, stands nearer to the
    centre of the route's next region than this robot does: the retreat would back into
    it. The robot then gives the retreat up (and its commitment) and yields afresh; a
    robot beyond the sensing radius when the retreat was planned is seen only now."""
    if not r.route:
        return False
    here, goal = obs.pose.point, ctx.centres[r.route[0]]
    return any(goal.distance_to(p) <= goal.distance_to(here) for p in _others(obs, r.keeper))


def step(ctx: AgentContext, obs: Observation, r: Retreat) -> tuple[Retreat, Command | None]:
    """The guarded command towards the next region of the route (centre to centre,
    driven backwards where the goal lies behind; by the detour point of
    :func:`~ltlfleet.coordination.motion.detour_point` where the straight line would
    graze a wall: in seed-17 corridor-0032 robot0 stood 25 s at a
    room's corner, its wall stop cancelling every move to the refuge's centre), or
    None: in the refuge, or the commitment ran out on the way (``until_s`` is past)."""
    route = r.route
    while len(route) > 1 and obs.region == route[0]:
        route = route[1:]
    last = ctx.centres[route[-1]] if route else obs.pose.point
    if len(route) == 1 and obs.region == route[0] and obs.pose.point.distance_to(last) <= max(
            _REACHED_M, ctx.nominal.arrive_radius_m):
        route = ()
    r = replace(r, route=route)
    if not route or obs.time_s >= r.until_s:
        return replace(r, route=()), None
    goal = ctx.centres[route[0]]  # round a corner by the plan follower's detour point
    via = detour_point(ctx.workspace, obs.pose.point, obs.region, route[0], goal,
                       footprint_m=ctx.footprint_radius_m, margin_m=_VIA_MARGIN_M)
    want = two_way_command(obs.pose, goal if via is None else via, ctx.nominal, ctx.bounds)
    return r, guard(ctx, obs, want)
