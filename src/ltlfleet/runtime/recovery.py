"""Recovery when a robot is somewhere its plan cannot start from, and the deviation test.

A robot can end up in a blocked region (an MPC that avoids the obstacle inside it but
not the region, a person pushing) or outside every region. The product has no state
there, so no plan starts there; instead of aborting the run the agent drives it to the
nearest *free* region from which its task is still satisfiable -- a region ``r`` with
``V_P(r, advance(B, r)) < inf`` for its tracked Büchi set ``B`` -- and replans there.

:func:`recovery_target` picks that region: the free, non-trap regions ordered by the
distance from the robot to their shape; the first whose centre the robot can drive
to in a straight line without touching a trap region of ``B`` or a static obstacle
wins (the nearest one if none can). :func:`recovery_command` drives to its centre with
the nominal turn-then-go law. :func:`keeps_plan` is the agent's test of whether an
entry off the route keeps the tracked Büchi set the plan expects.
"""

from __future__ import annotations

import math

from ltlfleet.control.nominal import nominal_command
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Pose, distance_point_shape, segment_intersects_shape
from ltlfleet.planning import Task
from ltlfleet.runtime.strategies import AgentContext

__all__ = ["keeps_plan", "recoverable", "recovery_command", "recovery_target"]


def _candidates(ctx: AgentContext, buchi: frozenset[int]) -> list[int]:
    task, ws = ctx.task, ctx.workspace
    out = []
    for r in range(len(ws.regions)):
        if r in ws.blocked:
            continue
        nxt = task.advance(buchi, r)
        if nxt and task.potential(r, nxt) < math.inf:
            out.append(r)
    return out


def recoverable(ctx: AgentContext, buchi: frozenset[int]) -> bool:
    """Whether some free region keeps the task satisfiable when entered from ``buchi``."""
    return bool(buchi) and bool(_candidates(ctx, buchi))


def recovery_target(ctx: AgentContext, pose: Pose, buchi: frozenset[int]) -> int | None:
    """The free region to recover to (see the module docstring); None if the task is lost."""
    ws = ctx.workspace
    p = pose.point
    cands = sorted(
        _candidates(ctx, buchi), key=lambda r: (distance_point_shape(p, ws.regions[r].shape), r)
    )
    if not cands:
        return None
    traps = [ws.regions[t].shape for t in ctx.task.trap_regions(buchi)] if buchi else []
    for r in cands:
        c = ctx.centres[r]
        if not any(segment_intersects_shape(p, c, s) for s in (*traps, *ws.obstacles)):
            return r
    return cands[0]


def recovery_command(ctx: AgentContext, pose: Pose, target: int) -> Command:
    """The nominal command towards the centre of region ``target``."""
    return nominal_command(pose, ctx.centres[target], ctx.nominal, ctx.bounds)


def keeps_plan(task: Task, route_buchi: frozenset[int], buchi: frozenset[int], target: int) -> bool:
    """Whether going on to ``target`` from the tracked set ``buchi`` reaches every state the
    plan expects there (``advance(route_buchi, target)``, the set along the route)."""
    expected = task.advance(route_buchi, target)
    return bool(expected) and expected <= task.advance(buchi, target)
