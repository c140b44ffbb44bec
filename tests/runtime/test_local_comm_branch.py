"""The local branch is replayed along the tree's arcs at full pace (local_comm_branch)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ltlfleet.control.tree.sampling import TreeNode
from ltlfleet.control.tree.steering import end_pose
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import Pose
from ltlfleet.runtime.strategies.local_comm_branch import branch_path, branch_steps, step_at

BOUNDS = UnicycleParams(v_max_mps=0.35, w_max_radps=0.35)
TAU_S, DT_S = 1.0, 0.1


def _nodes(rng: np.random.Generator, n: int) -> list[TreeNode]:
    pose = Pose(1.0, 1.0, 0.3)
    out = [TreeNode(pose, -1, Command(), 0, frozenset({0}), (), 0.0)]
    for k in range(n):
        cmd = Command(float(rng.uniform(-0.35, 0.35)), float(rng.uniform(-0.35, 0.35)))
        pose = end_pose(pose, cmd.v_mps, cmd.w_radps, TAU_S)
        out.append(TreeNode(pose, k, cmd, 0, frozenset({0}), (), (k + 1) * TAU_S))
    return out


@pytest.mark.parametrize("seed", range(10))
def test_same_arcs_within_bounds_in_whole_ticks_and_never_slower(seed: int) -> None:
    nodes = _nodes(np.random.default_rng(seed), 6)
    steps = branch_steps(nodes, TAU_S, BOUNDS, DT_S)
    assert len(steps) == len(nodes) - 1
    for s, a, b in zip(steps, nodes, nodes[1:], strict=False):
        assert s.start == a.pose
        assert abs(s.command.v_mps) <= BOUNDS.v_max_mps + 1e-9
        assert abs(s.command.w_radps) <= BOUNDS.w_max_radps + 1e-9
        assert 0 < s.duration_s <= TAU_S + 1e-12
        assert abs(s.duration_s / DT_S - round(s.duration_s / DT_S)) < 1e-9
        end = end_pose(s.start, s.command.v_mps, s.command.w_radps, s.duration_s)
        assert end.point.distance_to(b.pose.point) < 1e-9  # the arc the tree checked
        assert abs(math.remainder(end.theta_rad - b.pose.theta_rad, 2 * math.pi)) < 1e-9
    assert branch_path(steps, 0)[-1].distance_to(nodes[-1].pose.point) < 1e-9


def test_a_slow_edge_is_replayed_faster() -> None:
    """A tree edge of v = 0.07 m/s (a sample next to its nearest node) took the whole
    tau_s; replayed at full pace the same arc takes a fifth of it."""
    nodes = [TreeNode(Pose(0.0, 0.0, 0.0), -1, Command(), 0, frozenset({0}), (), 0.0),
             TreeNode(end_pose(Pose(0.0, 0.0, 0.0), 0.07, 0.0, TAU_S), 0,
                      Command(0.07, 0.0), 0, frozenset({0}), (), TAU_S)]
    (s,) = branch_steps(nodes, TAU_S, BOUNDS, DT_S)
    assert s.duration_s == pytest.approx(0.2)
    assert s.command.v_mps == pytest.approx(0.35)
    full = branch_steps(  # an edge already at the bounds keeps its pace
        [nodes[0], TreeNode(end_pose(nodes[0].pose, -0.35, 0.1, TAU_S), 0,
                            Command(-0.35, 0.1), 0, frozenset({0}), (), TAU_S)],
        TAU_S, BOUNDS, DT_S)
    assert full[0].duration_s == TAU_S and full[0].command == Command(-0.35, 0.1)


def test_step_at_walks_the_durations() -> None:
    nodes = _nodes(np.random.default_rng(3), 4)
    steps = branch_steps(nodes, TAU_S, BOUNDS, DT_S)
    t = 0.0
    for k, s in enumerate(steps):
        assert step_at(steps, t) == (k, 0.0)
        mid = step_at(steps, t + s.duration_s / 2)
        assert mid[0] == k and mid[1] == pytest.approx(s.duration_s / 2)
        t += s.duration_s
    assert step_at(steps, t)[0] == len(steps)
