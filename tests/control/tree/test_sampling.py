"""Algorithm 1: the local sampling tree on the paper's 5 x 6 workspace."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ltlfleet.control.tree.checks import point_segment_distance
from ltlfleet.control.tree.sampling import (
    LocalTreeResult,
    TreeContext,
    TreeNode,
    branch_poses,
    grow_local_tree,
    retrack,
)
from ltlfleet.dynamics import UnicycleParams, step_unicycle
from ltlfleet.geometry import (
    Box,
    MovingDisc,
    Point,
    Pose,
    Shape,
    distance_point_shape,
    distance_segment_shape,
)
from ltlfleet.planning import Task
from ltlfleet.world.config import LocalCommParams
from ltlfleet.world.grid import grid_workspace
from ltlfleet.world.regions import Workspace
from support.local_comm_fixtures import make_task

WS = grid_workspace(5, 6, 1.0, boxes=[Box(3.2, 3.2, 3.8, 3.8)])
TASK = make_task(WS, ["R8", "R20"], ["R3"])
BOUNDS = UnicycleParams(0.35, 0.35)


def _ctx(task: Task = TASK, ws: Workspace = WS, **kw: object) -> TreeContext:
    base: dict[str, object] = dict(
        workspace=ws, task=task, unicycle=BOUNDS, params=LocalCommParams(),
        sensing_radius_m=0.8, footprint_m=0.15,
    )
    base.update(kw)
    return TreeContext(**base)  # type: ignore[arg-type]


def _start_buchi(task: Task, pose: Pose) -> frozenset[int]:
    r = WS.region_index_at(pose.point)
    assert r is not None
    return task.initial_buchi(r)


def _check_tree_invariants(res: LocalTreeResult, ctx: TreeContext) -> None:
    root = res.nodes[0]
    for i, n in enumerate(res.nodes):
        # every accepted node has a non-empty Büchi set and finite potential
        assert n.buchi
        assert ctx.task.potential(n.region, n.buchi) < math.inf
        assert ctx.workspace.region_index_at(n.pose.point) == n.region
        if i == 0:
            continue
        parent = res.nodes[n.parent]
        # the edge is the exact unicycle under the stored, admissible input
        assert abs(n.command.v_mps) <= BOUNDS.v_max_mps + 1e-12
        assert abs(n.command.w_radps) <= BOUNDS.w_max_radps + 1e-12
        e = step_unicycle(parent.pose, n.command, dt_s=ctx.params.tau_s, params=BOUNDS)
        assert math.hypot(e.x_m - n.pose.x_m, e.y_m - n.pose.y_m) < 1e-9
        assert n.time_s == pytest.approx(parent.time_s + ctx.params.tau_s)
        # regions entered chain up: the last one is the node's region
        if n.entered:
            assert n.entered[-1] == n.region
        else:
            assert n.region == parent.region
    # Büchi sets recomputed from scratch along each root->node region sequence
    for i, n in enumerate(res.nodes):
        chain = [i]
        while res.nodes[chain[-1]].parent >= 0:
            chain.append(res.nodes[chain[-1]].parent)
        regions = [root.region]
        for k in reversed(chain[:-1]):
            regions.extend(res.nodes[k].entered)
        assert retrack(ctx.task, root.buchi, regions) == n.buchi


@pytest.mark.parametrize("seed", range(6))
def test_tree_finds_leaf_outside_disc_with_consistent_nodes(seed: int) -> None:
    start = Pose(1.5, 1.5, 0.3)
    ctx = _ctx()
    res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(seed))
    assert res.found and res.leaf is not None
    leaf = res.nodes[res.leaf]
    assert leaf.pose.point.distance_to(start.point) > 0.8
    poses = branch_poses(res)
    assert poses[0] == start and poses[-1] == leaf.pose
    assert res.branch_regions()[0] == WS.region_index_at(start.point)
    _check_tree_invariants(res, ctx)


def test_same_seed_same_tree() -> None:
    start = Pose(1.5, 1.5, 0.0)
    b = _start_buchi(TASK, start)
    a = grow_local_tree(start, b, _ctx(), np.random.default_rng(11))
    c = grow_local_tree(start, b, _ctx(), np.random.default_rng(11))
    assert a == c


def test_trap_region_is_never_entered() -> None:
    # R3 spans x in [2, 3), y in [0, 1): start right next to it
    start = Pose(1.85, 0.5, 0.0)
    ctx = _ctx()
    hits = 0
    for seed in range(5):
        res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(seed))
        r3 = WS.index_of("R3")
        assert all(n.region != r3 and r3 not in n.entered for n in res.nodes)
        hits += res.rejected.empty_buchi + res.rejected.infinite_potential
        _check_tree_invariants(res, ctx)
    assert hits > 0  # the trap was actually tried and refused


def test_conflict_regions_and_static_obstacle_keep_footprint_clearance() -> None:
    start = Pose(2.5, 2.5, 0.0)  # R15; the obstacle box sits in R22
    conf = frozenset({WS.index_of("R16"), WS.index_of("R9")})
    ctx = _ctx(conflict_regions=conf)
    for seed in range(5):
        res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(seed))
        assert res.found and res.leaf is not None
        assert res.nodes[res.leaf].region not in conf
        shapes = [WS.regions[k].shape for k in conf] + list(WS.obstacles)
        for n in res.nodes[1:]:
            p = res.nodes[n.parent].pose.point
            for s in shapes:
                assert distance_segment_shape(p, n.pose.point, s) >= 0.15 - 1e-12
        _check_tree_invariants(res, ctx)


def _arc_clearance(ctx: TreeContext, parent: Pose, n: TreeNode, shapes: list[Shape]) -> float:
    """The smallest distance from the edge's exact arc (densely sampled) to the shapes."""
    best = math.inf
    for k in range(201):
        p = step_unicycle(parent, n.command, dt_s=ctx.params.tau_s * k / 200, params=BOUNDS)
        best = min(best, *(distance_point_shape(p.point, s) for s in shapes))
    return best


@pytest.mark.parametrize("gap_m", [0.004, 0.01])
def test_arcs_started_just_outside_the_footprint_margin_never_touch_a_wall(gap_m: float) -> None:
    """The arc, not only its chord, keeps the footprint from blocked cells and obstacles.

    A node a few mm beyond the footprint margin of a wall: an arc bulging towards the
    wall by more than that must be refused (the corridor collision of seed 0 was such
    an arc: the clearance rule compared the chord with d(a) and forgot the sagitta).
    """
    ws = grid_workspace(5, 6, 1.0, boxes=[Box(3.2, 3.2, 3.8, 3.8)])  # R22 is blocked
    hard = [*ws.obstacles, *(ws.regions[k].shape for k in ws.blocked)]
    ctx = _ctx()
    for heading in (k * math.pi / 6 for k in range(-6, 6)):
        start = Pose(3.5, 3.0 - 0.15 - gap_m, heading)  # just below blocked R22
        for seed in range(5):
            rng = np.random.default_rng(seed)
            res = grow_local_tree(start, _start_buchi(TASK, start), ctx, rng)
            for n in res.nodes[1:]:
                parent = res.nodes[n.parent].pose
                assert _arc_clearance(ctx, parent, n, hard) >= 0.15 - 1e-9, (heading, seed, n)


def test_sensed_person_is_kept_at_safe_distance() -> None:
    start = Pose(2.5, 2.5, 0.0)
    person = MovingDisc(3.0, 2.5, 0.25, vx_mps=-0.1)
    ctx = _ctx(sensed=(person,))
    res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(2))
    assert res.found
    need = 0.15 + ctx.params.safe_radius_m + 0.25
    for n in res.nodes[1:]:
        a = res.nodes[n.parent].pose.point
        c = person.centre_at(n.time_s)
        d = point_segment_distance(c.x_m, c.y_m, a.x_m, a.y_m, n.pose.x_m, n.pose.y_m)
        assert d >= min(need, a.distance_to(c)) - 1e-12
    assert res.rejected.unsafe > 0


def test_boxed_in_robot_reports_no_leaf() -> None:
    start = Pose(2.5, 2.5, 0.0)  # R15, every neighbour a conflict region
    conf = frozenset(WS.index_of(n) for n in ("R9", "R14", "R16", "R21"))
    ctx = _ctx(conflict_regions=conf, params=LocalCommParams(max_samples=150))
    res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(0))
    assert not res.found and res.leaf is None and res.branch == ()
    assert res.samples == 150
    assert res.rejected.obstacle > 0


def test_start_outside_workspace_is_an_error() -> None:
    with pytest.raises(ValueError):
        grow_local_tree(Pose(-1.0, 0.5), frozenset({0}), _ctx(), np.random.default_rng(0))


def test_start_inside_conflict_region_can_escape() -> None:
    start = Pose(2.5, 2.5, 0.0)
    conf = frozenset({WS.index_of("R15"), WS.index_of("R16")})
    res = grow_local_tree(start, _start_buchi(TASK, start), _ctx(conflict_regions=conf),
                          np.random.default_rng(4))
    assert res.found and res.leaf is not None
    assert res.nodes[res.leaf].region not in conf


def test_point_helpers() -> None:
    assert point_segment_distance(0, 1, -1, 0, 1, 0) == pytest.approx(1.0)
    assert Point(0, 0).distance_to(Point(3, 4)) == 5


@pytest.mark.parametrize("seed", range(4))
def test_giving_way_ends_out_of_the_walkers_path_inside_the_disc(seed: int) -> None:
    """A tree that gives way to a walker (a yield to people only) stops at the first
    accepted node where the robot, standing, is out of the walker's predicted path --
    the conflict region it stands in and the sensing disc need not be left."""
    from ltlfleet.control.tree.checks import clear_of_paths

    start = Pose(1.5, 2.5, 0.0)  # R14, a walker 1 m ahead comes straight at it
    walker = MovingDisc(2.5, 2.5, 0.25, vx_mps=-0.4)
    conf = frozenset({WS.index_of("R14"), WS.index_of("R15")})
    ctx = _ctx(conflict_regions=conf, sensed=(walker,), give_way=(walker,),
               give_way_reach_m=0.25, give_way_horizon_s=4.0)
    assert not clear_of_paths(start.point, 0.0, (walker,), 0.25, 4.0)
    res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(seed))
    assert res.found and res.leaf is not None and res.leaf > 0
    leaf = res.nodes[res.leaf]
    assert clear_of_paths(leaf.pose.point, leaf.time_s, (walker,), 0.25, 4.0)
    assert all(not clear_of_paths(n.pose.point, n.time_s, (walker,), 0.25, 4.0)
               for n in res.nodes[:-1])  # the first such node
    _check_tree_invariants(res, ctx)


def test_a_robot_already_out_of_the_walkers_path_stays_where_it_is() -> None:
    """The root is a leaf when the walker's path passes wide of the robot: it waits
    there for the walker to pass (no branch, no samples)."""
    start = Pose(1.5, 2.5, 0.0)
    walker = MovingDisc(2.5, 1.5, 0.25, vy_mps=0.4)  # crosses 1 m ahead of it
    ctx = _ctx(sensed=(walker,), give_way=(walker,), give_way_reach_m=0.25,
               give_way_horizon_s=4.0)
    res = grow_local_tree(start, _start_buchi(TASK, start), ctx, np.random.default_rng(0))
    assert res.leaf == 0 and res.branch == (0,) and res.samples == 0
