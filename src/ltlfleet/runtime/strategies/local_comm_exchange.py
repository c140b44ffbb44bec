"""What a ``local-comm`` robot says and hears: its trajectory, its neighbours', who outranks it.

Steps 1--3 of section III-A of the paper, for :mod:`ltlfleet.runtime.strategies.local_comm`
(which decides what to do about them and keeps the memory):

1. :func:`local_trajectory` is the broadcast p_i([t, t + Delta_i]): the path the robot
   means to follow, from its position, clipped where it first leaves B(p_i, R_i), with
   the regions it passes through and the priority data the strategy supplies;
   it goes out on :data:`CHANNEL` (:class:`~ltlfleet.coordination.LocalTrajectory`,
   through the runtime codec);
2. :func:`received` decodes what the neighbours N_i(t) sent (the agent delivers only
   messages of robots it senses); a payload that does not decode, or that claims another
   sender, is dropped;
3. :func:`outranking` keeps the conflicts (common regions of two trajectories) with
   neighbours that come first by :mod:`ltlfleet.coordination.priority`, judged on the
   priority data of the message last sent (both sides compare what they exchanged, so they
   agree); :func:`people_in_the_way` adds the sensed people whose predicted path meets the
   trajectory (:mod:`ltlfleet.coordination.people`: they outrank every robot).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

from ltlfleet.coordination import Conflict, LocalTrajectory, detect_conflicts, outranks
from ltlfleet.coordination.passage import passage_depth
from ltlfleet.coordination.people import MeetingRule, person_conflicts
from ltlfleet.coordination.trajectory import clip_to_disc, path_regions
from ltlfleet.errors import FormatError
from ltlfleet.geometry import Point
from ltlfleet.runtime.strategies import AgentContext, Observation
from ltlfleet.transport import codec

__all__ = [
    "CHANNEL",
    "PERSON_HORIZON_S",
    "local_trajectory",
    "outranking",
    "outranks_me",
    "people_in_the_way",
    "person_reach_m",
    "received",
]

CHANNEL = "local_traj"
codec.register(LocalTrajectory)

PERSON_HORIZON_S = 4.0  # a sensed person's path is predicted this far (at most)


def local_trajectory(
    ctx: AgentContext, obs: Observation, path: list[Point], *, seq: int,
    mode: Literal["plan", "local", "hold"], potential_m: float, yields_to: tuple[str, ...],
    waited_s: float,
) -> LocalTrajectory:
    """The broadcast along ``path`` from the robot's position (``obs.region`` is not None)."""
    here = obs.pose.point
    pts = clip_to_disc(
        [here, *path], here, ctx.sensing_radius_m, ctx.local_comm.trajectory_step_m
    )
    regions = path_regions(ctx.workspace, pts)  # non-empty: the robot is in a region
    names = tuple(ctx.workspace.regions[r].name for r in regions)
    return LocalTrajectory(
        ctx.name, obs.time_s, seq, tuple((p.x_m, p.y_m) for p in pts), names, potential_m,
        mode, yields_to, waited_s,
    )


def received(obs: Observation) -> list[LocalTrajectory]:
    """The neighbours' trajectories among this tick's messages."""
    out = []
    for m in obs.messages:
        if m.channel != CHANNEL:
            continue
        try:
            msg = codec.decode(m.payload)
        except FormatError:
            continue
        if isinstance(msg, LocalTrajectory) and msg.robot == m.sender:
            out.append(msg)
    return out


def outranks_me(
    ctx: AgentContext, me: LocalTrajectory, last_sent: LocalTrajectory | None,
    msg: LocalTrajectory,
) -> bool:
    """Whether the neighbour that sent ``msg`` outranks me, judged on the last exchanged
    data (priority fields and the region the passage depth is read at)."""
    judge = me if last_sent is None else replace(
        me, potential_m=last_sent.potential_m, yields_to=last_sent.yields_to,
        waited_s=last_sent.waited_s, regions=last_sent.regions,
    )
    return outranks(msg, judge, passage_depth(ctx.ts))


def outranking(
    ctx: AgentContext, me: LocalTrajectory, last_sent: LocalTrajectory | None,
    heard: list[LocalTrajectory],
) -> list[Conflict]:
    """Conflicts of ``me`` with neighbours that outrank me (:func:`outranks_me`)."""
    return [
        c for c in detect_conflicts(me, heard, ctx.sensing_radius_m)
        if outranks_me(ctx, me, last_sent, c.message)
    ]


def person_reach_m(ctx: AgentContext) -> float:
    """How near a person's path (to its disc) counts as in the robot's way: the footprint
    and the gap the safety stop keeps (``stop_distance_m``)."""
    return ctx.footprint_radius_m + ctx.local_comm.stop_distance_m


def people_in_the_way(ctx: AgentContext, obs: Observation, me: LocalTrajectory) -> list[Conflict]:
    """Sensed people in the way of ``me`` (coordination.people): they outrank me.

    "In the way" has one reach, :func:`person_reach_m`, here and in the tree that gives
    way to people (its leaf is where a person's path keeps that reach from the robot).
    With R_safe added here (0.8 m between a person's centre and the robot's path, where
    the tree's leaf keeps 0.5 m), a robot stepped aside was still "in the way" of the
    same walker when it looked at its plan again, and waited for every walker within
    0.8 m of its route to pass (crowd-0002 of the seed-9 batch: 32 s of 180 s standing).
    """
    people = [(d.name, d.disc) for d in obs.people]
    if not people:
        return []
    lc = ctx.local_comm
    near = person_reach_m(ctx)
    return list(person_conflicts(
        ctx.workspace, me, people, sensing_radius_m=ctx.sensing_radius_m,
        step_m=lc.trajectory_step_m, horizon_s=PERSON_HORIZON_S, near_m=near,
        meeting=MeetingRule(ctx.bounds.v_max_mps, near),
    ))
