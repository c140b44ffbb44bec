"""While a ``local-comm`` robot lets walkers pass, it turns on the spot towards its way on.

A robot that gives way to people (docs/coordination.md, "People") stops at its leaf
facing wherever the branch ended and waits there for them to pass; then it takes its
plan, and the plan follower first turns it on the spot (0.35 rad/s: 4.5 s a quarter
turn) before it drives. The wait and the turn were spent one after the other. Turning
on the spot does not move the footprint, so it can be done during the wait:
:func:`turn_while_waiting` is the plan follower's command to the next plan region with
the speed set to zero, i.e. the turn it would make first, towards the goal or, where the
follower would drive there backwards, away from it. Every command still passes the
safety stop and the wall stop (``local_comm_motion.guard``).
"""

from __future__ import annotations

from ltlfleet.dynamics import Command
from ltlfleet.runtime.strategies import AgentContext, Observation
from ltlfleet.runtime.strategies.local_comm_motion import drive, guard

__all__ = ["turn_while_waiting"]


def turn_while_waiting(ctx: AgentContext, obs: Observation) -> Command:
    """The on-the-spot part of the plan follower's command towards the centre of the
    robot's next plan region (zero once it faces that way, or its reverse)."""
    progress = obs.progress
    want = drive(ctx, obs.pose, ctx.centres[progress.target], progress)
    return guard(ctx, obs, Command(0.0, want.w_radps))
