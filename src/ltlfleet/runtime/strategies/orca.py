"""The ``orca`` baseline: the nominal plan following, with velocities from ORCA.

It follows the plan's regions exactly like ``nominal`` (:func:`follow_plan`: the same
waypoint along the plan, the same replan when off route, the same stop when the task is
lost); only the command differs. Each tick :func:`~ltlfleet.control.orca.orca_step` takes
the nominal waypoint as the goal of the preferred velocity, plus a small random
perturbation drawn from a generator seeded by (run seed, robot index, tick) that breaks
exactly symmetric cases; ORCA (pyrvo) avoids the robots and people the robot senses (their
sensed positions and velocities; nothing outside the sensing radius), the static obstacles
and the workspace boundary; the ORCA velocity becomes (v, w); and, with
``orca.route_guard`` (default), the nominal route guard drops forward speed that would
enter a region the route does not allow next. docs/baselines.md has the details.

As a baseline it runs without the safety shield unless the scenario or the eval variant
(``orca+shield``) turns it on (``world.config.BASELINES``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ltlfleet.control.nominal import PlanProgress
from ltlfleet.control.orca import (
    OrcaBody,
    OrcaSolver,
    Vec,
    obstacle_polygons,
    orca_step,
    perturbation,
)
from ltlfleet.dynamics import Command
from ltlfleet.runtime.strategies import AgentContext, Decision, Observation
from ltlfleet.runtime.strategies.nominal import (
    NominalMemory,
    follow_plan,
    guard_route,
    plan_waypoint,
)

__all__ = ["OrcaMemory", "OrcaStrategy", "make", "orca_bodies"]

OrcaMemory = tuple[NominalMemory, Vec]
"""The nominal memory and the ORCA velocity chosen last tick (the virtual velocity)."""

_STILL: Vec = (0.0, 0.0)


def orca_bodies(ctx: AgentContext, obs: Observation) -> tuple[OrcaBody, ...]:
    """The sensed robots and people as ORCA bodies; people's radii get ``people_margin_m``."""
    margin = ctx.orca.people_margin_m
    return tuple(
        OrcaBody((d.position.x_m, d.position.y_m), (d.vx_mps, d.vy_mps),
                 d.radius_m + (margin if d.kind == "person" else 0.0))
        for d in (*obs.robots, *obs.people)
    )  # fmt: skip


@dataclass(frozen=True, slots=True, eq=False)
class OrcaStrategy:
    """Plan following with ORCA velocities; the memory is :data:`OrcaMemory`."""

    solver: OrcaSolver
    channels: tuple[str, ...] = ()

    def initial_memory(self) -> OrcaMemory:
        return (None, _STILL)

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: OrcaMemory
    ) -> Decision[OrcaMemory]:
        passed, virtual = memory
        chosen: list[Vec] = []

        def drive(
            c: AgentContext, o: Observation, progress: PlanProgress, m: int | None
        ) -> tuple[Command, int | None]:
            cmd, m, u = self.drive(c, o, progress, m, virtual)
            chosen.append(u)
            return cmd, m

        d = follow_plan(ctx, obs, passed, drive)
        u = chosen[-1] if chosen else _STILL  # nothing driven: the task is lost, stopped
        return Decision(d.command, (d.memory, u), d.plan, d.events)

    def drive(
        self, ctx: AgentContext, obs: Observation, progress: PlanProgress,
        passed: int | None, virtual: Vec,
    ) -> tuple[Command, int | None, Vec]:  # fmt: skip
        """The ORCA command toward the nominal waypoint, the passed-centre memory and the
        new virtual velocity."""
        pose = obs.pose
        point, passed, allowed = plan_waypoint(ctx, pose, progress, passed)
        tick = round(obs.time_s / ctx.dt_s)
        cmd, u = orca_step(
            self.solver, pose, point, virtual_velocity=virtual,
            last_v_mps=obs.last_command.v_mps, others=orca_bodies(ctx, obs),
            radius_m=ctx.footprint_radius_m, bounds=ctx.bounds, nominal=ctx.nominal,
            dt_s=ctx.dt_s,
            noise=perturbation(ctx.seed, ctx.index, tick, ctx.orca.perturbation_mps),
        )  # fmt: skip
        if ctx.orca.route_guard:
            cmd = guard_route(ctx, pose, point, cmd, allowed)
        return cmd, passed, u


def make(ctx: AgentContext) -> OrcaStrategy:
    """Factory registered as ``orca`` (needs pyrvo: extra ``baselines``)."""
    polygons = obstacle_polygons(ctx.workspace, boundary=ctx.orca.boundary)
    return OrcaStrategy(OrcaSolver(polygons, ctx.orca, ctx.dt_s))
