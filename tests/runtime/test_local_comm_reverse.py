"""local-comm drives backwards to a plan target behind it, never back across the edge it
just crossed (``local_comm_motion.drive``).

Turning on the spot at w_max = 0.35 rad/s costs 9 s a half turn; a yield leaves the robot
facing wherever its branch ended. The seed-9 misses spent 36-42 s of 180 s turning in
plan mode (crowd-0002 robot0 and robot2).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

from ltlfleet.control.nominal import nominal_command
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.geometry import Point, Pose
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.runtime.strategies.local_comm_motion import drive
from ltlfleet.world.config import NominalParams
from ltlfleet.world.scenario import scenario_from_dict

CTX = SimpleNamespace(nominal=NominalParams(), bounds=UnicycleParams(0.35, 0.35))


def test_drive_reverses_to_a_goal_behind() -> None:
    pose, goal = Pose(0.5, 0.5, 0.0), Point(-0.5, 0.6)
    cmd = drive(CTX, pose, goal, SimpleNamespace(target=3, previous=None))  # type: ignore[arg-type]
    assert cmd.v_mps < 0.0  # backs straight off, no half turn
    ahead = drive(CTX, pose, Point(1.5, 0.6), SimpleNamespace(target=3, previous=None))  # type: ignore[arg-type]
    assert ahead == nominal_command(pose, Point(1.5, 0.6), CTX.nominal, CTX.bounds)
    assert ahead.v_mps > 0.0


def test_drive_turns_for_the_region_just_left() -> None:
    pose, goal = Pose(0.5, 0.5, 0.0), Point(-0.5, 0.6)
    cmd = drive(CTX, pose, goal, SimpleNamespace(target=3, previous=3))  # type: ignore[arg-type]
    assert cmd.v_mps == 0.0 and cmd.w_radps != 0.0  # turns on the spot


def _two_cells(theta: float, task: str) -> dict[str, object]:
    return {
        "workspace": {"grid": {"rows": 1, "cols": 4, "cell_m": 1.0}},
        "robots": [{"name": "a", "start": {"x_m": 1.5, "y_m": 0.5, "theta_rad": theta},
                    "task": task}],
        "strategy": "local-comm", "duration_s": 40.0, "dt_s": 0.1, "seed": 0,
    }


def test_a_robot_facing_away_backs_to_its_target() -> None:
    # start in R2 facing west, the plan's targets R3, R4 lie east: it reverses at once
    res = run_scenario(scenario_from_dict(_two_cells(math.pi, "<> R4")), duration_s=5.0)
    v, x = res.trace.robots[1:11, 0, 3], res.trace.robots[:, 0, 0]
    assert (v < -0.05).all()  # backing from the first tick: no 9 s half turn first
    assert x.max() > 3.0  # in R4 within 5 s


def test_no_shuttle_across_a_shared_edge() -> None:
    # GF R2 && GF R3 on adjacent cells: each visit needs a half turn (the target is the
    # region just left), so 40 s hold a few cycles, not one per boundary crossing
    res = run_scenario(scenario_from_dict(_two_cells(0.0, "[]<> R2 && []<> R3")))
    cycles = res.stats[0].suffix_cycles
    assert 1 <= cycles <= 40.0 / (math.pi / 0.35)
