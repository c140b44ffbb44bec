"""Pace: the shield leaves a robot's command alone where nothing is in the way.

Issue 11 asks whether shielded robots are slower than nominal ones where they are not
in a real conflict. The shield must then pass the strategy's command unchanged: with
no body near, with bodies that stand or move away beyond the reach of one tick, and
with a walker that passes by without coming at the robot. These tests fail if the
shield brakes, limits or evades in any of those cases (e.g. a margin larger than its
guarantee needs, or an evasion triggered by a body that is not closing in).
"""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.automata.translate import translate
from ltlfleet.control.shield.filter import ShieldInput, ShieldMap, shield, shield_map
from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.geometry import MovingDisc, Pose
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.world import grid_workspace, transition_system
from ltlfleet.world.config import ShieldParams

DT = 0.1
R = 0.15
BOUNDS = UnicycleParams()  # 0.35 m/s, 0.35 rad/s, no acceleration bound (as in eval)


def _open_map() -> ShieldMap:
    """A 6 x 6 grid with no obstacle and no trap region anywhere."""
    ws = grid_workspace(6, 6, 1.0)
    task = compile_task(transition_system(ws), translate(parse("[]<> R1 && []<> R36")))
    return shield_map(task, ws, BOUNDS, R, DT, ShieldParams())


MAP = _open_map()


def _input(pose: Pose, last: Command, discs: tuple[MovingDisc, ...]) -> ShieldInput:
    region = MAP.workspace.region_index_at(pose.point)
    assert region is not None
    return ShieldInput(pose, last, region, MAP.task.initial_buchi(region), discs)


@settings(max_examples=60, deadline=None)
@given(
    x=st.floats(1.2, 4.8), y=st.floats(1.2, 4.8), th=st.floats(-math.pi, math.pi),
    v=st.floats(-0.35, 0.35), w=st.floats(-0.35, 0.35),
    bodies=st.lists(
        st.tuples(st.floats(0.2, 1.2), st.floats(-math.pi, math.pi), st.floats(0.0, 0.8),
                  st.floats(-1.5, 1.5), st.booleans()),
        max_size=3,
    ),
)
def test_bodies_that_stand_or_move_away_leave_the_command_unchanged(
    x: float, y: float, th: float, v: float, w: float,
    bodies: list[tuple[float, float, float, float, bool]],
) -> None:
    """Bodies standing or moving away, footprint gap >= 0.2 m (more than one tick of the
    robot plus one tick of a body at the assumed 0.8 m/s): the command passes as is."""
    pose = Pose(x, y, th)
    discs = []
    for gap, bearing, speed, turn, person in bodies:
        radius = 0.25 if person else R
        d = R + radius + gap
        bx, by = x + d * math.cos(bearing), y + d * math.sin(bearing)
        away = bearing + turn  # |turn| < pi/2: the velocity points away from the robot
        discs.append(MovingDisc(bx, by, radius, speed * math.cos(away), speed * math.sin(away)))
    cmd = Command(v, w)
    res = shield(MAP, _input(pose, cmd, tuple(discs)), cmd)
    assert res.action == "pass", (res, discs)
    assert res.command == cmd


def test_with_nothing_sensed_full_speed_passes_everywhere_in_the_open() -> None:
    for k in range(36):
        pose = Pose(0.5 + k % 6, 0.5 + k // 6, 0.3 * k)
        cmd = Command(0.35, 0.0)
        res = shield(MAP, _input(pose, cmd, ()), cmd)
        assert res.action == "pass" and res.command == cmd, pose


def test_a_walker_passing_by_is_not_evaded() -> None:
    """A walker crossing 0.8 m ahead of a robot driving at full speed, moving across and
    slightly away: predicted to stay clear, so neither a limit nor an evasion."""
    pose = Pose(2.5, 2.5, 0.0)
    cmd = Command(0.35, 0.0)
    walker = MovingDisc(2.5 + 0.9, 2.5 + 0.3, 0.25, 0.0, 0.5)  # ahead-left, walking north
    res = shield(MAP, _input(pose, cmd, (walker,)), cmd)
    assert res.action == "pass" and res.command == cmd
