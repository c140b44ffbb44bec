"""Whom a ``local-comm`` robot held by its safety stop defers to (deference, docs/coordination.md).

A robot that keeps its plan but has been held by its safety stop for ``block_timeout_s``
defers to the robots broadcasting ``hold`` that it is stuck behind
(:func:`blockers`): those whose trajectory shares a region with its own (the conflict),
and those whose body alone stops its move although they stand off its route. The
second kind is what a region test misses: a robot waiting at its leaf next to the
route (corridor-0001: robot1 in R16 beside robot3's way R15 -> R7) broadcasts only its
own region, so without it the stuck robot kept "waiting for them to make way" while
the waiting robot waited for it to pass -- both stood still to the end of the run.
"""

from __future__ import annotations

from ltlfleet.coordination import Conflict, LocalTrajectory, detect_conflicts
from ltlfleet.coordination.conflicts import neighbours
from ltlfleet.coordination.motion import safety_stop
from ltlfleet.dynamics import Command
from ltlfleet.runtime.strategies import AgentContext, Observation

__all__ = ["blockers", "stops_move"]


def stops_move(ctx: AgentContext, obs: Observation, want: Command, robot: str) -> bool:
    """Whether the sensed ``robot`` alone makes the safety stop cancel ``want``'s motion."""
    bodies = [d.disc for d in obs.robots if d.name == robot]
    if want.v_mps == 0.0 or not bodies:
        return False
    cmd = safety_stop(
        obs.pose, want, bodies, footprint_m=ctx.footprint_radius_m,
        gap_m=ctx.local_comm.stop_distance_m, horizon_s=ctx.local_comm.tau_s, dt_s=ctx.dt_s,
    )
    return cmd.v_mps == 0.0


def blockers(
    ctx: AgentContext, obs: Observation, me: LocalTrajectory, received: list[LocalTrajectory],
    want: Command,
) -> list[Conflict]:
    """The holding neighbours a robot stuck on its plan defers to, sorted by name.

    A holding robot off the route counts when it alone stops ``want``; its conflict
    region is the region it stands in (the yield's O_conf). A robot that lists this one
    in ``yields_to`` never counts: it is committed to making way for it (a passage
    retreat, :mod:`~ltlfleet.runtime.strategies.local_comm_retreat`, or its own
    deference), and deferring back would only invert the pair while it waits.
    """
    radius = ctx.sensing_radius_m
    found = {c.other: c for c in detect_conflicts(me, received, radius)
             if c.message.mode == "hold" and me.robot not in c.message.yields_to}
    for msg in neighbours(me, received, radius):
        if (msg.mode != "hold" or msg.robot in found or not msg.regions
                or me.robot in msg.yields_to):
            continue
        if stops_move(ctx, obs, want, msg.robot):
            found[msg.robot] = Conflict(msg.robot, frozenset(msg.regions[:1]), msg)
    return [found[k] for k in sorted(found)]
