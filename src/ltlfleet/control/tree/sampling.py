"""Algorithm 1 of the paper (localTrajectoryGeneration): the local sampling tree.

``grow_local_tree`` grows an RRT-like tree from the robot's state ``xi_i`` whose every
node carries the set of Büchi states the robot can be in there, and stops as soon as
an accepted node leaves the sensing disc ``B(p_i, R_i)``; that node is the leaf
``xi_i^f`` and the path root -> leaf is the local trajectory. Line by line:

1. samples ``xi_s`` uniformly from ``SA_i = {(p, theta): p in B(p_i, R_i + eta)}``
   (position uniform over the disc, heading uniform), drawn from the caller's
   ``numpy.random.Generator`` (reproducible);
2. ``nearest``: the node closest to the sample in position;
3. the steering problem ``P(xi_n, xi_s, tau_s)`` (:mod:`ltlfleet.control.tree.steering`);
4. ``trackBuchiStates``: the edge (the exact unicycle arc) is cut into sub-steps of at
   most ``edge_resolution_m``; every region the arc enters, in order (an exact cell
   walk on grids, corners included), updates the set with ``task.advance`` -- the
   house rule "a Büchi edge is taken on the label of the region being entered";
5. the node is kept only if the set is non-empty and ``V_P(region, B) < inf`` (checked
   at every region entered along the edge, not just the end: a state with infinite
   potential cannot be left for a finite one, so this only rejects earlier);
6. ``isObstaclesFree``: the edge keeps the robot footprint from static obstacle
   shapes and blocked regions (hard: the chord ``proj2[xi_n, xi_r]`` less the arc's
   sagitta -- how far the true arc strays from the chord -- must keep the footprint,
   so the check holds for the motion, not only the chord) and from the conflict
   regions ``O_conf`` (soft: footprint plus sagitta from the chord, or, for a robot
   that already stands closer, no loss of the clearance it has); the arc must also
   stay inside the workspace;
7. ``safeMotion``: footprint + ``R_safe`` from every sensed robot and person;
8. stop when an accepted node leaves ``B(p_i, R_i)`` and is not in a conflict region;
   or, when the tree *gives way* to people (``TreeContext.give_way``: the conflict is
   with people only), at the first accepted node -- the root included -- where the
   robot, standing, is out of every such person's predicted path
   (:func:`~ltlfleet.control.tree.checks.clear_of_paths`); with a goal
   (``TreeContext.give_way_goal``) at the clear node of a few from which the robot
   reaches the goal soonest (:mod:`ltlfleet.control.tree.give_way`).

Giving way to people is a deviation from the listing, on purpose: a person does not
take part in the exchange, so leaving B(p_i, R_i) and the conflict regions (which, with
1-2 m regions, means backing out of the room or hall the person walks through) does not
resolve the conflict any better than stepping out of the person's way; it cost robots
of the ``rooms`` and ``crowd`` families most of their time (docs/coordination.md).

Deviation from the listing, on purpose: the paper's line 12 tests ``xi_r`` even when
it was rejected in lines 7-11; we only return accepted nodes as the leaf (a rejected
state may be in collision or have no accepting continuation). If no leaf appears
within ``N_max`` samples the result says so (``leaf is None``); the caller holds
position and retries.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ltlfleet.control.tree.checks import (
    arc_sagitta,
    clear_of_paths,
    is_obstacles_free,
    point_shape_distance,
    regions_entered,
    safe_motion,
)
from ltlfleet.control.tree.give_way import CANDIDATES, EXTRA_SAMPLES, resume_cost_s
from ltlfleet.control.tree.steering import SteerParams, end_pose, steer
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Box, MovingDisc, Point, Pose, Shape
from ltlfleet.world.config import LocalCommParams
from ltlfleet.world.regions import Workspace


class TaskView(Protocol):
    """What Algorithm 1 needs of a compiled task: Büchi tracking and the potential V_P."""

    def advance(self, buchi: frozenset[int], region: int) -> frozenset[int]: ...

    def potential(self, region: int, buchi: frozenset[int]) -> float: ...


@dataclass(frozen=True, slots=True)
class TreeContext:
    """Everything Algorithm 1 reads besides the start state: O, O_conf, sensed agents, R_i."""

    workspace: Workspace
    task: TaskView
    unicycle: UnicycleParams
    params: LocalCommParams
    sensing_radius_m: float
    footprint_m: float
    conflict_regions: frozenset[int] = frozenset()
    sensed: tuple[MovingDisc, ...] = ()
    give_way: tuple[MovingDisc, ...] = ()  # people to step out of the way of (see line 8)
    give_way_reach_m: float = 0.0  # ... kept between their path and the robot's centre
    give_way_horizon_s: float = 0.0  # ... over this much of their predicted path
    give_way_goal: Point | None = None  # choose the clear node nearest to going on (give_way)


@dataclass(frozen=True, slots=True)
class TreeNode:
    """A tree state: pose, parent index (-1 at the root), the incoming input, Büchi set.

    ``entered`` lists the regions the incoming edge entered, in order; ``time_s`` is the
    depth times ``tau_s``.
    """

    pose: Pose
    parent: int
    command: Command
    region: int
    buchi: frozenset[int]
    entered: tuple[int, ...]
    time_s: float


@dataclass(frozen=True, slots=True)
class RejectCounts:
    """Why samples were rejected (for reports and benchmarks)."""

    empty_buchi: int = 0
    infinite_potential: int = 0
    outside: int = 0
    obstacle: int = 0
    unsafe: int = 0


@dataclass(frozen=True, slots=True)
class LocalTreeResult:
    """The local transition system T_i^L (the nodes) and the leaf, if one was found."""

    nodes: tuple[TreeNode, ...]
    leaf: int | None
    samples: int
    rejected: RejectCounts = field(default_factory=RejectCounts)

    @property
    def found(self) -> bool:
        return self.leaf is not None

    @property
    def branch(self) -> tuple[int, ...]:
        """Node indices root -> leaf (empty without a leaf)."""
        if self.leaf is None:
            return ()
        out = [self.leaf]
        while self.nodes[out[-1]].parent >= 0:
            out.append(self.nodes[out[-1]].parent)
        return tuple(reversed(out))

    @property
    def branch_nodes(self) -> tuple[TreeNode, ...]:
        return tuple(self.nodes[k] for k in self.branch)

    def branch_regions(self) -> tuple[int, ...]:
        """The root's region followed by every region entered along the branch, in order."""
        nodes = self.branch_nodes
        if not nodes:
            return ()
        out = [nodes[0].region]
        for n in nodes[1:]:
            out.extend(n.entered)
        return tuple(out)


def _nearby_shapes(
    ctx: TreeContext, centre: Point, reach_m: float
) -> tuple[list[Shape], list[Shape]]:
    """The shapes the tree could touch: (static obstacles and blocked regions, O_conf).

    The first are hard (touching one is a collision), the second soft (a conflict
    region the robot may already stand in); see :func:`grow_local_tree`.
    """
    ws = ctx.workspace
    hard: list[Shape] = list(ws.obstacles)
    hard.extend(ws.regions[k].shape for k in sorted(ws.blocked))
    soft = [ws.regions[k].shape for k in sorted(ctx.conflict_regions - ws.blocked)]
    return (
        [s for s in hard if point_shape_distance(centre, s) <= reach_m],
        [s for s in soft if point_shape_distance(centre, s) <= reach_m],
    )


@dataclass(slots=True)
class _EdgeOutcome:
    pose: Pose
    region: int
    buchi: frozenset[int]
    entered: tuple[int, ...]
    reason: str  # "" when accepted


def _track_edge(
    ctx: TreeContext, parent: TreeNode, cmd: Command, tau_s: float
) -> _EdgeOutcome:
    """Follow the arc in sub-steps; track regions and Büchi sets; check V_P < inf.

    Fast path: when both ends lie in the same box region at least the arc's sagitta
    from its sides, the whole arc stays in that (convex) region: nothing is entered.
    """
    ws, task = ctx.workspace, ctx.task
    length = abs(cmd.v_mps) * tau_s
    end = end_pose(parent.pose, cmd.v_mps, cmd.w_radps, tau_s)
    shape = ws.regions[parent.region].shape
    if isinstance(shape, Box):
        bulge = arc_sagitta(length, abs(cmd.w_radps) * tau_s)
        if _inner(shape, parent.pose) > bulge and _inner(shape, end) > bulge:
            return _EdgeOutcome(end, parent.region, parent.buchi, (), "")
    n = max(1, math.ceil(length / ctx.params.edge_resolution_m))
    region, buchi = parent.region, parent.buchi
    entered: list[int] = []
    prev = parent.pose.point
    pose = parent.pose
    for k in range(1, n + 1):
        pose = end_pose(parent.pose, cmd.v_mps, cmd.w_radps, tau_s * k / n)
        here = pose.point
        for r in regions_entered(ws, prev, here, region):
            if r is None or r in ws.blocked:
                return _EdgeOutcome(pose, region, buchi, tuple(entered), "outside")
            if r == region:
                continue
            buchi = task.advance(buchi, r)
            region = r
            entered.append(r)
            if not buchi:
                return _EdgeOutcome(pose, region, buchi, tuple(entered), "empty_buchi")
            if not task.potential(r, buchi) < math.inf:
                return _EdgeOutcome(pose, region, buchi, tuple(entered), "infinite_potential")
        prev = here
    return _EdgeOutcome(pose, region, buchi, tuple(entered), "")


def _inner(b: Box, p: Pose) -> float:
    """How deep inside the box the point is (negative outside)."""
    return min(p.x_m - b.xmin_m, b.xmax_m - p.x_m, p.y_m - b.ymin_m, b.ymax_m - p.y_m)


def grow_local_tree(
    start: Pose,
    buchi: frozenset[int],
    ctx: TreeContext,
    rng: np.random.Generator,
) -> LocalTreeResult:
    """Algorithm 1 from the state ``start`` with Büchi set ``buchi``; see the module doc.

    Raises ValueError if the start lies outside every region or the Büchi set is empty.
    """
    ws, prm = ctx.workspace, ctx.params
    root_region = ws.region_index_at(start.point)
    if root_region is None:
        raise ValueError(f"start {start} is outside the workspace")
    if not buchi:
        raise ValueError("empty Büchi set at the start")
    steer_p = SteerParams(
        ctx.unicycle.v_max_mps,
        ctx.unicycle.w_max_radps,
        prm.tau_s,
        heading_weight_m_per_rad=prm.heading_weight_m_per_rad,
        allow_reverse=prm.allow_reverse,
    )
    r_sense = ctx.sensing_radius_m
    r_sample = r_sense + prm.eta_m
    step_m = ctx.unicycle.v_max_mps * prm.tau_s
    hard, soft = _nearby_shapes(ctx, start.point, r_sample + step_m + ctx.footprint_m)
    cap = prm.max_samples + 1
    xs = np.empty(cap)
    ys = np.empty(cap)
    xs[0], ys[0] = start.x_m, start.y_m
    nodes: list[TreeNode] = [TreeNode(start, -1, Command(), root_region, buchi, (), 0.0)]
    if ctx.give_way and _is_leaf(ctx, nodes[0], r_sense, start):  # already out of the way
        return LocalTreeResult(tuple(nodes), 0, 0)
    draws = rng.random((prm.max_samples, 3))
    choose = bool(ctx.give_way) and ctx.give_way_goal is not None  # best of several clear
    clear: list[int] = []  # ... the clear nodes so far, the first found at sample ``first``
    first = prm.max_samples
    counts = {"empty_buchi": 0, "infinite_potential": 0, "outside": 0, "obstacle": 0, "unsafe": 0}
    for k in range(prm.max_samples):
        u_r, u_phi, u_th = draws[k]
        rad = r_sample * math.sqrt(u_r)
        phi = 2.0 * math.pi * u_phi
        sample = Pose(
            start.x_m + rad * math.cos(phi),
            start.y_m + rad * math.sin(phi),
            math.pi * (2.0 * u_th - 1.0),
        )
        m = len(nodes)
        d2 = (xs[:m] - sample.x_m) ** 2 + (ys[:m] - sample.y_m) ** 2
        near_idx = int(np.argmin(d2))
        near = nodes[near_idx]
        sol = steer(near.pose, sample, steer_p)
        if sol.command.v_mps == 0.0:
            continue
        edge = _track_edge(ctx, near, sol.command, prm.tau_s)
        if edge.reason:
            counts[edge.reason] += 1
            continue
        t_end = near.time_s + prm.tau_s
        why = _motion_rejection(ctx, near.pose, sol.pose, sol.command, t_end, hard, soft)
        if why:
            counts[why] += 1
            continue
        nodes.append(
            TreeNode(sol.pose, near_idx, sol.command, edge.region, edge.buchi, edge.entered, t_end)
        )
        xs[m], ys[m] = sol.pose.x_m, sol.pose.y_m
        if _is_leaf(ctx, nodes[m], r_sense, start):
            if not choose:
                return LocalTreeResult(tuple(nodes), m, k + 1, RejectCounts(**counts))
            clear.append(m)
            first = min(first, k)
        if clear and (len(clear) >= CANDIDATES or k >= first + EXTRA_SAMPLES):
            return _best_clear(ctx, nodes, clear, k + 1, RejectCounts(**counts))
    if clear:
        return _best_clear(ctx, nodes, clear, prm.max_samples, RejectCounts(**counts))
    return LocalTreeResult(tuple(nodes), None, prm.max_samples, RejectCounts(**counts))


def _motion_rejection(
    ctx: TreeContext, start: Pose, end: Pose, cmd: Command, t_end: float,
    hard: list[Shape], soft: list[Shape],
) -> str:
    """Lines 6-7 for one edge: "obstacle", "unsafe", or "" (accepted).

    Hard shapes: the arc itself (chord less sagitta) keeps the footprint clear; soft ones
    (O_conf): the chord keeps footprint + sagitta, or the clearance it already has.
    """
    a, b = start.point, end.point
    tau = ctx.params.tau_s
    bulge = arc_sagitta(abs(cmd.v_mps) * tau, abs(cmd.w_radps) * tau)
    if not (
        is_obstacles_free(a, b, hard, ctx.footprint_m, bulge_m=bulge)
        and is_obstacles_free(a, b, soft, ctx.footprint_m + bulge)
    ):
        return "obstacle"
    if not safe_motion(a, b, t_end, ctx.sensed, ctx.footprint_m + bulge,
                       ctx.params.safe_radius_m):
        return "unsafe"
    return ""


def _best_clear(
    ctx: TreeContext, nodes: list[TreeNode], clear: list[int], samples: int,
    rejected: RejectCounts,
) -> LocalTreeResult:
    """The give-way leaf: of the clear nodes, the one from which the robot is back on its
    way soonest (:func:`~ltlfleet.control.tree.give_way.resume_cost_s`; ties: the first)."""
    goal = ctx.give_way_goal
    assert goal is not None
    v, w = ctx.unicycle.v_max_mps, ctx.unicycle.w_max_radps
    best = min(clear, key=lambda i: resume_cost_s(nodes[i].pose, nodes[i].time_s, goal,
                                                  v_max_mps=v, w_max_radps=w))
    return LocalTreeResult(tuple(nodes), best, samples, rejected)


def _is_leaf(ctx: TreeContext, node: TreeNode, r_sense: float, start: Pose) -> bool:
    """Line 8: out of the sensing disc and the conflict regions; when giving way to
    people, out of their predicted paths instead."""
    if ctx.give_way:
        return clear_of_paths(node.pose.point, node.time_s, ctx.give_way,
                              ctx.give_way_reach_m, ctx.give_way_horizon_s)
    outside = node.pose.point.distance_to(start.point) > r_sense
    return outside and node.region not in ctx.conflict_regions


def branch_poses(result: LocalTreeResult) -> tuple[Pose, ...]:
    """The poses of the local trajectory root -> leaf."""
    return tuple(n.pose for n in result.branch_nodes)


def retrack(task: TaskView, buchi: frozenset[int], regions: Sequence[int]) -> frozenset[int]:
    """Büchi set after entering ``regions[1:]`` from ``regions[0]`` (a from-scratch recompute)."""
    out = buchi
    for r in regions[1:]:
        out = task.advance(out, r)
    return out
