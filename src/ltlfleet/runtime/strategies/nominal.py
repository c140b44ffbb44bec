"""The ``nominal`` strategy: follow the plan with the nominal controller, ignore everyone.

It drives to the centre of the plan's next region (``obs.progress.target``) with
:func:`~ltlfleet.control.nominal.nominal_command`. If the robot ended up in a region
off its route (``progress.deviated``, e.g. after a person pushed it or a human drove
it there), it replans from its current (region, Büchi set), which keeps the task's
progress. If the task is already lost (the robot is in a trap state: no accepting run
remains from its (region, Büchi set), e.g. a person pushed it into a forbidden region),
there is nothing to replan for and any motion is aimless: it stops (``Command(0, 0)``)
and records one ``hold`` event saying why (:func:`task_lost`, :func:`lost_event`; the
other strategies use the same test). Being lost is absorbing in the product, so it stays
stopped; the run goes on for everyone else. It reacts to no robot and no person: this is the
baseline the paper's strategies improve on, and the controller the others fall back to.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Final, Literal

from ltlfleet.control.nominal import (
    PlanProgress,
    nominal_command,
    nominal_waypoint,
    route_guard,
    route_regions,
    start_progress,
)
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose, distance_segment_shape, wrap_angle
from ltlfleet.planning import optimal_plan
from ltlfleet.runtime.strategies import AgentContext, Decision, Event, Observation

__all__ = ["LOST", "Drive", "NominalMemory", "NominalStrategy", "follow_plan", "guard_route",
           "lost_event", "make", "nominal_drive", "plan_waypoint", "task_lost"]

LOST: Final = "lost"
"""The nominal memory once the task is lost: the robot holds still for good."""

NominalMemory = int | Literal["lost"] | None
"""The region whose centre was passed (None: none yet), or :data:`LOST`."""


def task_lost(ctx: AgentContext, obs: Observation) -> bool:
    """Whether no accepting run remains from the robot's (region, Büchi set): a trap state.

    An empty Büchi set is lost wherever the robot is; otherwise the robot must be in a
    free region whose potential is infinite. A blocked region (an obstacle: the product
    has no state there, so its potential is always infinite) is not a trap, and off the
    map (region None) is not judged here: the robot may still come back to its route.
    """
    if not obs.buchi:
        return True
    region = obs.region
    return (
        region is not None
        and region not in ctx.workspace.blocked
        and not ctx.task.potential(region, obs.buchi) < math.inf
    )


def lost_event(ctx: AgentContext, obs: Observation) -> Event:
    """The ``hold`` event a strategy records when it stops because the task is lost."""
    where = ctx.ts.names[obs.region] if obs.region is not None else "off the map"
    return Event(
        "hold",
        f"task lost in {where} (trap state: no accepting run remains, nothing to replan "
        "for): stopped",
    )


@dataclass(frozen=True, slots=True)
class NominalStrategy:
    """Plan following without reaction; the memory is :data:`NominalMemory`."""

    channels: tuple[str, ...] = ()

    def initial_memory(self) -> NominalMemory:
        return None

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: NominalMemory
    ) -> Decision[NominalMemory]:
        return follow_plan(ctx, obs, memory, lambda c, o, p, m: nominal_drive(c, o.pose, p, m))


Drive = Callable[[AgentContext, Observation, PlanProgress, int | None],
                 tuple[Command, int | None]]  # fmt: skip
"""How a plan-following strategy drives along ``progress`` (memory: the passed centre)."""


def follow_plan(
    ctx: AgentContext, obs: Observation, memory: NominalMemory, drive: Drive
) -> Decision[NominalMemory]:
    """The nominal plan following with ``drive`` making the command: stop for good when
    the task is lost (one ``hold`` event), replan from where the robot is when it left
    its route (a ``replan`` event, then drive the fresh plan from its centre), else drive.
    ``nominal`` and the baselines that follow the plan the same way (``orca``) use it."""
    if task_lost(ctx, obs):
        events = () if memory == LOST else (lost_event(ctx, obs),)  # once per episode
        return Decision(Command(), LOST, None, events)
    if isinstance(memory, str):  # no longer lost (it can only have left the map)
        memory = None
    progress = obs.progress
    region = obs.region
    if progress.deviated and region is not None:
        plan = optimal_plan(ctx.task, region, obs.buchi, gamma=ctx.gamma)
        event = Event("replan", f"off route in {ctx.ts.names[region]}: replanned from there")
        fresh = start_progress(plan, region)
        cmd, passed = drive(ctx, obs, fresh, None)  # its centre first
        return Decision(cmd, passed, plan, (event,))
    cmd, passed = drive(ctx, obs, progress, memory)
    return Decision(cmd, passed)


def nominal_drive(
    ctx: AgentContext, pose: Pose, progress: PlanProgress, passed: int | None
) -> tuple[Command, int | None]:
    """The nominal command along ``progress`` and the updated passed-centre memory.

    Other strategies call this when nothing needs avoiding. The command goes through
    :func:`guard_route`.
    """
    point, passed, allowed = plan_waypoint(ctx, pose, progress, passed)
    cmd = nominal_command(pose, point, ctx.nominal, ctx.bounds)
    return guard_route(ctx, pose, point, cmd, allowed), passed


def plan_waypoint(
    ctx: AgentContext, pose: Pose, progress: PlanProgress, passed: int | None
) -> tuple[Point, int | None, frozenset[int]]:
    """The nominal waypoint along ``progress`` (a region centre or a via point), the
    updated passed-centre memory, and the regions the route allows next."""
    allowed = route_regions(progress, ctx.task.ts.side_regions(progress.last, progress.target))
    via = _via(ctx, pose, progress, allowed)
    point, passed = nominal_waypoint(progress, pose, ctx.centres, ctx.nominal, passed, via)
    return point, passed, allowed


def guard_route(
    ctx: AgentContext, pose: Pose, point: Point, cmd: Command, allowed: frozenset[int]
) -> Command:
    """``cmd`` through :func:`~ltlfleet.control.nominal.route_guard`: it never moves the
    robot into a region its route does not allow next (it turns on the spot instead),
    unless the robot already heads straight at the waypoint ``point`` (within
    ``_STRAIGHT_RAD``) -- then the route itself crosses that region (a non-convex
    polygon) and stopping would stall."""
    err = wrap_angle(math.atan2(point.y_m - pose.y_m, point.x_m - pose.x_m) - pose.theta_rad)
    if abs(err) > _STRAIGHT_RAD:
        cmd = route_guard(
            pose, cmd, allowed, ctx.workspace.region_index_at, dt_s=ctx.dt_s, bounds=ctx.bounds
        )
    return cmd


def _via(
    ctx: AgentContext, pose: Pose, progress: PlanProgress, allowed: frozenset[int]
) -> Point | None:
    """Line of sight along the move's route (polygon regions; None on grids): the last of
    its via points and the target's centre that the robot can drive to straight without
    coming within the footprint radius of a region the route does not allow or of an
    obstacle; the first via point if none."""
    if progress.stepped_back:
        return None
    vias = ctx.task.ts.via_points(progress.last, progress.target)
    if not vias:
        return None
    here, goal = pose.point, ctx.centres[progress.target]
    ws = ctx.workspace
    others = [r.shape for k, r in enumerate(ws.regions) if k not in allowed] + list(ws.obstacles)
    clear = ctx.footprint_radius_m
    for p in (goal, *(Point(x, y) for x, y in reversed(vias))):
        if all(distance_segment_shape(here, p, s) > clear for s in others):
            return None if p is goal else p
    return Point(*vias[0])


_STRAIGHT_RAD: Final = 0.02


def make(ctx: AgentContext) -> NominalStrategy:
    """Factory registered as ``nominal``."""
    return NominalStrategy()
