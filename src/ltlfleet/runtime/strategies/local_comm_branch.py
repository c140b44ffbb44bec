"""The local branch a ``local-comm`` robot replays: Algorithm 1's edges, at full pace.

Helpers of :mod:`ltlfleet.runtime.strategies.local_comm`. The tree's steering
problem picks, for each edge, the constant input whose end state after ``tau_s`` is
closest to a random sample, so many edges are slow (a sample near its nearest node
gives a small ``v``): replayed as grown, a branch of six edges takes six seconds
whatever its length. :func:`branch_steps` replays every edge along *the same arc*
(``(k v, k w)`` for ``tau_s / k`` ends where ``(v, w)`` for ``tau_s`` does) with the
largest ``k >= 1`` the input bounds allow, rounded so that each edge lasts a whole
number of control ticks (the replay stays aligned with the ticks). The geometry the
tree checked -- regions entered, Büchi sets, clearance to obstacles and ``O_conf`` --
is unchanged; only the timing is, and the safety stop guards every tick of it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from ltlfleet.control.tree.sampling import TreeNode
from ltlfleet.control.tree.steering import end_pose
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Point, Pose

__all__ = ["BranchStep", "branch_path", "branch_steps", "fastest", "step_at"]


@dataclass(frozen=True, slots=True)
class BranchStep:
    """One edge of the local branch: its start pose, constant input and duration."""

    start: Pose
    command: Command
    duration_s: float


def fastest(cmd: Command, tau_s: float, bounds: UnicycleParams, dt_s: float) -> BranchStep:
    """``cmd`` applied for ``tau_s`` as the same arc driven as fast as ``bounds`` allow,
    lasting a whole number of ``dt_s`` ticks (start pose left at the origin; see
    :func:`branch_steps`)."""
    v, w = abs(cmd.v_mps), abs(cmd.w_radps)
    k = min(bounds.v_max_mps / v if v > 0 else math.inf,
            bounds.w_max_radps / w if w > 0 else math.inf)
    if not math.isfinite(k) or k <= 1.0:
        return BranchStep(Pose(0.0, 0.0, 0.0), cmd, tau_s)
    ticks = max(1, math.ceil(tau_s / k / dt_s - 1e-9))
    dur = min(tau_s, ticks * dt_s)
    scale = tau_s / dur
    return BranchStep(Pose(0.0, 0.0, 0.0), Command(cmd.v_mps * scale, cmd.w_radps * scale), dur)


def branch_steps(
    nodes: Sequence[TreeNode], tau_s: float, bounds: UnicycleParams, dt_s: float
) -> tuple[BranchStep, ...]:
    """The replay of the branch ``nodes`` (root first): one step per edge, at full pace."""
    out = []
    for a, b in itertools.pairwise(nodes):
        s = fastest(b.command, tau_s, bounds, dt_s)
        out.append(BranchStep(a.pose, s.command, s.duration_s))
    return tuple(out)


def step_at(branch: Sequence[BranchStep], elapsed_s: float) -> tuple[int, float]:
    """The step being replayed ``elapsed_s`` after the branch began and the time into it
    (``len(branch)`` when the replay is over)."""
    t = elapsed_s
    for k, s in enumerate(branch):
        if t < s.duration_s - 1e-9:
            return k, max(0.0, t)
        t -= s.duration_s
    return len(branch), 0.0


def branch_path(branch: Sequence[BranchStep], k: int) -> list[Point]:
    """The ends of the edges still to replay, from step ``k`` on."""
    return [end_pose(s.start, s.command.v_mps, s.command.w_radps, s.duration_s).point
            for s in branch[k:]]
