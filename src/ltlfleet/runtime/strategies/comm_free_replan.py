"""Which of the equally good plans a comm-free robot takes when it replans after a
deviation: the one that keeps heading where it was heading.

The MPC pushes a robot across region boundaries (backing off, passing); every entry off
the route replans from the region entered, and the planner's table breaks ties between
equally short routes by index, not by where the robot faces. On a grid most routes
tie (two corners of a rectangle), so a robot pushed across a boundary got a plan whose
first move points elsewhere, and back across it the old one again: seed-13
``crowd-0017`` robot0 replanned on 15 ticks in a row at the R36/R44 boundary, its
target flipping between R35 and R43 and the MPC reversing every tick. Among the first
moves of optimal plans from the region entered, :func:`steady_plan` takes the old
target if it is one, else the one most nearly ahead; the plan is optimal either way.
"""

from __future__ import annotations

import math

from ltlfleet.geometry import Pose
from ltlfleet.planning import Plan, optimal_plan, plan_value
from ltlfleet.runtime.strategies import AgentContext

__all__ = ["TIE_REL", "steady_plan"]

TIE_REL = 1e-9
"""Plans whose costs differ by less than this (relative) are equally good."""


def steady_plan(
    ctx: AgentContext, pose: Pose, region: int, buchi: frozenset[int], plan: Plan,
    old_target: int | None,
) -> Plan:
    """An optimal plan from ``(region, buchi)`` whose first move is ``old_target`` if some
    optimal plan's is, else the one most nearly ahead of ``pose``; ``plan`` (a fresh
    optimal plan from ``region``) if it already starts so or nothing ties with it."""
    if plan.prefix[0] != region or len(plan.prefix) + len(plan.suffix) < 3:
        return plan
    first = plan.prefix[1] if len(plan.prefix) > 1 else plan.suffix[1 % len(plan.suffix)]
    tied = _tied_first_moves(ctx, region, buchi, plan.cost)
    if not tied or first == old_target:
        return plan
    if old_target in tied:
        pick = old_target
    else:
        pick = min(tied, key=lambda n: _off_heading(ctx, pose, n))
        if _off_heading(ctx, pose, pick) >= _off_heading(ctx, pose, first) - 1e-9:
            return plan
    return _through(ctx, region, buchi, pick, plan)


def _tied_first_moves(
    ctx: AgentContext, region: int, buchi: frozenset[int], best: float
) -> dict[int, frozenset[int]]:
    """The neighbours of ``region`` through which a plan as cheap as ``best`` goes, with
    the Büchi set after entering each."""
    task, ts = ctx.task, ctx.task.ts
    out: dict[int, frozenset[int]] = {}
    for n in (int(i) for i in ts.neighbours(region)):
        after = task.advance(buchi, n)
        if n == region or not after or n in ctx.workspace.blocked:
            continue
        cost = ts.move_cost(region, n) + plan_value(task, n, after, gamma=ctx.gamma)
        if cost <= best + TIE_REL * max(1.0, abs(best)):
            out[n] = after
    return out


def _off_heading(ctx: AgentContext, pose: Pose, n: int) -> float:
    c = ctx.centres[n]
    bearing = math.atan2(c.y_m - pose.y_m, c.x_m - pose.x_m)
    return abs(math.remainder(bearing - pose.theta_rad, math.tau))


def _through(
    ctx: AgentContext, region: int, buchi: frozenset[int], n: int, plan: Plan
) -> Plan:
    """``region`` followed by the optimal plan from ``n``; ``plan`` if that is not as
    cheap (the prefix cost counts the extra move) or no Büchi state of ``buchi`` leads
    to its first one."""
    task = ctx.task
    on = optimal_plan(task, n, task.advance(buchi, n), gamma=ctx.gamma)
    b0 = next((b for b in sorted(buchi)
               if on.prefix_buchi[0] in task.advance(frozenset({b}), n)), None)
    if b0 is None:
        return plan
    out = Plan(
        prefix=(region, *on.prefix), suffix=on.suffix,
        prefix_buchi=(b0, *on.prefix_buchi), suffix_buchi=on.suffix_buchi,
        prefix_cost=task.ts.move_cost(region, n) + on.prefix_cost,
        suffix_cost=on.suffix_cost, gamma=on.gamma,
    )
    return out if out.cost <= plan.cost + TIE_REL * max(1.0, abs(plan.cost)) else plan
