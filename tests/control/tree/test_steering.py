"""The steering problem: exactness against brute force, bounds, consistency with the unicycle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.control.tree.steering import SteerParams, end_pose, steer
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Pose, wrap_angle


def _cost(start: Pose, sample: Pose, v: float, w: float, p: SteerParams) -> float:
    e = end_pose(start, v, w, p.tau_s)
    c = (e.x_m - sample.x_m) ** 2 + (e.y_m - sample.y_m) ** 2
    dth = wrap_angle(e.theta_rad - sample.theta_rad)
    return c + (p.heading_weight_m_per_rad * dth) ** 2


def _brute(start: Pose, sample: Pose, p: SteerParams, n: int = 161) -> float:
    v_lo = -p.v_max_mps if p.allow_reverse else 0.0
    vs = np.linspace(v_lo, p.v_max_mps, n)
    ws = np.linspace(-p.w_max_radps, p.w_max_radps, n)
    return min(_cost(start, sample, float(v), float(w), p) for v in vs for w in ws)


def _random_pose(rng: np.random.Generator) -> Pose:
    x, y = rng.uniform(-1, 1, 2)
    return Pose(float(x), float(y), float(rng.uniform(-math.pi, math.pi)))


poses = st.builds(
    Pose,
    st.floats(-2, 2),
    st.floats(-2, 2),
    st.floats(-math.pi, math.pi),
)


@settings(max_examples=60, deadline=None)
@given(
    start=poses,
    sample=poses,
    tau=st.sampled_from([0.5, 2.0, 6.0]),
    k=st.sampled_from([0.0, 0.1, 1.0]),
    reverse=st.booleans(),
)
def test_no_worse_than_brute_force_grid(
    start: Pose, sample: Pose, tau: float, k: float, reverse: bool
) -> None:
    p = SteerParams(0.35, 0.35 if tau < 6 else 1.0, tau, k, reverse)
    r = steer(start, sample, p)
    assert r.cost <= _brute(start, sample, p, 61) + 1e-9
    assert math.isclose(r.cost, _cost(start, sample, r.command.v_mps, r.command.w_radps, p),
                        rel_tol=1e-9, abs_tol=1e-12)


def test_matches_fine_brute_force_on_fixed_cases() -> None:
    rng = np.random.default_rng(3)
    p = SteerParams(0.35, 0.35, 0.5, 0.1)
    for _ in range(5):
        s = _random_pose(rng)
        q = _random_pose(rng)
        r = steer(s, q, p)
        brute = _brute(s, q, p, 201)
        assert r.cost <= brute + 1e-9
        # the brute-force grid is fine enough that we cannot be much better either
        assert r.cost >= brute - 2e-4


def test_inputs_respect_bounds_and_end_pose_is_the_unicycle() -> None:
    rng = np.random.default_rng(7)
    p = SteerParams(0.35, 0.35, 0.5, 0.0, allow_reverse=False)
    up = UnicycleParams(0.35, 0.35)
    for _ in range(200):
        s = _random_pose(rng)
        q = _random_pose(rng)
        r = steer(s, q, p)
        assert 0.0 <= r.command.v_mps <= 0.35
        assert abs(r.command.w_radps) <= 0.35
        e = step_unicycle(s, Command(r.command.v_mps, r.command.w_radps), dt_s=0.5, params=up)
        assert math.hypot(e.x_m - r.pose.x_m, e.y_m - r.pose.y_m) < 1e-9
        assert abs(wrap_angle(e.theta_rad - r.pose.theta_rad)) < 1e-9


def test_reachable_sample_is_hit_exactly() -> None:
    p = SteerParams(0.35, 0.35, 0.5)
    start = Pose(0.3, -0.2, 0.4)
    target = end_pose(start, 0.21, -0.13, 0.5)
    r = steer(start, target, p)
    assert r.cost < 1e-12
    assert r.command.v_mps == pytest.approx(0.21, abs=1e-5)
    assert r.command.w_radps == pytest.approx(-0.13, abs=1e-5)


def test_sample_behind_uses_reverse_only_when_allowed() -> None:
    behind = Pose(-1.0, 0.0, 0.0)
    fwd = steer(Pose(0, 0, 0), behind, SteerParams(0.35, 0.35, 0.5, allow_reverse=False))
    rev = steer(Pose(0, 0, 0), behind, SteerParams(0.35, 0.35, 0.5, allow_reverse=True))
    assert fwd.command.v_mps >= 0.0
    assert rev.command.v_mps == pytest.approx(-0.35)
    assert rev.pose.x_m == pytest.approx(-0.175)


def test_bad_params_rejected() -> None:
    with pytest.raises(ValueError):
        SteerParams(0.0, 0.35, 0.5)
    with pytest.raises(ValueError):
        SteerParams(0.35, 0.35, 0.5, grid_points=4)
