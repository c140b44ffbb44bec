"""Whom a ``local-comm`` robot held by its safety stop defers to (deference, docs/coordination.md).

A robot that keeps its plan but has been held by its safety stop for ``block_timeout_s``
defers to the robots broadcasting ``hold`` that it is stuck behind
(:func:`blockers`): those whose trajectory shares a region with its own (the conflict),
and those whose body alone stops its move although they stand off its route. The
second kind is what a region test misses: a robot waiting at its leaf next to the
route (corridor-0001: robot1 in R16 beside robot3's way R15 -> R7) broadcasts only its
own region, so without it the stuck robot kept "waiting for them to make way" while
the waiting robot waited for it to pass -- both stood still to the end of the run.

A robot still *on its plan* counts too when it stands still, alone stops the move and
outranks this one (:func:`~.local_comm_exchange.outranks_me`; the two judge the same
pair of messages, so only the lower one defers). Two robots crossing diagonally in a
room can each stop the other's move while their trajectories, clipped to the sensing
disc, share no region: both broadcast ``plan``, neither was a blocker of the other, and
both stood 0.5 m apart to the end (seed 43, corridor-0016: 94 s; corridor-0040: 126 s).

A robot that defers to this one but holds (its tree found no leaf: in corridor-0016 a
wall on one side, this robot on the other) is not a blocker -- deferring back would
invert the pair -- but it cannot make way either: :func:`stuck_yielders` names it, and
this robot goes round it without changing who comes first.
"""

from __future__ import annotations

import math

from ltlfleet.coordination import Conflict, LocalTrajectory, detect_conflicts
from ltlfleet.coordination.conflicts import neighbours
from ltlfleet.coordination.motion import safety_stop
from ltlfleet.dynamics import Command
from ltlfleet.runtime.strategies import AgentContext, Observation
from ltlfleet.runtime.strategies.local_comm_exchange import outranks_me

__all__ = ["STILL_MPS", "blockers", "stops_move", "stuck_yielders"]

STILL_MPS = 0.05
"""A sensed robot slower than this stands still."""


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
    want: Command, last_sent: LocalTrajectory | None = None,
) -> list[Conflict]:
    """The stuck neighbours a robot stuck on its plan defers to, sorted by name.

    A holding robot off the route counts when it alone stops ``want``, and so does one
    on its plan that stands still and outranks this one (judged with ``last_sent``, the
    message this robot sent last); its conflict region is the region it stands in (the
    yield's O_conf). A robot that lists this one in ``yields_to`` never counts: it is
    committed to making way for it (a passage retreat,
    :mod:`~ltlfleet.runtime.strategies.local_comm_retreat`, or its own deference), and
    deferring back would only invert the pair while it waits.
    """
    radius = ctx.sensing_radius_m
    found = {c.other: c for c in detect_conflicts(me, received, radius)
             if c.message.mode == "hold" and me.robot not in c.message.yields_to}
    for msg in neighbours(me, received, radius):
        if msg.robot in found or not msg.regions or me.robot in msg.yields_to:
            continue
        stuck = msg.mode == "hold" or (
            msg.mode == "plan" and _stands_still(obs, msg.robot)
            and outranks_me(ctx, me, last_sent, msg))
        if stuck and stops_move(ctx, obs, want, msg.robot):
            found[msg.robot] = Conflict(msg.robot, frozenset(msg.regions[:1]), msg)
    return [found[k] for k in sorted(found)]


def _stands_still(obs: Observation, robot: str) -> bool:
    """Whether the sensed ``robot`` moves slower than :data:`STILL_MPS`."""
    return any(math.hypot(d.vx_mps, d.vy_mps) < STILL_MPS for d in obs.robots if d.name == robot)


def stuck_yielders(
    ctx: AgentContext, obs: Observation, me: LocalTrajectory, received: list[LocalTrajectory],
    want: Command,
) -> list[Conflict]:
    """The neighbours that defer to this robot, hold, and alone stop ``want``, sorted by
    name; the conflict region is the region each stands in."""
    return [Conflict(m.robot, frozenset(m.regions[:1]), m)
            for m in sorted(neighbours(me, received, ctx.sensing_radius_m), key=lambda m: m.robot)
            if m.mode == "hold" and m.regions and me.robot in m.yields_to
            and stops_move(ctx, obs, want, m.robot)]
