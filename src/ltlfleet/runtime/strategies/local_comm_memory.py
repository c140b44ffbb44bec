"""What a ``local-comm`` robot remembers between ticks (:mod:`.local_comm` decides with it)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from ltlfleet.coordination import LocalTrajectory
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import Plan
from ltlfleet.runtime.strategies.local_comm_retreat import Retreat

__all__ = ["BranchStep", "LocalCommMemory"]


@dataclass(frozen=True, slots=True)
class BranchStep:
    """One edge of the local branch: its start pose and constant input for tau_s."""

    start: Pose
    command: Command


@dataclass(frozen=True, slots=True)
class LocalCommMemory:
    """What the strategy remembers between ticks (the agent keeps it)."""

    mode: Literal["plan", "local", "hold"] = "plan"
    seq: int = 0
    trees: int = 0
    last_sent: LocalTrajectory | None = None
    branch: tuple[BranchStep, ...] = ()
    branch_start_s: float = 0.0
    pending: Plan | None = None
    blocked: frozenset[int] = frozenset()
    hold_until_s: float = -math.inf
    waiting: bool = False
    yielding_to: frozenset[str] = frozenset()
    paused_s: float = 0.0
    blocked_s: float = 0.0
    defer_to: frozenset[str] = frozenset()
    defer_until_s: float = -math.inf
    waited_s: float = 0.0
    via: Point | None = None
    lost: bool = False  # the task was lost (a trap state) last tick: holding still
    people_only: bool = False  # the branch yields to people only (no robot)
    retreat: Retreat | None = None  # backing out of a passage, committed
