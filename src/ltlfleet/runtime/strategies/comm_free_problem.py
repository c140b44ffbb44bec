"""What the communication-free MPC is asked each tick: the problem of eq. (3) from what the
robot senses (nearest static shapes, tracked and extrapolated discs, the passing rule,
the trap regions to keep out of).
"""

from __future__ import annotations

import math

from ltlfleet.control.mpc.controller import (
    MovingDisc,
    MpcProblem,
)
from ltlfleet.control.mpc.passing import PassingRule, in_the_way, passing_point
from ltlfleet.control.mpc.problem import shape_distance
from ltlfleet.geometry import Box, Point, Pose, Shape
from ltlfleet.planning import avoid_regions
from ltlfleet.runtime.strategies import (
    AgentContext,
    Observation,
    SensedDisc,
)

__all__ = [
    "DISC_TIERS",
    "MAX_STATIC",
    "MAX_TRAPS",
    "discs_in_the_way",
    "extrapolate",
    "max_planes",
    "mpc_problem_for",
    "passing_rule",
    "smooth_velocity",
    "static_shapes",
    "track_discs",
]

MAX_SENSED = 4
DISC_TIERS = (1, 2, MAX_SENSED)
MAX_STATIC = 4
MAX_TRAPS = 4


def static_shapes(ctx: AgentContext) -> tuple[Shape, ...]:
    """Known static obstacles: obstacle shapes and the shapes of blocked regions."""
    ws = ctx.workspace
    return tuple(ws.obstacles) + tuple(ws.regions[i].shape for i in sorted(ws.blocked))



def _nearest(shapes: tuple[Shape, ...], p: Point, reach_m: float, k: int) -> tuple[Shape, ...]:
    scored = sorted(
        ((shape_distance(p, s), i) for i, s in enumerate(shapes)), key=lambda t: t
    )
    return tuple(shapes[i] for d, i in scored[:k] if d <= reach_m)



def mpc_problem_for(
    ctx: AgentContext, obs: Observation, target: int, *, max_sensed: int = MAX_SENSED,
    max_static: int = MAX_STATIC, max_traps: int = MAX_TRAPS,
    discs: tuple[SensedDisc, ...] | None = None, goal: Point | None = None,
    beside: frozenset[str] = frozenset(), band_m: float = 0.0,
) -> MpcProblem:
    """The instance of eq. (3) for this robot and tick, X_des = region ``target``.


    Only the nearest sensed discs, static shapes and trap regions that the robot could
    reach within the horizon (plus a metre) fill the solver's fixed slots. ``discs``
    replaces the sensed robots and people (e.g. with recently lost ones added); ``goal``
    replaces the centre of X_des as the tracked point (a detour through a shared edge),
    without the terminal condition. The robots named in ``beside`` (waiting for this one at
    a crossing, driving away from it, standing clear of its way) are not passed by the
    right-hand rule, and their penalty is cut off at ``crossing_influence_m``. A passing
    point is taken only with ``band_m`` to spare (:func:`passing_point`).
    """
    p = obs.pose.point
    reach = ctx.bounds.v_max_mps * ctx.mpc.horizon_s + 1.0
    found = obs.robots + obs.people if discs is None else discs
    sensed = sorted(found, key=lambda d: d.position.distance_to(p))
    moving = tuple(d.disc for d in sensed[:max_sensed])
    traps_idx = sorted(avoid_regions(ctx.task, obs.buchi, obs.region)) if obs.buchi else []
    traps = tuple(ctx.workspace.regions[i].shape for i in traps_idx)
    region = ctx.workspace.regions[target]
    static = _nearest(static_shapes(ctx), p, reach, max_static)
    near_traps = _nearest(traps, p, reach, max_traps)
    robots = tuple(m for m, d in zip(moving, sensed, strict=False)
                   if d.kind == "robot" and d.name not in beside)
    passing = passing_point(obs.pose, ctx.centres[target], robots, passing_rule(ctx),
                            workspace=ctx.workspace.bounds, static=static, traps=near_traps,
                            band_m=band_m)
    aim = ctx.centres[target] if goal is None else goal
    passing = passing if goal is None else None
    return MpcProblem(
        target=aim if passing is None else passing,
        target_region=region.shape if passing is None and goal is None else None,
        moving=moving,
        static=static,
        traps=near_traps,
        workspace=ctx.workspace.bounds,
        robot_radius_m=ctx.footprint_radius_m,
        robots=frozenset(j for j, d in enumerate(sensed[:max_sensed]) if d.kind == "robot"
                         and in_the_way(obs.pose, ctx.centres[target], (d.disc,),
                                        passing_rule(ctx)) is None),  # beside: less berth
        beside=frozenset(j for j, d in enumerate(sensed[:max_sensed]) if d.name in beside),
    )



def passing_rule(ctx: AgentContext) -> PassingRule:
    """The right-hand passing rule for this robot (``mpc.clearance_m``, ``mpc.pass_gap_m``)."""
    return PassingRule(ctx.footprint_radius_m, clearance_m=ctx.mpc.clearance_m,
                       gap_m=ctx.mpc.pass_gap_m)



def discs_in_the_way(
    ctx: AgentContext, pose: Pose, target: int, discs: tuple[SensedDisc, ...]
) -> frozenset[str]:
    """Names of the *robots* in the way to the centre of region ``target`` (being passed).


    Only robots: a robot that left the sensing disc while being passed is, by the same
    rule, passing too, so keeping it where it was last seen is a fair guess. A person is
    not bound by the rule; a lost person is extrapolated for ``hold_s`` as before.
    """
    rule = passing_rule(ctx)
    goal = ctx.centres[target]
    return frozenset(
        d.name for d in discs
        if d.kind == "robot" and in_the_way(
            pose, goal, (MovingDisc(d.position.x_m, d.position.y_m, d.radius_m),), rule
        ) is not None
    )



def max_planes(ctx: AgentContext) -> int:
    shapes = static_shapes(ctx) + tuple(r.shape for r in ctx.workspace.regions)
    return max([4] + [len(s.vertices()) for s in shapes if not isinstance(s, Box)])



FALSIFY_MARGIN_M = 0.1
"""A held disc this far inside the sensing disc, and not sensed, is known to be gone."""


def track_discs(
    previous: tuple[tuple[SensedDisc, float], ...], obs: Observation, hold_s: float, *,
    passing: frozenset[str] = frozenset(), pass_hold_s: float = 0.0,
    sensing_radius_m: float | None = None,
) -> tuple[tuple[SensedDisc, float], ...]:
    """The discs sensed now (stamped now), plus those lost less than ``hold_s`` ago, and
    those lost less than ``pass_hold_s`` ago that were in the way (names in ``passing``).


    Keeping a disc that just left the sensing disc for a moment (extrapolated at its last
    velocity) stops the MPC and the nominal controller from taking turns at the edge of
    the disc -- the MPC backs off, the obstacle drops out of range, the nominal controller
    drives back in -- which would otherwise be a standoff. A disc being passed is kept
    longer: otherwise the nominal controller, back in charge, steers the robot back onto
    the line through the cell centres and undoes the sidestep of the pass.

    With ``sensing_radius_m``, a held disc whose assumed position (the last one for a
    disc being passed, else extrapolated) lies :data:`FALSIFY_MARGIN_M` or more inside
    the sensing disc is dropped: were it there, it would be sensed. A robot that drove
    on was otherwise kept as a ghost where it was lost, and the MPC stood in front of
    the empty spot (eval ``crowd-0000``: 4 s, again and again, and the standoff rule
    backed robots away from ghosts).
    """
    now = obs.robots + obs.people
    names = {d.name for d in now}
    last = {d.name: d for d, _ in previous}
    now = tuple(smooth_velocity(last.get(d.name), d) for d in now)
    kept = tuple(
        (d, seen) for d, seen in previous
        if d.name not in names and (obs.time_s - seen <= hold_s
                                    or (d.name in passing and obs.time_s - seen <= pass_hold_s))
    )
    if sensing_radius_m is not None:
        here, inner = obs.pose.point, sensing_radius_m - FALSIFY_MARGIN_M
        kept = tuple(
            (d, seen) for d, seen in kept
            if extrapolate(d, seen, obs.time_s, 0.0 if d.name in passing else math.inf)
            .position.distance_to(here) > inner
        )
    return tuple((d, obs.time_s) for d in now) + kept



ROBOT_VELOCITY_GAIN = 0.25
"""Weight of the newest sensed velocity of a robot in its running estimate (the rest is
the previous estimate): an exponential moving average with a time constant of about
four ticks."""


def smooth_velocity(previous: SensedDisc | None, now: SensedDisc) -> SensedDisc:
    """``now`` with the velocity of a *robot* averaged with its previous estimate.

    Two comm-free robots a little closer than their sensing radius, each predicting the
    other forward at the velocity it sensed this tick, can lock into a period-two
    cycle: A sees B come at it and backs off, B sees A back off and comes on, and the
    next tick both reverse (corridor-0016 of the sweep: two robots 0.64 m apart,
    +-0.35 m/s every tick for 150 s, neither task progressing). The average of a
    velocity that flips sign every tick is near zero, so the prediction stops
    flipping; a robot that really drives on is followed within a second. People are
    left as sensed: they do not react to the robot, and a walker who turns must be
    seen turning at once.
    """
    if previous is None or now.kind != "robot" or previous.kind != "robot":
        return now
    a = ROBOT_VELOCITY_GAIN
    vx = a * now.vx_mps + (1.0 - a) * previous.vx_mps
    vy = a * now.vy_mps + (1.0 - a) * previous.vy_mps
    return SensedDisc(now.kind, now.name, now.position, vx, vy, now.radius_m)


def extrapolate(d: SensedDisc, seen_s: float, now_s: float, max_s: float = math.inf
                 ) -> SensedDisc:
    """The disc moved on at its last velocity for ``now_s - seen_s`` (at most ``max_s``)."""
    dt = min(now_s - seen_s, max_s)
    if dt <= 0.0:
        return d
    p = Point(d.position.x_m + d.vx_mps * dt, d.position.y_m + d.vy_mps * dt)
    return SensedDisc(d.kind, d.name, p, d.vx_mps, d.vy_mps, d.radius_m)
