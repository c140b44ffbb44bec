"""Meetings of two ``comm-free`` robots: one verdict per meeting, who stands blocked,
who has nothing left to do (:mod:`ltlfleet.runtime.strategies.comm_free_standoff` has
the rule that uses them and why)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ltlfleet.coordination.standoff import TURN_S, gives_way
from ltlfleet.geometry import Point
from ltlfleet.runtime.strategies import AgentContext, Observation, SensedDisc

__all__ = ["BLOCK_S", "HOVER_M", "KEEP_LIMIT", "MEET_GAP_S", "RANGE_M", "SENSED_STILL_MPS",
           "Meeting", "blocked_by", "done_here", "known_robots", "new_meeting", "parked_in_the_way",
           "update_meetings"]

RANGE_M = 1.6
"""Only a robot this close (centre to centre) can be the other side of a standoff."""
KEEP_LIMIT = 3
"""Judgements of one meeting in which a robot keeps its way against one that does not
make way, after which it gives way itself (the other has no way out)."""
MEET_GAP_S = 10.0
"""A meeting ends when the two robots have not sensed each other for this long."""
SENSED_STILL_MPS = 0.05
"""A sensed robot slower than this stands still."""
BLOCK_S = 6.0
"""A robot that has stood still this long within :data:`RANGE_M` of this one, while this
one stayed within :data:`HOVER_M` of one spot, is blocked by it (:func:`blocked_by`)."""
HOVER_M = 0.5
"""How far a robot may move about and still count as staying at one spot."""


@dataclass(frozen=True, slots=True)
class Meeting:
    """One meeting with robot ``other`` and its verdict, held until the meeting ends."""

    other: str
    start_s: float
    seen_s: float  # the last tick the other robot was sensed
    even: bool  # whether this robot gives way in the even turns of the meeting,
    odd: bool  # and in the odd ones (reversed only between refuge ways close enough)
    forced: bool = False  # it gives way for the rest of the meeting (KEEP_LIMIT)
    kept: int = 0  # judgements of the meeting in which it kept its way
    chance: bool = False  # the passing rule had its chance (room to pass)
    dist_m: float = math.inf  # distance to the other robot at the last judgement (or
    # at the first tick of the meeting)
    still_s: float = math.inf  # since when the other has stood still near this robot,
    anchor: Point | None = None  # and where this robot stood then

    def gives(self, now_s: float) -> bool:
        """Whether this robot gives way now: the verdict of the meeting's first tick,
        reversed in every other :data:`TURN_S` of the meeting (both robots count from
        the same first tick), or for good after :data:`KEEP_LIMIT`."""
        odd = int((now_s - self.start_s) // TURN_S) % 2 == 1
        return self.forced or (self.odd if odd else self.even)


def new_meeting(ctx: AgentContext, obs: Observation, other: SensedDisc,
                cuts: frozenset[int]) -> Meeting | None:
    """A meeting starting now, its verdict from the two positions and the clock's turn."""
    o = ctx.workspace.region_index_at(other.position)
    if obs.region is None or o is None:
        return None
    me = (ctx.name, obs.region, obs.pose.point)
    them = (other.name, o, other.position)
    even, odd = (gives_way(ctx.ts, cuts, ctx.centres, me, them, turn) for turn in (0, 1))
    dist = obs.pose.point.distance_to(other.position)
    return Meeting(other.name, obs.time_s, obs.time_s, even, odd, dist_m=dist)


def _seen(m: Meeting, d: SensedDisc, obs: Observation) -> Meeting:
    """Meeting ``m`` with its robot sensed as ``d`` now: the clock of how long it has
    stood still beside this robot, which stays at one spot, runs on or restarts."""
    here, now = obs.pose.point, obs.time_s
    still = (math.hypot(d.vx_mps, d.vy_mps) < SENSED_STILL_MPS
             and d.position.distance_to(here) <= RANGE_M)
    if not still:
        return replace(m, seen_s=now, still_s=math.inf, anchor=None)
    if m.anchor is None or m.anchor.distance_to(here) > HOVER_M:
        return replace(m, seen_s=now, still_s=now, anchor=here)
    return replace(m, seen_s=now)


def blocked_by(meetings: tuple[Meeting, ...], obs: Observation, parked: bool = False,
               held: tuple[SensedDisc, ...] = ()) -> SensedDisc | None:
    """A robot, sensed or ``held`` (lost from the sensing disc a moment ago), that has
    stood still beside this one for :data:`BLOCK_S` while this one stayed at one spot,
    in a meeting in which this robot gives way (or any meeting, when this robot is
    ``parked``).

    Held robots count: a robot pinned just beyond the sensing radius is seen only now and
    then, and a giver shuttling on its own cycle (each crossing is progress, so it is
    never stalled) left it standing there (seed 37, corridor-0009: robot1 1.1 m from
    robot2 for 60 s, the corridor-swap stall of that batch).
    """
    for d in known_robots(obs, held):
        m = next((k for k in meetings if k.other == d.name), None)
        if (m is not None and (parked or m.gives(obs.time_s))
                and obs.time_s - m.still_s >= BLOCK_S):
            return d
    return None


def known_robots(obs: Observation, held: tuple[SensedDisc, ...] = ()) -> tuple[SensedDisc, ...]:
    """The robots sensed now, then those of ``held`` (lost a moment ago) not sensed now."""
    sensed = {d.name for d in obs.robots}
    return obs.robots + tuple(d for d in held if d.kind == "robot" and d.name not in sensed)


def parked_in_the_way(ctx: AgentContext, obs: Observation, m: Meeting,
                      cuts: frozenset[int]) -> bool:
    """Whether this robot has nothing left to do where it stands and blocks the other
    robot of meeting ``m``: it stands in a cut region (a way between regions), or the
    other one has stood still beside it for :data:`BLOCK_S`."""
    return done_here(ctx, obs) and (obs.region in cuts or obs.time_s - m.still_s >= BLOCK_S)


def done_here(ctx: AgentContext, obs: Observation) -> bool:
    """Whether the robot has nothing left to do where it stands: its plan stays, or its
    task is done (V_P is 0 here and in every neighbouring region: e.g. ``<> A`` after
    A, whose plan, for want of a region's self-loop, shuttles between two cells)."""
    region = obs.region
    if region is None or not obs.buchi:
        return False
    if obs.progress.stays:
        return True
    task = ctx.task
    near = (region, *(int(j) for j in ctx.ts.neighbours(region) if ctx.ts.is_free(int(j))))
    return all(task.potential(r, task.advance(obs.buchi, r)) == 0.0 for r in near)


def update_meetings(meetings: tuple[Meeting, ...], ctx: AgentContext, obs: Observation,
                    cuts: frozenset[int]) -> tuple[Meeting, ...]:
    """The meetings after this tick: a sensed robot refreshes its meeting or starts one,
    and a meeting whose robot has not been sensed for :data:`MEET_GAP_S` ends."""
    now = obs.time_s
    sensed = {d.name: d for d in obs.robots}
    ms = [_seen(m, sensed[m.other], obs) if m.other in sensed else m for m in meetings]
    ms = [m for m in ms if now - m.seen_s <= MEET_GAP_S]
    known = {m.other for m in ms}
    for d in obs.robots:
        if d.name not in known and (m := new_meeting(ctx, obs, d, cuts)) is not None:
            ms.append(m)
    return tuple(ms)


