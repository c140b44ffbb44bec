"""What happened in a run, as the report lists it: event kinds, events, time-stamped events.

A strategy returns :class:`Event` values; the agent stamps them with the time and the
robot (:class:`TimedEvent`); metrics, the wire format and the report read them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["TREE_NO_LEAF", "Event", "EventKind", "TimedEvent"]

# How a ``hold`` event's detail starts when Algorithm 1's local tree found no leaf within
# its sample budget (local-comm): the report counts these as ``tree_failures``.
TREE_NO_LEAF = "Algorithm 1: no leaf"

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
