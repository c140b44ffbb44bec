"""The broadcast local trajectory p_i([t, t + Delta_i]) and its priority data.

Every tick each robot publishes one :class:`LocalTrajectory`: its name, the time, the
points of its planned path from where it is up to where the path first leaves its
sensing disc ``B(p_i, R_i)`` (the paper's ``Delta_i``), the regions that stretch of
path passes through (in order, by name, exactly: a cell walk between the points), and
the data the priority rule reads (:mod:`ltlfleet.coordination.priority`).

The class is a frozen dataclass that names itself for the runtime codec
(``MESSAGE_TYPE`` / ``SCHEMA_VERSION``; ``ltlfleet.transport.codec.encode`` turns it into
compact sorted JSON bytes and ``decode`` back). Coordination sits below the runtime and
does not import the codec; :meth:`to_dict` / :meth:`from_dict` give the same plain form
for other transports. Version 1 fields are listed below; bump the version if one
changes meaning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

Mode = Literal["plan", "local", "hold"]


@dataclass(frozen=True, slots=True)
class LocalTrajectory:
    """One robot's local trajectory as broadcast to its neighbours (schema v1).

    ``points`` are (x, y) in metres, ``points[0]`` the robot's position at ``time_s``;
    ``regions`` the region names the path visits, ``regions[0]`` the current one;
    ``potential_m`` the robot's priority quantity D, the remaining cost of its plan to
    its next accepting visit (inf when the task is lost; ``-inf`` for a sensed person,
    which outranks every robot); ``mode`` what the path is: the global plan, a local
    branch of Algorithm 1, or holding still; ``seq`` counts the sender's messages;
    ``yields_to`` names robots the sender currently defers to whatever the priority
    rule says (it was blocked by them for too long; see the priority module);
    ``waited_s`` is the robot's age, the time since it last reached an accepting state
    (the priority rule ages robots up until they make task progress).
    """

    MESSAGE_TYPE: ClassVar[str] = "ltlfleet.local_trajectory"
    SCHEMA_VERSION: ClassVar[int] = 1

    robot: str
    time_s: float
    seq: int
    points: tuple[tuple[float, float], ...]
    regions: tuple[str, ...]
    potential_m: float
    mode: Mode = "plan"
    yields_to: tuple[str, ...] = ()
    waited_s: float = 0.0

    def __post_init__(self) -> None:
        if not self.points:
            raise ValueError("a local trajectory needs at least the robot's position")
        if not self.regions:
            raise ValueError("a local trajectory needs at least the robot's region")

    @property
    def position(self) -> tuple[float, float]:
        return self.points[0]

    @property
    def region_set(self) -> frozenset[str]:
        return frozenset(self.regions)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able form (inf potential as the string "inf")."""
        pot: float | str = self.potential_m if math.isfinite(self.potential_m) else "inf"
        return {
            "type": self.MESSAGE_TYPE,
            "v": self.SCHEMA_VERSION,
            "robot": self.robot,
            "time_s": self.time_s,
            "seq": self.seq,
            "points": [[x, y] for x, y in self.points],
            "regions": list(self.regions),
            "potential_m": pot,
            "mode": self.mode,
            "yields_to": list(self.yields_to),
            "waited_s": self.waited_s,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> LocalTrajectory:
        """Inverse of :meth:`to_dict`; ValueError on a wrong type or version."""
        if d.get("type") != cls.MESSAGE_TYPE or d.get("v") != cls.SCHEMA_VERSION:
            raise ValueError(f"not a {cls.MESSAGE_TYPE} v{cls.SCHEMA_VERSION} message")
        mode = d["mode"]
        if mode not in ("plan", "local", "hold"):
            raise ValueError(f"bad mode {mode!r}")
        return cls(
            robot=str(d["robot"]),
            time_s=float(d["time_s"]),
            seq=int(d["seq"]),
            points=tuple((float(p[0]), float(p[1])) for p in d["points"]),
            regions=tuple(str(r) for r in d["regions"]),
            potential_m=float(d["potential_m"]),
            mode=mode,
            yields_to=tuple(str(r) for r in d.get("yields_to", ())),
            waited_s=float(d.get("waited_s", 0.0)),
        )
