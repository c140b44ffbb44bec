"""The exact unicycle step against a fine-step RK4 reference, and its input bounds."""

from __future__ import annotations

import math

from hypothesis import example, given, settings
from hypothesis import strategies as st

from ltlfleet.dynamics import Command, UnicycleParams, saturate, step_unicycle
from ltlfleet.geometry import Pose, wrap_angle

BIG = UnicycleParams(v_max_mps=10.0, w_max_radps=10.0)


def rk4(pose: Pose, cmd: Command, dt_s: float, steps: int = 2000) -> Pose:
    """Classical RK4 on x' = v cos th, y' = v sin th, th' = w with many small steps."""
    x, y, th = pose.x_m, pose.y_m, pose.theta_rad
    v, w = cmd.v_mps, cmd.w_radps
    h = dt_s / steps

    def f(th_: float) -> tuple[float, float, float]:
        return v * math.cos(th_), v * math.sin(th_), w

    for _ in range(steps):
        k1 = f(th)
        k2 = f(th + h / 2 * k1[2])
        k3 = f(th + h / 2 * k2[2])
        k4 = f(th + h * k3[2])
        x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        th += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
    return Pose(x, y, wrap_angle(th))


poses = st.builds(
    Pose,
    st.floats(-5, 5),
    st.floats(-5, 5),
    st.floats(-math.pi, math.pi),
)
commands = st.builds(Command, st.floats(-2, 2), st.floats(-3, 3))


@settings(max_examples=60, deadline=None)
@given(poses, commands, st.floats(0.01, 2.0))
def test_exact_step_matches_fine_rk4(pose: Pose, cmd: Command, dt: float) -> None:
    got = step_unicycle(pose, cmd, dt_s=dt, params=BIG)
    ref = rk4(pose, cmd, dt)
    assert math.hypot(got.x_m - ref.x_m, got.y_m - ref.y_m) < 1e-8
    assert abs(wrap_angle(got.theta_rad - ref.theta_rad)) < 1e-9


@settings(max_examples=40, deadline=None)
@given(poses, st.floats(-2, 2), st.floats(-1e-7, 1e-7), st.floats(0.01, 1.0))
def test_near_straight_motion_uses_the_series_exactly(
    pose: Pose, v: float, w: float, dt: float
) -> None:
    cmd = Command(v, w)
    got = step_unicycle(pose, cmd, dt_s=dt, params=BIG)
    ref = rk4(pose, cmd, dt, steps=200)
    assert math.hypot(got.x_m - ref.x_m, got.y_m - ref.y_m) < 1e-10


def test_straight_line_and_pure_rotation() -> None:
    p = step_unicycle(Pose(1.0, 2.0, math.pi / 2), Command(0.3, 0.0), dt_s=2.0, params=BIG)
    assert math.isclose(p.x_m, 1.0, abs_tol=1e-12) and math.isclose(p.y_m, 2.6)
    q = step_unicycle(Pose(0, 0, 0), Command(0.0, 0.5), dt_s=1.0, params=BIG)
    assert (q.x_m, q.y_m) == (0.0, 0.0) and math.isclose(q.theta_rad, 0.5)


def test_full_circle_returns_home() -> None:
    pose = Pose(0.0, 0.0, 0.0)
    params = UnicycleParams(0.35, 0.35)
    steps = 1000
    dt = 2 * math.pi / 0.35 / steps
    for _ in range(steps):
        pose = step_unicycle(pose, Command(0.35, 0.35), dt_s=dt, params=params)
    assert math.hypot(pose.x_m, pose.y_m) < 1e-9


@given(commands)
def test_saturation_keeps_inputs_in_bounds(cmd: Command) -> None:
    b = UnicycleParams(0.35, 0.35)
    u = saturate(cmd, b)
    assert abs(u.v_mps) <= b.v_max_mps and abs(u.w_radps) <= b.w_max_radps
    if abs(cmd.v_mps) <= b.v_max_mps:
        assert u.v_mps == cmd.v_mps


@settings(max_examples=40, deadline=None)
@given(poses, commands, st.floats(0.01, 1.0))
@example(Pose(0.0, 0.0, 1.0), Command(1.0, 1e-5), 1.0)  # the arc's difference of sines: +3e-12 m
def test_step_never_moves_faster_than_the_bounds_allow(pose: Pose, cmd: Command, dt: float) -> None:
    b = UnicycleParams(0.35, 0.35)
    nxt = step_unicycle(pose, cmd, dt_s=dt, params=b)
    assert math.hypot(nxt.x_m - pose.x_m, nxt.y_m - pose.y_m) <= b.v_max_mps * dt + 1e-12
    assert abs(wrap_angle(nxt.theta_rad - pose.theta_rad)) <= b.w_max_radps * dt + 1e-12
    # The step uses the saturated command: same result as stepping the clipped input.
    assert nxt == step_unicycle(pose, saturate(cmd, b), dt_s=dt, params=b)
