"""Human input sources, purely: scripted timelines, adversarial drivers, the takeover clock.

A person drives a robot by sending velocity commands. Three pure pieces live here (the
live joystick is in :mod:`ltlfleet.humans.joystick`, the file reading in
:mod:`ltlfleet.io.human_timeline`):

* :class:`Timeline` -- rows ``(time_s, robot, v, w, takeover, target)`` parsed from a
  file or a scenario; each row holds from its time until the robot's next row. A row
  with ``takeover`` off means the person lets go; a row with a ``target`` is an
  adversarial segment.
* :func:`adversarial_command` -- full speed toward a target point (the nearest person,
  obstacle, trap region or robot, chosen by :func:`nearest_target`): the worst a careless
  or malicious driver can do, used to test that the mixed-initiative controller refuses.
* :class:`Takeover` and :func:`update_takeover` -- when a robot is under takeover. The
  first input above the dead zone starts it; ``takeover_timeout_s`` without input (the
  stick released, no message) hands control back.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Point, Pose, Shape, distance_point_shape, wrap_angle
from ltlfleet.world.config import HumanTimelineRow, MicParams

__all__ = [
    "Segment",
    "Takeover",
    "TargetKind",
    "Timeline",
    "adversarial_command",
    "is_input",
    "nearest_target",
    "update_takeover",
]

_CLOCK_TOL_S = 1e-9  # tick times are sums of dt_s; do not let rounding end a takeover early

TargetKind = Literal["person", "obstacle", "trap", "robot"]


@dataclass(frozen=True, slots=True)
class Segment:
    """What the person does from ``start_s`` on: drive (v, w), aim at a target, or let go."""

    start_s: float
    v_mps: float = 0.0
    w_radps: float = 0.0
    takeover: bool = True
    target: TargetKind | None = None

    @property
    def command(self) -> Command:
        return Command(self.v_mps, self.w_radps)


@dataclass(frozen=True, slots=True)
class Timeline:
    """Per robot, its segments sorted by start time (and the start times, for bisection)."""

    segments: dict[str, tuple[Segment, ...]]
    starts: dict[str, tuple[float, ...]] = field(default_factory=dict)
    period_s: float | None = None  # replay each robot's rows every period_s from its first

    def __post_init__(self) -> None:
        if not self.starts:
            self.starts.update({r: tuple(g.start_s for g in segs)
                                for r, segs in self.segments.items()})

    @staticmethod
    def from_rows(rows: Iterable[HumanTimelineRow], *, period_s: float | None = None) -> Timeline:
        """Group rows by robot and sort them by time (stable for equal times).

        With ``period_s`` the rows repeat: from a robot's first row on, time is taken
        modulo ``period_s`` (which must exceed the span of that robot's rows).

        >>> rows = [HumanTimelineRow(time_s=2.0, robot="r1", v_mps=0.1),
        ...         HumanTimelineRow(time_s=1.0, robot="r1", takeover=False)]
        >>> Timeline.from_rows(rows).at("r1", 1.5).takeover
        False
        >>> looped = Timeline.from_rows(rows, period_s=4.0)
        >>> looped.at("r1", 5.5).takeover, looped.at("r1", 6.5).v_mps
        (False, 0.1)
        """
        grouped: dict[str, list[Segment]] = {}
        for row in rows:
            seg = Segment(row.time_s, row.v_mps, row.w_radps, row.takeover, row.target)
            grouped.setdefault(row.robot, []).append(seg)
        segments = {r: tuple(sorted(segs, key=lambda s: s.start_s)) for r, segs in grouped.items()}
        if period_s is not None:
            for robot, segs in segments.items():
                span = segs[-1].start_s - segs[0].start_s
                if not (math.isfinite(period_s) and period_s > span):
                    raise ValueError(
                        f"loop period {period_s:g} s must exceed the span of {robot}'s rows "
                        f"({span:g} s)"
                    )
        return Timeline(segments, period_s=period_s)

    def _local_time(self, robot: str, t_s: float) -> float:
        """``t_s`` folded into the first period of a looping timeline (else unchanged)."""
        starts = self.starts.get(robot, ())
        if self.period_s is None or not starts or t_s < starts[0]:
            return t_s
        # a tolerance so that a tick at exactly k * period (a sum of dt_s) starts the loop
        k = math.floor((t_s - starts[0]) / self.period_s + _CLOCK_TOL_S)
        return max(starts[0], t_s - k * self.period_s)

    def robots(self) -> frozenset[str]:
        return frozenset(self.segments)

    def at(self, robot: str, t_s: float) -> Segment | None:
        """The segment in force for ``robot`` at time ``t_s`` (None before its first row)."""
        k = bisect.bisect_right(self.starts.get(robot, ()), self._local_time(robot, t_s))
        return self.segments[robot][k - 1] if k > 0 else None

    def driven_intervals(self, robot: str, end_s: float) -> tuple[tuple[float, float], ...]:
        """Time intervals before ``end_s`` in which the script has the person holding the robot."""
        segs = self.segments.get(robot, ())
        if not segs:
            return ()
        if self.period_s is not None:  # unroll the loop up to end_s
            n = max(1, math.ceil((end_s - segs[0].start_s) / self.period_s))
            segs = tuple(replace(g, start_s=g.start_s + k * self.period_s)
                         for k in range(n) for g in segs)  # fmt: skip
        out: list[tuple[float, float]] = []
        for i, seg in enumerate(segs):
            stop = min(end_s, segs[i + 1].start_s if i + 1 < len(segs) else end_s)
            if seg.takeover and stop > seg.start_s:
                if out and math.isclose(out[-1][1], seg.start_s):
                    out[-1] = (out[-1][0], stop)
                else:
                    out.append((seg.start_s, stop))
        return tuple(out)


def nearest_target(
    pose: Pose,
    kind: TargetKind,
    *,
    people: Sequence[Point] = (),
    robots: Sequence[Point] = (),
    obstacles: Sequence[Shape] = (),
    traps: Sequence[Shape] = (),
) -> Point | None:
    """The point an adversarial driver aims at: the nearest person or robot, or the centre
    of the nearest obstacle or trap region (aiming at the centre drives into the shape)."""
    p = pose.point
    if kind in ("person", "robot"):
        points = people if kind == "person" else robots
        return min(points, key=p.distance_to, default=None)
    shapes = obstacles if kind == "obstacle" else traps
    best = min(shapes, key=lambda s: distance_point_shape(p, s), default=None)
    return None if best is None else best.centre


def adversarial_command(
    pose: Pose, target: Point | None, bounds: UnicycleParams, *, heading_gain: float = 3.0
) -> Command:
    """Full speed at ``target``: v = v_max while roughly facing it, turning hard toward it.

    With no target the adversary just drives straight on at full speed.
    """
    if target is None:
        return Command(bounds.v_max_mps, 0.0)
    bearing = math.atan2(target.y_m - pose.y_m, target.x_m - pose.x_m)
    err = wrap_angle(bearing - pose.theta_rad)
    w = max(-bounds.w_max_radps, min(bounds.w_max_radps, heading_gain * err))
    v = bounds.v_max_mps if abs(err) < math.pi / 2 else 0.3 * bounds.v_max_mps
    return Command(v, w)


def is_input(cmd: Command | None, params: MicParams, bounds: UnicycleParams) -> bool:
    """Whether a human command counts as input (outside the dead zone)."""
    if cmd is None:
        return False
    dz = params.input_deadzone
    return abs(cmd.v_mps) > dz * bounds.v_max_mps or abs(cmd.w_radps) > dz * bounds.w_max_radps


@dataclass(frozen=True, slots=True)
class Takeover:
    """The takeover clock of one robot: whether a person holds it, and since when."""

    active: bool = False
    since_s: float = 0.0
    last_input_s: float = -math.inf


def update_takeover(
    state: Takeover,
    t_s: float,
    cmd: Command | None,
    params: MicParams,
    bounds: UnicycleParams,
) -> tuple[Takeover, str | None]:
    """Advance the clock by one tick; returns the new state and "takeover"/"handback"/None.

    >>> p, b = MicParams(), UnicycleParams()
    >>> s, ev = update_takeover(Takeover(), 1.0, Command(0.2, 0.0), p, b); ev
    'takeover'
    >>> update_takeover(s, 1.4, None, p, b)[1] is None, update_takeover(s, 1.6, None, p, b)[1]
    (True, 'handback')
    """
    if is_input(cmd, params, bounds):
        if state.active:
            return Takeover(True, state.since_s, t_s), None
        return Takeover(True, t_s, t_s), "takeover"
    if state.active and t_s - state.last_input_s > params.takeover_timeout_s + _CLOCK_TOL_S:
        return Takeover(False, state.since_s, state.last_input_s), "handback"
    return state, None
