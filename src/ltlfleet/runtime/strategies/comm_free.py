"""The ``comm-free`` strategy: the paper's communication-free replanning (section III-B).

Every tick, if the robot senses any other robot or person inside its sensing disc
B(p_i, R_i), the model predictive controller of eq. (3) drives it: it tracks X_des, the
next region of the current plan, keeps away from the sensed discs (predicted forward at
their sensed velocity), the known static obstacles and the trap regions of its current
Büchi set. Otherwise the nominal controller drives. Each switch from nominal to MPC is a
replanning *activation* (the paper counts 14 in its 120 s experiment); the strategy emits
an ``mpc_activation`` event for each and keeps the count in its memory. A failed solve
gives the safe stop ``Command(0, 0)`` and a ``solver_failure`` event; it never raises.

Two robots meeting head-on would mirror each other forever (back off, come back, in
step); the right-hand passing rule (:mod:`ltlfleet.control.mpc.passing`) breaks that
symmetry without communication: a robot in the way makes the MPC track a point beside
it on the right, and a robot being passed is held in view for ``pass_hold_s`` at its
last position so the nominal controller does not undo the sidestep (docs/mpc.md).

Where the passing rule has no room (a one-cell corridor, a door), the message-free
standoff rule of :mod:`ltlfleet.runtime.strategies.comm_free_standoff` decides which
robot gives way (a replan with the other's region masked, or backing into a refuge).
Every command, MPC or nominal, then passes the guard: no tick of forward motion onto a
static obstacle or blocked region, out of the workspace, or into a trap region of the
current Büchi set (:func:`~ltlfleet.coordination.motion.wall_stop`,
:func:`~ltlfleet.coordination.motion.trap_stop`). Between polygon regions whose centre
line cuts a blocked region, the robot (nominal or MPC) aims through their shared edge
(:func:`~ltlfleet.coordination.motion.detour_point`).

Deviations from the route (the MPC may push the robot into a region off its plan) are
handled as by the nominal strategy: replan from the current (region, Büchi set).

The solver is built once per robot in :func:`make`; the memory carries the warm start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from ltlfleet.control.mpc.controller import (
    MpcResult,
    MpcSolver,
    MpcWarmStart,
    build_mpc,
)
from ltlfleet.control.nominal import (
    PlanProgress,
    nominal_command,
    nominal_waypoint,
    start_progress,
    two_way_command,
)
from ltlfleet.coordination.motion import detour_point, trap_stop, wall_stop
from ltlfleet.coordination.standoff import cut_regions
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose, distance_point_shape
from ltlfleet.planning import Plan, avoid_regions
from ltlfleet.runtime.strategies import (
    AgentContext,
    Decision,
    Event,
    Observation,
    SensedDisc,
)
from ltlfleet.runtime.strategies.comm_free_crossing import (
    beside_the_way,
    let_pass,
    waits_for_me,
)
from ltlfleet.runtime.strategies.comm_free_problem import (
    DISC_TIERS,
    MAX_STATIC,
    MAX_TRAPS,
    discs_in_the_way,
    extrapolate,
    max_planes,
    mpc_problem_for,
    static_shapes,
    track_discs,
)
from ltlfleet.runtime.strategies.comm_free_standoff import (
    Standoff,
    meet,
    resolve,
    retreat_target,
    update_stall,
)
from ltlfleet.runtime.strategies.nominal import NominalStrategy, task_lost

__all__ = ["CommFreeMemory", "CommFreeStrategy", "make", "mpc_problem_for", "static_shapes"]

DETOUR_MARGIN_M = 0.03  # clearance asked of the straight line to the next waypoint
STILL_MPS, STILL_RADPS = 0.02, 0.05  # a command this small stands still
DEEPER_M = 0.25  # how far into a region before the MPC heads back where it came from
PASS_BAND_M = 0.1  # the room a passing point needs beyond the footprint, unless passing


@dataclass(frozen=True, slots=True)
class CommFreeMemory:
    """Whether the MPC drove last tick, its warm start, the counters, and the nominal
    strategy's own memory (kept up to date on every tick)."""

    active: bool = False
    warm: MpcWarmStart | None = None
    activations: int = 0
    solves: int = 0
    failures: int = 0
    last: MpcResult | None = None
    nominal: Any = None
    tracked: tuple[tuple[SensedDisc, float], ...] = ()
    passing: frozenset[str] = frozenset()
    standoff: Standoff = field(default_factory=Standoff)
    deep_in: int | None = None  # the region the robot has gone DEEPER_M into (_deeper)
    aside: bool = False  # the MPC tracked a passing point last tick


@dataclass(frozen=True, slots=True, eq=False)
class CommFreeStrategy:
    """MPC when something is sensed, nominal otherwise; memory: :class:`CommFreeMemory`."""

    solvers: tuple[MpcSolver, ...]  # by increasing number of disc slots
    nominal: NominalStrategy
    channels: tuple[str, ...] = ()

    def initial_memory(self) -> CommFreeMemory:
        return CommFreeMemory()

    def solver_for(self, n_discs: int) -> MpcSolver:
        """The smallest built MPC with room for ``n_discs`` (the largest if none has):
        every slot costs Hessian evaluations, so fewer slots solve faster."""
        for solver in self.solvers:
            if solver.layout.max_obstacles >= n_discs:
                return solver
        return self.solvers[-1]

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: CommFreeMemory
    ) -> Decision[CommFreeMemory]:
        tracked = track_discs(memory.tracked, obs, ctx.mpc.hold_s,
                              passing=_still_passing(obs, memory),
                              pass_hold_s=ctx.mpc.pass_hold_s,
                              sensing_radius_m=ctx.sensing_radius_m)
        memory = replace(memory, standoff=meet(memory.standoff, ctx, obs, cut_regions(ctx.ts)))
        if memory.standoff.retreating and not task_lost(ctx, obs) and obs.region is not None:
            plan_target = obs.progress.target
            standoff, refuge = retreat_target(
                ctx, obs, memory.standoff,
                lambda d: bool(discs_in_the_way(ctx, obs.pose, plan_target, (d,))),
            )
            mem = replace(memory, standoff=standoff)
            if refuge is not None and tracked:  # backing off: the plan waits (no replan)
                return self._drive(ctx, obs, mem, tracked, refuge, None, [])
            if refuge is not None:  # through the shared edge where a wall cuts the line
                goal = ctx.centres[refuge]
                via = detour_point(ctx.workspace, obs.pose.point, obs.region, refuge, goal,
                                   footprint_m=ctx.footprint_radius_m, margin_m=DETOUR_MARGIN_M)
                cmd = drive_to(obs.pose, via or goal, ctx)
                mem = replace(mem, active=False, warm=None, last=None, tracked=(),
                              passing=frozenset())
                return Decision(self._guard(ctx, obs, cmd), mem)
            memory = mem
        elif memory.standoff.retreating:
            memory = replace(memory, standoff=memory.standoff.cleared(obs.time_s))
        base = self.nominal.decide(ctx, obs, memory.nominal)
        progress = obs.progress
        if base.plan is not None and obs.region is not None:
            progress = start_progress(base.plan, obs.region)
        target = progress.target
        standoff = update_stall(memory.standoff, target, obs.pose.point, ctx.centres[target],
                                obs.time_s)  # runs on in nominal mode: backing off and
        deeper, deep_in = _deeper(ctx, obs, progress, memory.deep_in)
        memory = replace(memory, deep_in=deep_in)
        if not tracked:  # coming back at the edge of the sensing disc is no progress
            mem = replace(memory, active=False, warm=None, last=None, nominal=base.memory,
                          tracked=(), passing=frozenset(), standoff=standoff)
            cmd = _follow(ctx, obs, progress, memory.nominal, base.command)
            safe = self._guard(ctx, obs, cmd)
            if safe.v_mps == 0.0 and cmd.v_mps != 0.0:  # the straight line is barred:
                safe = self._guard(ctx, obs, base.command)  # via the region's centre
            return Decision(safe, mem, base.plan, base.events)
        held = tuple(d for d, seen in tracked if seen < obs.time_s)
        verdict = resolve(ctx, obs, standoff, cut_regions(ctx.ts), held)
        plan, events = base.plan, [*base.events, *verdict.events]
        if verdict.plan is not None and obs.region is not None:
            plan = verdict.plan
            target = start_progress(plan, obs.region).target
        mem = replace(memory, nominal=base.memory, standoff=verdict.standoff)
        if verdict.standoff.retreating:
            _, refuge = retreat_target(ctx, obs, verdict.standoff)
            target = refuge if refuge is not None else target
        elif let_pass(ctx, obs, tracked, target):  # crossing ahead: wait, aimed
            goal = ctx.centres[target]
            turn = nominal_command(obs.pose, goal, ctx.nominal, ctx.bounds).w_radps
            let = {d.name for d, seen in tracked if seen == obs.time_s}
            mem = replace(mem, active=False, warm=None, last=None, tracked=tracked,
                          passing=mem.passing - let)  # they drive on: extrapolate them
            return Decision(Command(0.0, turn), mem, plan, tuple(events))
        aim = deeper if target == progress.target else None
        return self._drive(ctx, obs, mem, tracked, target, plan, events, aim)

    def _drive(
        self, ctx: AgentContext, obs: Observation, memory: CommFreeMemory,
        tracked: tuple[tuple[SensedDisc, float], ...], target: int, plan: Plan | None,
        events: list[Event], aim: Point | None = None,
    ) -> Decision[CommFreeMemory]:
        """The MPC towards region ``target`` (tracking ``aim`` instead, if given) around the
        tracked discs, then the guard."""
        activations = memory.activations
        if not memory.active:
            activations += 1
            names = ", ".join(d.name for d, _ in tracked)  # sensed now or held
            events.append(Event("mpc_activation", f"#{activations}: sensed {names}"))
        # A lost disc being passed is kept where it was last seen (the MPC predicts it on
        # from there at its last velocity); others are extrapolated for hold_s. A robot
        # that waits for this one at a crossing is predicted standing.
        waiting = frozenset(d.name for d, _ in tracked if waits_for_me(ctx, obs, d))
        discs = tuple(
            extrapolate(replace(d, vx_mps=0.0, vy_mps=0.0) if d.name in waiting else d, seen,
                        obs.time_s, 0.0 if d.name in memory.passing else math.inf)
            for d, seen in tracked
        )
        goal = ctx.centres[target]
        beside = beside_the_way(ctx, obs, discs, goal, waiting)  # docs/mpc.md, crossings
        passing = discs_in_the_way(ctx, obs.pose, target, discs) - beside
        solver = self.solver_for(len(discs))
        lay = solver.layout
        via = detour_point(ctx.workspace, obs.pose.point, obs.region, target, goal,
                           footprint_m=ctx.footprint_radius_m, margin_m=DETOUR_MARGIN_M)
        # Hysteresis: a passing point moves with the robot; taken and dropped at one
        # threshold, the MPC drove forwards and backwards in turn, every tick (seed 37,
        # corridor-0001: robot0 locked 3 s on the R10/R11 edge at +-0.35 m/s).
        band = 0.0 if memory.active and memory.aside else PASS_BAND_M
        problem = mpc_problem_for(ctx, obs, target, discs=discs, max_sensed=lay.max_obstacles,
                                  max_static=lay.max_static, max_traps=lay.max_traps,
                                  goal=via or aim, beside=beside, band_m=band)
        aside = problem.target_region is None and (via or aim) is None
        result = solver.solve(obs.pose, problem, memory.warm if memory.active else None)
        failures = memory.failures
        if not result.status.ok:
            failures += 1
            events.append(Event("solver_failure", f"{result.status.value}: {result.message}"))
        mem = replace(memory, active=True, warm=result.warm, activations=activations,
                      solves=memory.solves + 1, failures=failures, last=result,
                      tracked=tracked, passing=passing, aside=aside)
        command = result.command
        if not (math.isfinite(command.v_mps) and math.isfinite(command.w_radps)):
            command = Command()
        return Decision(self._guard(ctx, obs, command), mem, plan, tuple(events))

    @staticmethod
    def _guard(ctx: AgentContext, obs: Observation, cmd: Command) -> Command:
        """No tick of motion onto a wall, out of the workspace or into a trap region."""
        cmd = wall_stop(ctx.workspace, obs.pose, cmd, footprint_m=ctx.footprint_radius_m,
                        dt_s=ctx.dt_s)
        traps = avoid_regions(ctx.task, obs.buchi, obs.region) if obs.buchi else frozenset()
        return trap_stop(ctx.workspace, obs.pose, cmd, traps, dt_s=ctx.dt_s)


def _deeper(ctx: AgentContext, obs: Observation, progress: PlanProgress,
            deep_in: int | None) -> tuple[Point | None, int | None]:
    """The point for the MPC to track instead of the target (or None), and the new
    ``deep_in``: the region the robot is in once it has been :data:`DEEPER_M` inside it
    since it entered.

    While the plan sends the robot back to the region it came from, the MPC drives to
    the centre of the region it is in until it is :data:`DEEPER_M` from the region it
    came from, once per entry. The MPC drives both ways: on the shared edge of two
    regions the plan alternates between, it crossed the edge back every tick, each
    crossing a visit (eval ``corridor-0054`` of seed 17: 616 "cycles" in 180 s at
    +-0.35 m/s). The nominal controller first drives to the centre of each region it
    enters; going :data:`DEEPER_M` in bounds a visit's cost whatever stands at the centre.
    Once per entry: asked again at every tick, the rule flipped at its threshold, in
    for one tick and back for the next (seed 31, ``rooms-0044``: two robots locked at
    +-0.35 m/s for 150 s).
    """
    region = obs.region
    deep = deep_in if deep_in == region else None
    if (region is None or deep is not None or progress.previous != progress.target
            or region != progress.last):
        return None, deep
    back = ctx.workspace.regions[progress.target].shape
    if distance_point_shape(obs.pose.point, back) >= DEEPER_M:
        return None, region
    return ctx.centres[region], None


def _still_passing(obs: Observation, memory: CommFreeMemory) -> frozenset[str]:
    """The robots being passed, unless nothing is sensed and the robot stood still last
    tick: then no pass is under way and a robot lost from sight is held only for
    ``hold_s``, not ``pass_hold_s``. The longer hold keeps the MPC finishing a sidestep;
    a robot lost 1.2 m away was otherwise held there for 6 s while the MPC stood still
    in front of the empty spot, again and again (eval ``rooms-0001`` of seed 7, robot0:
    4-5 s at a time, 4 times in 60 s)."""
    last = obs.last_command
    still = abs(last.v_mps) < STILL_MPS and abs(last.w_radps) < STILL_RADPS
    if memory.active and still and not (obs.robots or obs.people):
        return frozenset()
    return memory.passing


def _follow(ctx: AgentContext, obs: Observation, progress: PlanProgress, passed: Any,
            command: Command) -> Command:
    """The nominal ``command``, unless the straight line to its waypoint cuts through an
    obstacle or blocked region: then towards the :func:`detour_point` (polygon regions).

    Where the robot can move to its target from the region it is in, it aims at the
    target's centre straight away (as local-comm does), not first at the centre of its
    own region: after the MPC pushed it back across a boundary, or its centre clipped the
    route region it came from (a diagonal passes the corner of two other cells), the
    nominal waypoint sends it back to a centre it has passed and it turns round on the
    spot, again after every encounter (warehouse_obstacles.yaml: rosie1 spent most of a
    run turning on a corner and completed no cycle in 120 s). Not on the way back to the
    region it came from: there it first passes its own region's centre (the nominal
    waypoint), else, driving both ways (:func:`drive_to`), it would cross their shared
    edge back and forth every tick (exp3: 671 "cycles" in 200 s). If the guard bars the
    straight line, the caller falls back to the nominal waypoint.
    """
    region = obs.region
    if region is None or task_lost(ctx, obs) or progress.stays:
        return command
    was = passed if isinstance(passed, int) else None
    goal, _ = nominal_waypoint(progress, obs.pose, ctx.centres, ctx.nominal, was)
    back = progress.previous == progress.target and region == progress.last
    if not back and ctx.ts.move_cost(region, progress.target) < math.inf:
        goal = ctx.centres[progress.target]
    via = detour_point(ctx.workspace, obs.pose.point, region, progress.target, goal,
                       footprint_m=ctx.footprint_radius_m, margin_m=DETOUR_MARGIN_M)
    return drive_to(obs.pose, via or goal, ctx)


def drive_to(pose: Pose, goal: Point, ctx: AgentContext) -> Command:
    """The nominal turn-then-go command towards ``goal``, driven backwards when the goal
    lies behind (:func:`~ltlfleet.control.nominal.two_way_command`).

    The unicycle drives both ways (the MPC backs off at full speed); turning on the spot
    at ``w_max`` (0.35 rad/s) costs 9 s for a half turn. In the seed-7 eval misses the
    comm-free robots stood turning for 27-47 s of 180 s, much of it after MPC
    encounters, which leave the robot facing wherever its back-off left it; reversing
    only there (back to the target the MPC drove to), the seed-41 corridor misses still
    turned on the spot for 30-50 s of 180 s, at every goal that sends them back the way
    they came. :func:`_follow` keeps the edge between two goals from being crossed back
    and forth.
    """
    return two_way_command(pose, goal, ctx.nominal, ctx.bounds)


def task_has_traps(ctx: AgentContext) -> bool:
    """Whether any Büchi state (alone) or the initial set has trap regions."""
    task = ctx.task
    sets = [frozenset({b}) for b in range(task.nba.num_states)]
    return any(task.trap_regions(b) for b in sets)


def make(ctx: AgentContext) -> CommFreeStrategy:
    """Factory registered as ``comm-free``: builds this robot's MPCs once.

    One solver per tier of disc slots (1, 2, 4: the nearest four sensed discs at most),
    with as many static-shape slots as the workspace has shapes (up to 4) and trap slots
    only if the task has trap regions at all.
    """
    mpc = ctx.mpc
    planes = max_planes(ctx)
    if planes > mpc.max_planes:
        mpc = mpc.model_copy(update={"max_planes": planes})
    n_static = min(MAX_STATIC, len(static_shapes(ctx)))
    n_traps = MAX_TRAPS if task_has_traps(ctx) else 0
    solvers = tuple(
        build_mpc(mpc, ctx.bounds, max_obstacles=k, max_static=n_static, max_traps=n_traps)
        for k in DISC_TIERS
    )
    return CommFreeStrategy(solvers, NominalStrategy())
