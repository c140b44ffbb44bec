"""What happened to the messages of a distributed run: the ``transport`` section of report.json.

The simulator server (:mod:`ltlfleet.runtime.sim_server`) counts into these as it runs.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["RobotTransport", "TransportStats"]


@dataclass(slots=True)
class RobotTransport:
    """Per-robot message accounting of one run (see :class:`TransportStats`)."""

    views_sent: int = 0
    on_time: int = 0
    late: int = 0
    missing: int = 0
    halted_ticks: int = 0
    losses: int = 0
    rejoins: int = 0
    injected_drops: int = 0
    late_broadcasts: dict[int, int] = field(default_factory=dict)  # incarnation -> total
    cpu_s: float = 0.0
    cpu_first_s: float | None = None
    latency_s: list[float] = field(default_factory=list)
    round_trip_s: list[float] = field(default_factory=list)

    @property
    def dropped(self) -> int:
        """Commands that never arrived (missing ones that did not turn up late either)."""
        return max(0, self.missing - self.late)

    @property
    def broadcasts_late(self) -> int:
        """Neighbours' broadcasts this robot's agents did not hold in time (all incarnations)."""
        return sum(self.late_broadcasts.values())


def _quantiles(xs: list[float]) -> dict[str, float | None]:
    if not xs:
        return {"median": None, "p99": None}
    arr = np.asarray(xs)
    return {"median": float(statistics.median(xs)), "p99": float(np.quantile(arr, 0.99))}


@dataclass(slots=True)
class TransportStats:
    """What happened to the messages of a distributed run, per robot and in total."""

    robots: dict[str, RobotTransport]
    ticks: int = 0
    wall_s: float = 0.0
    views_dropped_by_faults: int = 0
    malformed: int = 0

    def to_json(self) -> dict[str, Any]:
        """The ``transport`` section of report.json (docs/distributed.md)."""
        per = {}
        for name, r in self.robots.items():
            per[name] = {
                "views_sent": r.views_sent,
                "commands_on_time": r.on_time,
                "commands_late": r.late,
                "commands_dropped": r.dropped,
                "ticks_without_command": r.missing,
                "ticks_halted": r.halted_ticks,
                "agent_losses": r.losses,
                "agent_rejoins": r.rejoins,
                "injected_drops_agent": r.injected_drops,
                "broadcasts_late": r.broadcasts_late,
                "agent_cpu_s": round(r.cpu_s, 6),
                "agent_cpu_in_run_s": round(r.cpu_s - (r.cpu_first_s or r.cpu_s), 6),
                "latency_s": _quantiles(r.latency_s),
                "round_trip_s": _quantiles(r.round_trip_s),
            }
        all_lat = [x for r in self.robots.values() for x in r.latency_s]
        all_rtt = [x for r in self.robots.values() for x in r.round_trip_s]
        return {
            "ticks": self.ticks,
            "wall_s": round(self.wall_s, 6),
            "late": sum(r.late for r in self.robots.values()),
            "dropped": sum(r.dropped for r in self.robots.values()),
            "broadcasts_late": sum(r.broadcasts_late for r in self.robots.values()),
            "injected_drops_sim": self.views_dropped_by_faults,
            "malformed": self.malformed,
            "latency_s": _quantiles(all_lat),
            "round_trip_s": _quantiles(all_rtt),
            "robots": per,
        }
