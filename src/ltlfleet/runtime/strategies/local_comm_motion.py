"""What ``local-comm`` hands to Algorithm 1, the global replan and the safety stop.

Helpers of :mod:`ltlfleet.runtime.strategies.local_comm` (kept apart so that module stays
one concept): O_conf from conflicts, the tree's inputs (giving way to people,
docs/coordination.md), the replan that returns None when infeasible, and the guard
every command passes.
"""

from __future__ import annotations

import math

from ltlfleet.control.nominal import PlanProgress, nominal_command, two_way_command
from ltlfleet.control.tree.sampling import TreeContext
from ltlfleet.coordination import Conflict
from ltlfleet.coordination.motion import safety_stop, wall_stop
from ltlfleet.dynamics import Command
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.geometry import MovingDisc, Point, Pose
from ltlfleet.planning import Plan, optimal_plan
from ltlfleet.runtime.strategies import AgentContext, Observation
from ltlfleet.runtime.strategies import local_comm_exchange as exchange
from ltlfleet.runtime.strategies.local_comm_exchange import PERSON_HORIZON_S

__all__ = [
    "conflict_regions", "drive", "guard", "people_coming", "replan", "sensed", "tree_context",
]


def sensed(obs: Observation) -> tuple[MovingDisc, ...]:
    """Every sensed robot and person, as discs."""
    return tuple(d.disc for d in (*obs.robots, *obs.people))


def conflict_regions(ctx: AgentContext, conflicts: list[Conflict]) -> frozenset[int]:
    """O_conf: the conflicts' regions, as indices."""
    ws = ctx.workspace
    return frozenset(ws.index_of(r) for c in conflicts for r in c.regions if ws.has_region(r))


def tree_context(
    ctx: AgentContext, obs: Observation, o_conf: frozenset[int], people: list[Conflict]
) -> TreeContext:
    """Algorithm 1's inputs; with ``people`` (a yield to people only) the tree gives way:
    its leaf is where the robot stands out of their predicted paths (control.tree), and
    their regions do not confine it (safeMotion keeps it from the people themselves).
    Of the clear places it takes the one from which it reaches its plan's next region
    centre soonest (``control.tree.give_way``)."""
    names = {c.other for c in people}
    give_way = tuple(d.disc for d in obs.people if d.name in names)
    goal = ctx.centres[obs.progress.target] if give_way else None
    return TreeContext(
        ctx.workspace, ctx.task, ctx.bounds, ctx.local_comm, ctx.sensing_radius_m,
        ctx.footprint_radius_m, frozenset() if give_way else o_conf, sensed(obs), give_way,
        exchange.person_reach_m(ctx), PERSON_HORIZON_S, goal,
    )


def people_coming(ctx: AgentContext, obs: Observation) -> list[Conflict]:
    """The sensed people who would meet the robot where it stands (the meeting rule of
    :mod:`ltlfleet.coordination.people` on its position alone)."""
    me = exchange.local_trajectory(ctx, obs, [], seq=0, mode="hold", potential_m=math.inf,
                                   yields_to=(), waited_s=0.0)
    return exchange.people_in_the_way(ctx, obs, me)


def replan(
    ctx: AgentContext, region: int, buchi: frozenset[int], blocked: frozenset[int]
) -> Plan | None:
    """The global replan from (region, Büchi set) around ``blocked``; None if infeasible."""
    try:
        return optimal_plan(ctx.task, region, buchi, gamma=ctx.gamma, blocked=blocked,
                            robot=ctx.name)
    except InfeasibleTaskError:
        return None


def guard(ctx: AgentContext, obs: Observation, cmd: Command) -> Command:
    """The safety stop (:func:`~ltlfleet.coordination.motion.safety_stop`) over tau_s,
    then the wall check of the next tick (:func:`~ltlfleet.coordination.motion.wall_stop`)."""
    cmd = safety_stop(
        obs.pose, cmd, sensed(obs), footprint_m=ctx.footprint_radius_m,
        gap_m=ctx.local_comm.stop_distance_m, horizon_s=ctx.local_comm.tau_s, dt_s=ctx.dt_s,
    )
    return wall_stop(ctx.workspace, obs.pose, cmd, footprint_m=ctx.footprint_radius_m,
                     dt_s=ctx.dt_s)


def drive(ctx: AgentContext, pose: Pose, goal: Point, progress: PlanProgress) -> Command:
    """The turn-then-go command towards ``goal``, driven backwards when the goal lies more
    than :data:`~ltlfleet.control.nominal.REVERSE_RAD` off the heading.

    The unicycle drives both ways; turning on the spot at ``w_max`` (0.35 rad/s) costs
    9 s a half turn, and a yield (a tree branch, a step aside for a walker) leaves the
    robot facing wherever the branch ended. The reversed line is the forward one, so the
    route stays inside the same regions. Not towards the region it has just left
    (``progress.previous``): there backing up would shuttle across their shared edge,
    each crossing one more "visit" a centimetre deep (comm-free found the same).
    """
    command = nominal_command if progress.target == progress.previous else two_way_command
    return command(pose, goal, ctx.nominal, ctx.bounds)
