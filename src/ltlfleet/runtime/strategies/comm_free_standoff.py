"""The ``comm-free`` standoff rule, per tick: notice a standoff, give way, back off, resume.

The MPC stops a robot in front of another that it cannot pass (a one-cell corridor, a
door); the other one is stopped by the same MPC. A robot is *stalled* when its distance
to the centre of its target region has not fallen by :data:`PROGRESS_M` for
:data:`STALL_S` seconds (the clock restarts when the target changes). A stalled robot
that senses another robot within :data:`RANGE_M` applies
:func:`ltlfleet.coordination.standoff.gives_way` to the nearest one (both sides reach
the same verdict from the map, the two positions and the two names, no messages):

* the robot that keeps its way goes on (its MPC waits until the way is clear);
* the robot that gives way replans with the other robot's region masked; if that plan
  heads elsewhere (another door), it takes it. Otherwise it backs into its refuge
  (:func:`~ltlfleet.coordination.standoff.refuge_route`, never through a trap region
  of its Büchi set), or where there is none steps aside into a neighbouring region
  away from the other robot (:func:`_step_aside`), waits there (at least
  :data:`REFUGE_MIN_S`) until the other robot is out of sight, out of its way, or
  :data:`WAIT_S` have passed, and then replans from where it stands.

Who gives way is settled once per **meeting** (:class:`Meeting`, :func:`meet`): a meeting
with another robot starts on the first tick the two sense each other (the distance is
symmetric, so with equal sensing radii both robots start it on the same tick, from the
same two positions) and ends when neither has sensed the other for :data:`MEET_GAP_S`.
The verdict is computed from the positions of that first tick, so both robots reach it
whenever each of them is stalled, and it holds for the meeting: judged afresh at every
stall (on the positions of the moment, which a robot backing off changes; on the shared
clock's 40 s turn, which may tick over between the two robots' judgements), the verdict
flipped within one meeting and both robots gave way. The turns now count from the
meeting's first tick: a meeting longer than :data:`TURN_S` reverses the verdict in its
odd turns (where the two refuge ways are close, as before), so that of two robots that
stay near each other one does not give way for ever. Where the two robots have room to
pass side by side (:func:`~ltlfleet.coordination.standoff.room_to_pass`), the first
judgement of a meeting gives no verdict (the MPC's passing rule may still get them
past); the next one does.
A robot that has kept its way in :data:`KEEP_LIMIT` judgements of one meeting against
a robot that did not make way (it came no farther away) gives way itself, for the rest
of the meeting: the map rule does not know the other robot's task, which may bar it
from every refuge. (Counted in a row with a 6 s window instead, a robot judging every
7 s never got past the first chance nor the count: seed-9 corridor-0000, rooms-0005.)

Events: ``conflict`` when it gives way (with whom, and how), ``hold`` when it should
but has neither a refuge nor a step aside.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

from ltlfleet.control.nominal import start_progress
from ltlfleet.coordination.standoff import (
    my_side,
    off_its_line,
    refuge_route,
    room_to_pass,
)
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.geometry import Point
from ltlfleet.planning import Plan, optimal_plan
from ltlfleet.runtime.strategies import AgentContext, Event, Observation, SensedDisc
from ltlfleet.runtime.strategies.comm_free_meeting import (
    KEEP_LIMIT,
    MEET_GAP_S,
    RANGE_M,
    Meeting,
    blocked_by,
    done_here,
    known_robots,
    new_meeting,
    parked_in_the_way,
    update_meetings,
)
from ltlfleet.runtime.strategies.comm_free_problem import discs_in_the_way

__all__ = ["KEEP_LIMIT", "MEET_GAP_S", "PROGRESS_M", "RANGE_M", "REFUGE_MIN_S", "STALL_S",
           "WAIT_S", "Meeting", "Standoff", "Verdict", "meet", "resolve", "retreat_target",
           "update_stall"]

STALL_S = 3.0
"""Seconds without progress towards the target that make a robot stalled."""
PROGRESS_M = 0.05
"""Progress: the distance to the target's centre fell by this much."""
AWAY_MPS = 0.05
"""A robot moving away from this one this fast is already making way."""
WAIT_S = 20.0
"""The longest wait in a refuge before replanning anyway."""
REFUGE_MIN_S = 8.0
"""The shortest wait in a refuge (the other robot may be on its way, out of sight)."""
BACKED_M = 0.1
"""A robot this much farther away than at the last judgement (or the meeting's first
tick) has made way meanwhile: the judgement does not count towards :data:`KEEP_LIMIT`."""


@dataclass(frozen=True, slots=True)
class Standoff:
    """The standoff part of the comm-free memory."""

    target: int | None = None
    best_m: float = math.inf
    since_s: float = 0.0
    retreat: tuple[int, ...] = ()  # regions still to enter on the way to the refuge
    refuge: int | None = None  # set while backing off or waiting in the refuge
    other: str = ""
    wait_until_s: float = -math.inf
    step_s: float = -math.inf  # when the last region of the retreat route was entered
    meetings: tuple[Meeting, ...] = ()  # the meetings under way, one per other robot

    @property
    def retreating(self) -> bool:
        return self.refuge is not None

    def meeting(self, other: str) -> Meeting | None:
        """The meeting under way with robot ``other``, if any."""
        return next((m for m in self.meetings if m.other == other), None)

    def with_meeting(self, m: Meeting) -> Standoff:
        """This memory with meeting ``m`` replacing the one with the same robot."""
        rest = tuple(k for k in self.meetings if k.other != m.other)
        return replace(self, meetings=(*rest, m))

    def cleared(self, now_s: float) -> Standoff:
        """The memory after a retreat (or none): the stall clock restarts, the meetings
        and their verdicts stay."""
        return Standoff(since_s=now_s, meetings=self.meetings)


@dataclass(frozen=True, slots=True)
class Verdict:
    """What :func:`resolve` decided: a plan around the other robot, or a retreat."""

    standoff: Standoff
    plan: Plan | None = None
    events: tuple[Event, ...] = ()


def update_stall(s: Standoff, target: int, here: Point, goal: Point, now_s: float) -> Standoff:
    """The stall clock after this tick (restarts on a new target or on progress)."""
    dist = here.distance_to(goal)
    if s.target != target or dist < s.best_m - PROGRESS_M:
        return replace(s, target=target, best_m=dist, since_s=now_s)
    return s


def meet(s: Standoff, ctx: AgentContext, obs: Observation, cuts: frozenset[int]) -> Standoff:
    """The memory with the meetings after this tick (:func:`update_meetings`)."""
    new = update_meetings(s.meetings, ctx, obs, cuts)
    return s if new == s.meetings else replace(s, meetings=new)


def _nearest_robot(obs: Observation, held: tuple[SensedDisc, ...] = ()) -> SensedDisc | None:
    here = obs.pose.point
    near = [d for d in known_robots(obs, held) if d.position.distance_to(here) <= RANGE_M]
    return min(near, key=lambda d: d.position.distance_to(here)) if near else None


def resolve(ctx: AgentContext, obs: Observation, s: Standoff, cuts: frozenset[int],
            held: tuple[SensedDisc, ...] = ()) -> Verdict:
    """Apply the rule if the robot is stalled facing a robot; otherwise change nothing.

    The robot faced may be one sensed now or one of ``held``: robots lost from the
    sensing disc a moment ago and still tracked (at their last position). Two robots
    meeting head-on in a one-cell corridor back off out of each other's sensing disc
    and come back, again and again; each comes within sensing range only at the peak
    of its lunge forward, which is also when its distance to its target is best, so
    the stall clock restarts just then (corridor-0000 of the sweep: 17 s of that before
    either gave way, at every meeting). A held robot is judged as standing where it
    was last seen: it is not taken to be making way (a robot backing out of the disc
    is lost with its velocity pointing away).
    """
    if obs.region is None or not obs.buchi:
        return Verdict(s)
    stalled = obs.time_s - s.since_s >= STALL_S
    head_on = None if stalled else _head_on(ctx, obs, s)
    stalled = stalled or head_on is not None
    other = ((head_on or _nearest_robot(obs, held)) if stalled
             else blocked_by(s.meetings, obs, done_here(ctx, obs), held))
    if other is None:
        return Verdict(s)
    ws = ctx.workspace
    o = ws.region_index_at(other.position)
    if o is None:
        return Verdict(s)
    fresh = replace(s, since_s=obs.time_s, best_m=math.inf)  # judge again after STALL_S
    if other in obs.robots and _making_way(obs.pose.point, other):  # it gives way already
        return Verdict(fresh)
    m = s.meeting(other.name) or new_meeting(ctx, obs, other, cuts)
    if m is None:
        return Verdict(fresh)
    dist = obs.pose.point.distance_to(other.position)
    if not stalled:  # it blocks the other robot (and gives way): the clock restarts
        m = replace(m, still_s=obs.time_s, anchor=obs.pose.point)
    elif not m.chance and _room_to_pass(ctx, obs.pose.point, other):
        # the first judgement of a meeting where there is room: the passing rule
        return Verdict(fresh.with_meeting(replace(m, chance=True, dist_m=dist)))
    parked = parked_in_the_way(ctx, obs, m, cuts)
    keeps = not (m.gives(obs.time_s) or parked)
    if keeps:  # a judgement the other made way in (it came farther away) is not counted
        kept = m.kept if dist > m.dist_m + BACKED_M else m.kept + 1
        m = replace(m, chance=True, kept=kept, dist_m=dist, forced=kept >= KEEP_LIMIT)
        if not m.forced:
            return Verdict(fresh.with_meeting(m))
    fresh = fresh.with_meeting(replace(m, chance=True, dist_m=dist))
    who = f"standoff with {other.name}" + (f" (kept its way {KEEP_LIMIT} times)" if keeps
                                            else " (parked in its way)" if parked
                                            else " (head-on)" if head_on
                                            else "" if stalled else " (it stands blocked)")
    plan = _masked_plan(ctx, obs, o)
    if plan is not None:
        ev = Event("conflict", f"{who}: replanned around {ctx.ts.names[o]}")
        return Verdict(fresh, plan, (ev,))
    route = _safe_route(ctx, obs, o, other, cuts)
    how = "backing off via"
    if route is None:
        route, how = _step_aside(ctx, obs, o, other, cuts), "stepping aside into"
    if route is None:
        ev = Event("hold", f"{who}: no refuge, waiting")
        return Verdict(fresh, None, (ev,))
    names = ",".join(ctx.ts.names[r] for r in route) or "none (out of its way here)"
    ev = Event("conflict", f"{who}: {how} {names}")
    refuge = route[-1] if route else obs.region
    return Verdict(replace(fresh, retreat=route, refuge=refuge, other=other.name,
                           wait_until_s=math.inf), None, (ev,))


def _head_on(ctx: AgentContext, obs: Observation, s: Standoff) -> SensedDisc | None:
    """The nearest sensed robot, if it stands in this robot's way to its target where
    there is no room to pass, within :data:`RANGE_M`, in a meeting in which this robot
    gives way: then it gives way at once, without waiting to be stalled.

    Waiting cost a swap many seconds: the MPC of the robot that gives way backs off
    from the other robot, loses it from sight, comes back at the nominal controller's
    pace and backs off again, each lunge nearer the target than the last, so the stall
    clock restarted at every lunge (seed 31, corridor-0057: robot0 gave way 14 s into
    the meeting, by which time robot1 had kept its way three times and backed off too).
    """
    other = _nearest_robot(obs)
    if other is None:
        return None
    m = s.meeting(other.name)
    if m is None or not m.gives(obs.time_s):
        return None
    if other.name not in discs_in_the_way(ctx, obs.pose, obs.progress.target, (other,)):
        return None
    return None if _room_to_pass(ctx, obs.pose.point, other) else other


def _room_to_pass(ctx: AgentContext, here: Point, other: SensedDisc) -> bool:
    """:func:`~ltlfleet.coordination.standoff.room_to_pass` with the passing distance of
    the MPC's right-hand rule."""
    pass_m = (ctx.footprint_radius_m + other.radius_m + ctx.mpc.clearance_m
              + ctx.mpc.pass_gap_m)
    return room_to_pass(ctx.workspace, here, other.position, footprint_m=ctx.footprint_radius_m,
                        pass_m=pass_m)


def _making_way(here: Point, other: SensedDisc) -> bool:
    """Whether the other robot moves away from this one (at :data:`AWAY_MPS` or more)."""
    dx, dy = other.position.x_m - here.x_m, other.position.y_m - here.y_m
    dist = math.hypot(dx, dy)
    if dist == 0.0:
        return False
    return (other.vx_mps * dx + other.vy_mps * dy) / dist >= AWAY_MPS


def _masked_plan(ctx: AgentContext, obs: Observation, o: int) -> Plan | None:
    """The plan with the other robot's region masked, if it heads somewhere else.

    Somewhere else: the plan avoids ``o`` and its next region is not the one the robot
    was heading for. A plan that keeps the target gets no one out of the way when the
    other robot wants this robot's region or target rather than passing through ``o``
    (a robot shuttling between two cells next to the other's goal "replanned around"
    it every few seconds for two minutes); then the robot backs into its refuge.
    """
    region = obs.region
    assert region is not None
    if o == region:
        return None
    try:
        plan = optimal_plan(ctx.task, region, obs.buchi, gamma=ctx.gamma,
                            blocked=frozenset({o}), robot=ctx.name)
    except InfeasibleTaskError:
        return None
    if o in plan.prefix + plan.suffix:
        return None
    heading = obs.progress.target
    if heading != o and start_progress(plan, region).target == heading:
        return None
    return plan


def _safe_route(ctx: AgentContext, obs: Observation, o: int, other: SensedDisc,
                cuts: frozenset[int]) -> tuple[int, ...] | None:
    """The refuge route, if every region on it keeps the task satisfiable."""
    region = obs.region
    assert region is not None
    traps = ctx.task.trap_regions(obs.buchi)
    here = obs.pose.point
    side = my_side(ctx.centres, here, other.position)
    score = off_its_line(ctx.centres, here, other.position, other.vx_mps, other.vy_mps)
    route = refuge_route(ctx.ts, region, o, cuts, lambda a, b: b not in traps and side(a, b),
                         score)
    if not route:
        return route
    return route if ctx.task.keeps_task(obs.buchi, route) else None


def _step_aside(ctx: AgentContext, obs: Observation, o: int, other: SensedDisc,
                cuts: frozenset[int]) -> tuple[int, ...] | None:
    """Where there is no refuge: one step into the neighbouring region whose centre is
    farthest from the other robot, if farther than this robot stands (not ``o``, not a
    cut region, and one whose entry keeps the task satisfiable); None if there is none.

    A refuge is never next to the other robot's region, and in a small room every
    region is: two robots side by side at a corridor's mouth, both bound into it, both
    "held" with no refuge and their MPCs froze, 0.64 m apart, for the last 44 s of the
    episode (seed 41, corridor-0006). The step clears the mouth for the other robot.
    """
    region = obs.region
    assert region is not None
    there = other.position
    here_m = obs.pose.point.distance_to(there)
    steps = [r for r in (int(j) for j in ctx.ts.neighbours(region))
             if r != o and ctx.ts.is_free(r) and r not in cuts
             and ctx.centres[r].distance_to(there) > here_m
             and ctx.task.keeps_task(obs.buchi, (r,))]
    if not steps:
        return None
    return (max(steps, key=lambda r: ctx.centres[r].distance_to(there)),)


def retreat_target(
    ctx: AgentContext, obs: Observation, s: Standoff,
    in_the_way: Callable[[SensedDisc], bool] = lambda _d: True,
) -> tuple[Standoff, int | None]:
    """The region to drive to while backing off (None: the retreat is over, replan).

    Regions of the route are dropped as they are entered; a retreat that enters no
    region of its route for :data:`WAIT_S` is given up (rooms-0001 of the eval: the
    follower aimed at a refuge's centre through a wall, and the robot stood 110 s in
    front of it waiting to get there); in the refuge the robot waits
    while the other robot is within :data:`RANGE_M` and ``in_the_way`` (of its plan), at
    most :data:`WAIT_S` after arriving, and at least :data:`REFUGE_MIN_S`: backing off (or
    stepping aside, :func:`_step_aside`) takes the robot out of the other's sensing disc,
    and released as soon as it lost the other from sight, the robot drove straight back
    into its way, to meet it head-on again (seed 41, corridor-0006: robot0 backed out of
    the corridor twice in 15 s, until robot1, having kept its way three times, backed
    out of it too).
    """
    route = s.retreat
    while route and obs.region == route[0]:
        route = route[1:]
    if len(route) != len(s.retreat):
        s = replace(s, retreat=route, step_s=obs.time_s)
    if route:
        if obs.time_s - max(s.since_s, s.step_s) > WAIT_S:  # stuck on the way: give up
            return s.cleared(obs.time_s), None
        return s, route[0]
    if s.wait_until_s == math.inf:
        s = replace(s, wait_until_s=obs.time_s + WAIT_S)
    here = obs.pose.point
    near = [d for d in obs.robots if d.name == s.other
            and d.position.distance_to(here) <= RANGE_M and in_the_way(d)]
    early = obs.time_s < s.wait_until_s - WAIT_S + REFUGE_MIN_S  # arrived + REFUGE_MIN_S
    if (near or early) and obs.time_s < s.wait_until_s:
        return s, s.refuge
    return s.cleared(obs.time_s), None
