"""What happened in a run, as the report lists it: event kinds, events, time-stamped events.

A strategy returns :class:`Event` values; the agent stamps them with the time and the
robot (:class:`TimedEvent`); metrics, the wire format and the report read them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["Event", "EventKind", "TimedEvent"]

EventKind = Literal[
    "replan",
    "conflict",
    "mpc_activation",
    "solver_failure",
    "takeover",
    "handback",
    "hold",
    "deviation",
    "trap_entry",
    "collision",
    "message_late",
    "message_dropped",
    "human_input_unavailable",
    "agent_lost",
    "agent_rejoined",
    "veto",
    "task_changed",
    "task_rejected",
    "input_stale",
    "shield",
    "recovery",
    "task_lost",
]


@dataclass(frozen=True, slots=True)
class Event:
    """Something worth a line in the report; the agent stamps time and robot."""

    kind: EventKind
    detail: str = ""


@dataclass(frozen=True, slots=True)
class TimedEvent:
    """An event with its time and robot, as the report lists it."""

    time_s: float
    robot: str
    kind: EventKind
    detail: str = ""
