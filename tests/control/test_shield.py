"""The safety shield as a pure function: its rules, its fallback, its evasion.

The closed-loop property tests drive the shield with random proposed commands and
random bodies that move at up to the assumed speed bound (in any direction, changing
every tick), and check the guarantee of docs/shield.md tick by tick: the centre never
leaves the workspace, the footprint never touches a static obstacle, no region of the
trap rule is entered, and whenever a body touches the robot the robot's velocity does
not close on it -- with and without an acceleration bound.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.automata.translate import translate
from ltlfleet.control.shield.checks import violations
from ltlfleet.control.shield.filter import (
    ShieldInput,
    ShieldMap,
    brake_command,
    required_sensing_radius_m,
    shield,
    shield_map,
)
from ltlfleet.control.shield.rollout import rollouts
from ltlfleet.dynamics import Command, UnicycleParams, limit_acceleration, step_unicycle
from ltlfleet.geometry import Box, MovingDisc, Point, Pose, distance_point_shape
from ltlfleet.geometry.arrays import shape_set
from ltlfleet.logic import parse
from ltlfleet.planning import avoid_regions, compile_task
from ltlfleet.world import grid_workspace, transition_system
from ltlfleet.world.config import ShieldParams

DT = 0.1
R = 0.15
TASK = "[]<> R9 && []<> R7 && [] !R2"  # 3x3 grid, R5 blocked: R2 is a trap everywhere


def make_map(a_max: float | None = None, **params: object) -> ShieldMap:
    ws = grid_workspace(3, 3, 1.0, obstacle_cells=["R5"])
    task = compile_task(transition_system(ws), translate(parse(TASK)))
    return shield_map(
        task, ws, UnicycleParams(a_max_mps2=a_max), R, DT, ShieldParams.model_validate(params)
    )


def start(m: ShieldMap, pose: Pose, discs: tuple[MovingDisc, ...] = ()) -> ShieldInput:
    region = m.workspace.region_index_at(pose.point)
    assert region is not None
    return ShieldInput(pose, Command(), region, m.task.initial_buchi(region), discs)


def test_passes_a_safe_command_unchanged() -> None:
    m = make_map()
    res = shield(m, start(m, Pose(0.5, 0.5, math.pi / 2)), Command(0.3, 0.1))
    assert res.action == "pass" and res.command == Command(0.3, 0.1)


def test_never_enters_the_trap_region_next_door() -> None:
    """R1 -> R2 is forbidden: heading east at the border, the robot is held in R1."""
    m = make_map()
    x = start(m, Pose(0.97, 0.5, 0.0))
    res = shield(m, x, Command(0.35, 0.0))
    assert res.action == "limit" and "trap region R2" in res.reason
    nxt = step_unicycle(x.pose, res.command, dt_s=DT, params=m.bounds)
    assert m.workspace.region_index_at(nxt.point) == 0


def test_while_a_person_drives_it_keeps_the_mic_margin_off_trap_regions() -> None:
    """With ``trap_floor_m`` (the MIC's d_s, passed on human-driven ticks) the shield lets
    the robot no nearer to R2 than that; without it, up to R2. Evading a body that closes
    in, it may use the margin, but never enters R2."""
    from dataclasses import replace

    m = make_map()
    x = start(m, Pose(0.80, 0.5, 0.0))  # 0.20 m from R2, heading at it
    free = shield(m, x, Command(0.35, 0.0))
    assert free.action == "pass"
    held = shield(m, replace(x, trap_floor_m=0.25), Command(0.35, 0.0))
    assert held.action == "limit" and "trap region" in held.reason
    nxt = step_unicycle(x.pose, held.command, dt_s=DT, params=m.bounds)
    r2 = m.workspace.regions[1].shape
    assert distance_point_shape(nxt.point, r2) >= distance_point_shape(x.pose.point, r2) - 1e-9
    walker = (MovingDisc(0.8, 1.4, 0.25, 0.0, -0.5),)  # heading straight at it
    ev = shield(m, replace(start(m, Pose(0.80, 0.5, 0.0), walker), trap_floor_m=0.25),
                Command(0.0, 0.0))
    assert ev.action == "evade"
    nxt = step_unicycle(x.pose, ev.command, dt_s=DT, params=m.bounds)
    assert m.workspace.region_index_at(nxt.point) == 0


def test_the_region_it_is_in_is_not_a_trap_for_it() -> None:
    m = make_map()
    b = m.task.initial_buchi(1)  # pretend it is (already) in R2: staying there is allowed
    assert 1 in m.task.trap_regions(b) and 1 not in avoid_regions(m.task, b, 1)
    x = ShieldInput(Pose(1.5, 0.5, 0.0), Command(), 1, b)
    assert shield(m, x, Command(0.2, 0.0)).action == "pass"


def test_keeps_off_static_obstacles_and_the_boundary() -> None:
    m = make_map()
    near_block = start(m, Pose(0.5, 1.5 - 0.0, 0.0))  # R4, blocked R5 to the east
    res = shield(m, near_block, Command(0.35, 0.0))
    p = step_unicycle(near_block.pose, res.command, dt_s=DT, params=m.bounds)
    assert distance_point_shape(p.point, Box(1.0, 1.0, 2.0, 2.0)) >= R
    edge = start(m, Pose(0.5, 0.01, -math.pi / 2))
    res = shield(m, edge, Command(0.35, 0.0))
    assert step_unicycle(edge.pose, res.command, dt_s=DT, params=m.bounds).y_m >= 0.0


def test_does_not_close_on_a_body_it_might_touch() -> None:
    m = make_map()
    body = MovingDisc(1.0 + 0.4 + 0.02, 2.5, 0.25, 0.0, 0.0)  # standing just ahead
    res = shield(m, start(m, Pose(1.0, 2.5, 0.0), (body,)), Command(0.35, 0.0))
    assert res.command.v_mps <= 0.0


def test_moves_out_of_the_way_of_a_walker_closing_in() -> None:
    """The robot was told to stand still; a walker heads straight at it: it moves."""
    m = make_map()
    walker = MovingDisc(0.5, 2.5 + 0.9, 0.25, 0.0, -0.5)
    res = shield(m, start(m, Pose(0.5, 2.5, 0.0), (walker,)), Command())
    assert res.action == "evade" and res.command.v_mps != 0.0


def test_without_evasion_it_only_keeps_off() -> None:
    m = make_map(evade=False)
    walker = MovingDisc(0.5, 2.5 + 0.9, 0.25, 0.0, -0.5)
    assert shield(m, start(m, Pose(0.5, 2.5, 0.0), (walker,)), Command()).action == "pass"


def test_required_sensing_radius_grows_with_braking() -> None:
    p = ShieldParams()
    free = required_sensing_radius_m(UnicycleParams(), p, radius_m=R, other_radius_m=0.25, dt_s=DT)
    slow = required_sensing_radius_m(
        UnicycleParams(a_max_mps2=0.5), p, radius_m=R, other_radius_m=0.25, dt_s=DT
    )
    assert free == pytest.approx(0.15 + 0.25 + (0.35 + 0.8) * DT)
    assert slow == pytest.approx(free + 0.8 * 0.7 + 0.35**2 / 1.0)


def test_the_braking_tail_stays_admissible() -> None:
    """The fallback's induction: braking from an admissible command is admissible."""
    m = make_map(a_max=0.5)
    x = start(m, Pose(0.5, 0.5, 0.3))
    cmd = Command(0.05, 0.2)
    pose = x.pose
    for _ in range(3):  # speed up while admissible
        cmd = limit_acceleration(cmd, Command(0.35, 0.2), m.bounds, DT)
        pose = step_unicycle(pose, cmd, dt_s=DT, params=m.bounds)
    x = ShieldInput(pose, cmd, 0, x.buchi)
    brake = brake_command(m, cmd)
    assert brake.v_mps == pytest.approx(cmd.v_mps - 0.05)
    pts = rollouts(pose, np.array([[brake.v_mps, 0.0]]), m.bounds, DT)
    assert pts[0, -1, 3] == 0.0


def _body_contacts(pose: Pose, v: float, discs: list[MovingDisc]) -> list[bool]:
    """For every body touching the robot: whether the robot's velocity closes on it."""
    out = []
    for d in discs:
        rel = (d.x_m - pose.x_m, d.y_m - pose.y_m)
        if math.hypot(*rel) < R + d.radius_m:
            out.append(
                v * (math.cos(pose.theta_rad) * rel[0] + math.sin(pose.theta_rad) * rel[1]) > 0
            )
    return out


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    a_max=st.sampled_from([None, 0.5, 1.5]),
)
def test_closed_loop_guarantee_under_random_commands_and_bodies(
    seed: int, a_max: float | None
) -> None:
    """Tick by tick for 150 ticks: no exit, no obstacle, no trap entry, never at fault."""
    rng = np.random.default_rng(seed)
    m = make_map(a_max=a_max)
    ws, task = m.workspace, m.task
    speed = m.params.others_speed_max_mps
    pose = Pose(0.5, 0.5, float(rng.uniform(-3, 3)))
    region = 0
    buchi = task.initial_buchi(region)
    last = Command()
    bodies = [np.array([2.5, 2.5]), np.array([0.5, 2.6])]
    vel = [np.zeros(2), np.zeros(2)]
    touching = [False, False]
    for _ in range(150):
        discs = [MovingDisc(float(b[0]), float(b[1]), 0.2, float(v[0]), float(v[1]))
                 for b, v in zip(bodies, vel, strict=True)]  # fmt: skip
        proposed = Command(float(rng.uniform(-0.4, 0.4)), float(rng.uniform(-0.4, 0.4)))
        res = shield(m, ShieldInput(pose, last, region, buchi, tuple(discs)), proposed)
        u = limit_acceleration(last, res.command, m.bounds, DT)
        assert u == res.command  # the shield's command respects the acceleration bound
        pose = step_unicycle(pose, u, dt_s=DT, params=m.bounds)
        last = u
        for k in range(2):  # bodies: any direction at up to the bound, toward the robot often
            aim = np.array([pose.x_m, pose.y_m]) - bodies[k]
            ang = math.atan2(aim[1], aim[0]) + float(rng.normal(0.0, 1.0))
            vel[k] = speed * float(rng.uniform(0.3, 1.0)) * np.array([math.cos(ang), math.sin(ang)])
            bodies[k] = bodies[k] + vel[k] * DT
        b = ws.bounds
        assert b.xmin_m <= pose.x_m <= b.xmax_m and b.ymin_m <= pose.y_m <= b.ymax_m
        assert distance_point_shape(pose.point, Box(1.0, 1.0, 2.0, 2.0)) >= R
        here = ws.region_index_at(pose.point)
        assert here is not None and here != ws.index_of("R2")
        if here != region:
            buchi = task.advance(buchi, here)
            region = here
        now = [MovingDisc(float(p[0]), float(p[1]), 0.2) for p in bodies]
        for k, d in enumerate(now):
            touch = math.hypot(d.x_m - pose.x_m, d.y_m - pose.y_m) < R + d.radius_m
            if touch and not touching[k]:  # an onset: the robot must not be closing
                assert not any(_body_contacts(pose, u.v_mps, [d])), (seed, pose, d, u)
            touching[k] = touch


def test_violations_names_the_first_rule_broken() -> None:
    m = make_map()
    pose = Pose(0.97, 0.5, 0.0)
    cands = np.array([[0.35, 0.0], [0.0, 0.0], [-0.35, 0.0]])
    pts = rollouts(pose, cands, m.bounds, DT)
    rules = violations(
        pts, static=m.static, traps=m.avoid_shapes(m.task.initial_buchi(0), 0),
        workspace=m.workspace, floor_m=R, radius_m=R, discs=(), reach_per_tick_m=0.08,
    )  # fmt: skip
    assert rules.tolist() == [3, 0, 0]


def test_shape_set_agrees_with_the_shapes() -> None:
    from ltlfleet.geometry import Polygon

    tri = Polygon((Point(0, 0), Point(2, 0), Point(0, 2)))
    s = shape_set([tri, Box(3, 3, 4, 4)])
    rng = np.random.default_rng(0)
    xy = rng.uniform(-1, 5, size=(200, 2))
    box = Box(3, 3, 4, 4)
    want_d = [min(distance_point_shape(Point(*p), s_), 9e9) for p in xy for s_ in (tri,)]
    want_d = [min(d, distance_point_shape(Point(*p), box)) for d, p in zip(want_d, xy, strict=True)]
    want_in = [tri.contains(Point(*p)) or box.contains(Point(*p)) for p in xy]
    assert np.allclose(s.distances(xy), want_d)
    assert s.contains(xy).tolist() == want_in
