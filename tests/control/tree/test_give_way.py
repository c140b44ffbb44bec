"""Giving way towards the goal: of the places clear of a walker's path, the tree stops
at the one from which the robot reaches its next plan point soonest (seeded walkers).

Without a goal the tree stops at the first clear node (the paper-style leaf); with one it
compares a few clear nodes by ``resume_cost_s``. The leaf is still clear of the walker's
path, and it never costs more than the first clear node of the same samples (the trees
share their samples up to there); on random walkers it costs less in most cases.
"""

from __future__ import annotations

import math

import numpy as np

from ltlfleet.control.tree.checks import clear_of_paths
from ltlfleet.control.tree.give_way import resume_cost_s
from ltlfleet.control.tree.sampling import grow_local_tree
from ltlfleet.geometry import MovingDisc, Point, Pose
from ltlfleet.world.grid import grid_workspace
from support.local_comm_fixtures import make_task

from .test_sampling import BOUNDS, _ctx

WS = grid_workspace(6, 6, 1.0)
TASK = make_task(WS, ["R1", "R36"])
REACH_M, HORIZON_S = 0.25, 4.0


def _cost(pose: Pose, time_s: float, goal: Point) -> float:
    return resume_cost_s(pose, time_s, goal, v_max_mps=BOUNDS.v_max_mps,
                         w_max_radps=BOUNDS.w_max_radps)


def test_the_give_way_leaf_is_the_clear_node_nearest_to_going_on() -> None:
    cheaper = compared = 0
    gains = []
    for seed in range(12):
        rng = np.random.default_rng([5, seed])
        x, y, head = rng.uniform(2.2, 3.8), rng.uniform(2.2, 3.8), rng.uniform(-math.pi, math.pi)
        start = Pose(x, y, head)
        goal = Point(x + math.cos(head), y + math.sin(head))  # the next plan point ahead
        ang, speed = head + rng.uniform(-0.6, 0.6), rng.uniform(0.25, 0.6)  # coming at it
        walker = MovingDisc(x + 0.9 * math.cos(ang), y + 0.9 * math.sin(ang), 0.25,
                            vx_mps=-speed * math.cos(ang), vy_mps=-speed * math.sin(ang))
        region = WS.region_index_at(start.point)
        assert region is not None
        buchi = TASK.initial_buchi(region)
        kw = dict(workspace=WS, task=TASK, sensed=(walker,), give_way=(walker,),
                  give_way_reach_m=REACH_M, give_way_horizon_s=HORIZON_S)
        first = grow_local_tree(start, buchi, _ctx(**kw), np.random.default_rng(seed))
        best = grow_local_tree(start, buchi, _ctx(**kw, give_way_goal=goal),
                               np.random.default_rng(seed))
        if not first.found or first.leaf == 0:
            continue
        assert best.found and best.leaf is not None
        leaf = best.nodes[best.leaf]
        assert clear_of_paths(leaf.pose.point, leaf.time_s, (walker,), REACH_M, HORIZON_S)
        # the two trees share their samples up to the first clear node
        assert best.nodes[: len(first.nodes)] == first.nodes
        old = first.nodes[first.leaf]  # type: ignore[index]
        c_old, c_new = _cost(old.pose, old.time_s, goal), _cost(leaf.pose, leaf.time_s, goal)
        assert c_new <= c_old + 1e-9, f"seed {seed}"
        compared += 1
        cheaper += c_new < c_old - 1e-9
        gains.append(c_old - c_new)
    assert compared >= 8
    assert cheaper >= compared // 2, (cheaper, compared)
    assert sum(gains) / len(gains) > 0.5  # seconds saved on average


def test_resume_cost_counts_the_turn_or_the_reverse() -> None:
    goal = Point(1.0, 0.0)
    ahead = _cost(Pose(0.0, 0.0, 0.0), 0.0, goal)
    side = _cost(Pose(0.0, 0.0, math.pi / 2), 0.0, goal)
    behind = _cost(Pose(0.0, 0.0, math.pi), 0.0, goal)  # driven backwards: no turn
    assert math.isclose(ahead, 1.0 / 0.35) and math.isclose(behind, ahead)
    assert math.isclose(side - ahead, (math.pi / 2) / 0.35)
