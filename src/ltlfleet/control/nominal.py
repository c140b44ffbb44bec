"""The nominal controller: drive a robot region to region along its plan.

Two pure pieces, with the state kept outside them:

* :func:`nominal_command` -- a turn-then-go tracking law towards a waypoint (the
  centre of the next region of the plan). When the heading error exceeds
  ``turn_in_place_rad`` the robot turns on the spot (v = 0); below it the speed blends
  in linearly as the error shrinks, and ramps down inside ``slow_radius_m`` of the
  waypoint. The turn rate is ``heading_gain * error``. Every output is inside the
  input set ``|v| <= v_max``, ``|w| <= w_max``, and v is never negative.

  Why it never cuts through a region the plan does not visit: on a 4-connected grid
  two consecutive regions of a plan share an edge, so their union is a rectangle,
  which is convex. The robot only moves forward while its heading is within
  ``turn_in_place_rad`` of the straight line to the waypoint, so it follows that line
  closely (the deviation is second order in the heading error) and stays inside the
  rectangle. Targets switch when the robot *enters* the next region (it is then on
  the shared edge), so the robot is always in the union of its current region and the
  target region.

* :class:`PlanProgress` -- where the robot is along a prefix-suffix plan: the
  prefix is run once, then the suffix cycle forever. :func:`advance_progress` moves it
  on when the robot enters a region; entering a region that is neither the target nor
  the region last reached marks the progress as ``deviated`` (a strategy then
  replans), unless the caller says the entry keeps the plan (a side region of the
  current move, see :mod:`ltlfleet.planning.drivable`). Completed suffix cycles are
  counted in ``laps``.

* :func:`route_guard` -- the tracking never cuts back: a command whose next pose
  (exactly, by the unicycle step) would lie in a region other than the ones the route
  allows now (:func:`route_regions`: where the robot is, the target, and the side
  regions of the current move) loses its forward speed and only turns. With the
  turn-then-go law a robot that has just crossed into its target near the boundary,
  turning for the next waypoint, would otherwise arc back into the region it left
  (for ``[](A -> X(!A U B))`` that loses the task). Turning on the spot moves no centre,
  so the robot enters no region the route does not allow.

Plan conventions accepted (both occur in the literature): the suffix may or may not
repeat its first region at its end, and the prefix may or may not start with the
robot's current region. Consecutive repeats are collapsed, since staying in a region
is not a move.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Point, Pose, wrap_angle
from ltlfleet.world.config import NominalParams

if TYPE_CHECKING:
    from ltlfleet.planning import Plan

__all__ = [
    "REVERSE_RAD",
    "PlanProgress",
    "advance_progress",
    "nominal_command",
    "nominal_waypoint",
    "route_guard",
    "route_regions",
    "start_progress",
    "two_way_command",
]

_STOP = Command(0.0, 0.0)

REVERSE_RAD = 2.0
"""A target this far off the heading is driven to backwards (:func:`two_way_command`)."""


def nominal_command(
    pose: Pose, target: Point, params: NominalParams, bounds: UnicycleParams
) -> Command:
    """The turn-then-go command that drives ``pose`` towards ``target``.

    >>> from ltlfleet.world.config import NominalParams
    >>> cmd = nominal_command(Pose(0, 0, 0), Point(1, 0), NominalParams(), UnicycleParams())
    >>> (round(cmd.v_mps, 3), round(cmd.w_radps, 3))
    (0.35, 0.0)
    >>> nominal_command(Pose(0, 0, 0), Point(0, 1), NominalParams(), UnicycleParams()).v_mps
    0.0
    """
    dx = target.x_m - pose.x_m
    dy = target.y_m - pose.y_m
    dist = math.hypot(dx, dy)
    if dist <= params.arrive_radius_m:
        return _STOP
    err = wrap_angle(math.atan2(dy, dx) - pose.theta_rad)
    w_max = bounds.w_max_radps
    w = min(w_max, max(-w_max, params.heading_gain * err))
    abs_err = abs(err)
    if abs_err >= params.turn_in_place_rad:
        return Command(0.0, w)
    blend = 1.0 - abs_err / params.turn_in_place_rad
    speed = bounds.v_max_mps * min(1.0, dist / params.slow_radius_m)
    return Command(speed * blend, w)


def two_way_command(
    pose: Pose, target: Point, params: NominalParams, bounds: UnicycleParams
) -> Command:
    """:func:`nominal_command`, driven backwards when ``target`` lies more than
    :data:`REVERSE_RAD` off the heading (along the same straight line).

    The unicycle drives both ways; turning on the spot at ``w_max`` (0.35 rad/s) costs
    9 s a half turn. Callers decide where reversing is allowed: not towards the region
    just left, where backing up shuttles across the shared edge.
    """
    err = wrap_angle(math.atan2(target.y_m - pose.y_m, target.x_m - pose.x_m) - pose.theta_rad)
    if abs(err) <= REVERSE_RAD:
        return nominal_command(pose, target, params, bounds)
    back = Pose(pose.x_m, pose.y_m, wrap_angle(pose.theta_rad + math.pi))
    cmd = nominal_command(back, target, params, bounds)
    return Command(-cmd.v_mps, cmd.w_radps)


def nominal_waypoint(
    progress: PlanProgress,
    pose: Pose,
    centres: Sequence[Point],
    params: NominalParams,
    passed: int | None,
    via: Point | None = None,
) -> tuple[Point, int | None]:
    """The waypoint to drive to, and the region whose centre has been passed.

    After entering a region the robot first drives towards that region's centre, until
    within ``pass_radius_m`` of it; then towards the centre of the next target. So it
    crosses each region well inside it rather than skimming its border (robust to
    chattering on a boundary), and it still never leaves the union of the region it is
    in and the next one: both legs are segments inside a convex union of adjacent cells.
    ``passed`` is the caller's memory (start with None). ``via``, if given, replaces
    the next target's centre on the second leg: the caller passes the move's via point
    (:meth:`~ltlfleet.world.TransitionSystem.via_point`) while the straight line to the
    centre would cut another region.
    """
    last = progress.last
    if progress.stepped_back:
        return centres[last], None  # back into the route region first
    if passed != last:
        c = centres[last]
        if math.hypot(c.x_m - pose.x_m, c.y_m - pose.y_m) > params.pass_radius_m:
            return c, passed
        passed = last
    return (centres[progress.target] if via is None else via), passed


def _collapse(seq: Sequence[int]) -> list[int]:
    out: list[int] = []
    for r in seq:
        if not out or out[-1] != r:
            out.append(int(r))
    return out


@dataclass(frozen=True, slots=True)
class PlanProgress:
    """Position along a plan: the normalised route and the index of the next target.

    ``prefix`` holds the regions still to visit once (after the start region),
    ``cycle`` the suffix cycle (no region repeated back to back, including across the
    wrap-around, and rotated to end where the prefix ends when it passes there).
    ``in_suffix`` and ``index`` locate the current target; ``last`` is the region
    last reached on the route and ``previous`` the one before it; ``here`` is where the
    robot is when that is not ``last`` (it stepped back, or deviated); ``laps`` counts
    completed cycles.
    """

    plan: Plan
    prefix: tuple[int, ...]
    cycle: tuple[int, ...]
    in_suffix: bool
    index: int
    last: int
    laps: int = 0
    deviated: bool = False
    previous: int | None = None
    here: int | None = None
    cornering: bool = False  # ``here`` is a side region of the move last -> target

    @property
    def stepped_back(self) -> bool:
        """Whether the robot is back in the route region before ``last`` (it should return)."""
        return (
            self.here is not None
            and self.here != self.last
            and not self.deviated
            and not self.cornering
        )

    @property
    def target(self) -> int:
        """The region the robot is heading to (``last`` when the plan says stay)."""
        if self.in_suffix:
            return self.cycle[self.index] if self.cycle else self.last
        return self.prefix[self.index]

    @property
    def stays(self) -> bool:
        """Whether the plan asks the robot to stay where it is (a one-region cycle)."""
        return self.in_suffix and self.target == self.last


def _normal_cycle(suffix: Sequence[int], anchor: int | None) -> tuple[int, ...]:
    cyc = _collapse(suffix)
    while len(cyc) > 1 and cyc[-1] == cyc[0]:
        cyc.pop()
    if anchor is not None and anchor in cyc and len(cyc) > 1:
        k = cyc.index(anchor)
        cyc = cyc[k + 1 :] + cyc[: k + 1]  # rotate so that the cycle ends at the anchor
    return tuple(cyc)


def start_progress(plan: Plan, region: int) -> PlanProgress:
    """Progress at the start of ``plan`` for a robot currently in ``region``.

    >>> from types import SimpleNamespace
    >>> p = start_progress(SimpleNamespace(prefix=(0, 1, 2), suffix=(2, 3, 2)), 0)
    >>> p.target, p.cycle
    (1, (3, 2))
    """
    prefix = _collapse(plan.prefix)
    if prefix and prefix[0] == region:
        prefix = prefix[1:]
    anchor = prefix[-1] if prefix else region
    cycle = _normal_cycle(plan.suffix, anchor)
    if not cycle:
        raise ValueError("a plan needs a non-empty suffix")
    progress = PlanProgress(plan, tuple(prefix), cycle, not prefix, 0, region)
    return _skip_reached(progress)


def _step_index(p: PlanProgress) -> PlanProgress:
    if not p.in_suffix:
        if p.index + 1 < len(p.prefix):
            return replace(p, index=p.index + 1)
        return replace(p, in_suffix=True, index=0)
    if p.index + 1 < len(p.cycle):
        return replace(p, index=p.index + 1)
    return replace(p, index=0, laps=p.laps + 1)


def _skip_reached(p: PlanProgress) -> PlanProgress:
    """Skip targets equal to the region just reached (repeats at prefix/suffix joins)."""
    if len(p.cycle) == 1 and p.in_suffix:
        # A one-region cycle (stay forever): standing in it completes the cycle.
        return replace(p, laps=max(p.laps, 1)) if p.target == p.last else p
    for _ in range(len(p.prefix) + len(p.cycle) + 1):
        if p.target != p.last:
            return p
        p = _step_index(p)
    return p


def advance_progress(
    progress: PlanProgress,
    region_entered: int,
    *,
    sides: Sequence[int] = (),
    keeps_plan: bool = True,
) -> PlanProgress:
    """The progress after the robot enters ``region_entered``.

    Reaching the target moves on to the next one (a lap is counted when the cycle's
    last region is reached); going back to the region last reached changes nothing;
    entering one of ``sides`` (the side regions of the move to the target) is tolerated
    as cornering; stepping back into the route region before it (a robot avoiding
    someone on a boundary) is tolerated and recorded in ``here``; any other region
    marks the progress ``deviated``, and so does any entry other than the target's when
    the caller says it does not ``keeps_plan`` (the tracked Büchi set left the plan's).
    This keeps a robot that chatters across a region boundary from replanning on every
    crossing.
    """
    if region_entered == progress.target:
        if progress.in_suffix and len(progress.cycle) == 1:  # arrived where it stays
            return replace(
                progress, last=region_entered, laps=progress.laps + 1, deviated=False,
                here=None, cornering=False,
            )  # fmt: skip
        reached = replace(
            progress, previous=progress.last, last=region_entered, deviated=False,
            here=None, cornering=False,
        )  # fmt: skip
        moved = _step_index(reached)
        return _skip_reached(moved)
    if not keeps_plan:
        return replace(progress, deviated=True, here=region_entered, cornering=False)
    if region_entered == progress.last:
        if progress.deviated or progress.here is not None:
            return replace(progress, deviated=False, here=None, cornering=False)
        return progress
    if region_entered in sides and not progress.deviated:
        return replace(progress, here=region_entered, cornering=True)
    if region_entered == progress.previous and not progress.deviated:
        return replace(progress, here=region_entered, cornering=False)  # one step back
    return replace(progress, deviated=True, here=region_entered, cornering=False)


def route_regions(progress: PlanProgress, sides: Sequence[int] = ()) -> frozenset[int]:
    """The regions the robot may be in next tick: where it is, where it heads, ``sides``.

    ``sides`` are the side regions of the move ``last -> target`` (harmless by the
    task-aware filter). The region the robot just left is not among them unless it is
    where the route sends it back (a step back).
    """
    here = progress.here if progress.here is not None else progress.last
    heading = progress.last if progress.stepped_back else progress.target
    return frozenset((here, heading, *sides))


def route_guard(
    pose: Pose,
    cmd: Command,
    allowed: frozenset[int],
    region_at: Callable[[Point], int | None],
    *,
    dt_s: float,
    bounds: UnicycleParams,
) -> Command:
    """``cmd`` without forward speed if the next pose would be in a region not ``allowed``.

    >>> from ltlfleet.dynamics import UnicycleParams
    >>> at = lambda p: 0 if p.x_m < 1.0 else 1
    >>> route_guard(Pose(0.99, 0, 0), Command(0.3, 0.1), frozenset({0}), at,
    ...             dt_s=0.1, bounds=UnicycleParams())
    Command(v_mps=0.0, w_radps=0.1)
    """
    if cmd.v_mps == 0.0:
        return cmd
    nxt = step_unicycle(pose, cmd, dt_s=dt_s, params=bounds)
    if region_at(nxt.point) in allowed:
        return cmd
    return Command(0.0, cmd.w_radps)
