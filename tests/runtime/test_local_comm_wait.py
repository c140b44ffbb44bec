"""While a local-comm robot lets walkers pass it turns on the spot towards its way on.

A robot that gave way to a walker waits at its leaf (mode ``hold``, ``waiting``,
``people_only``) facing wherever its branch ended; the plan follower used to turn it
only after the wait (0.35 rad/s: 4.5 s a quarter turn). Turning on the spot does not
move its footprint, so it turns during the wait: the command is a pure rotation
towards its next plan region's centre (or its reverse, where the follower drives
backwards), zero once it faces that way.
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from ltlfleet.control.nominal import start_progress
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import optimal_plan
from ltlfleet.runtime.strategies import Observation
from ltlfleet.runtime.strategies import local_comm as lc
from ltlfleet.sim.sensing import SensedDisc

from .test_local_comm import _patrol_context

CTX = _patrol_context("wait-turn")


def _decide(heading_rad: float, mem: lc.LocalCommMemory) -> Any:
    ws, task = CTX.workspace, CTX.task
    here = ws.index_of("R1")
    buchi = task.initial_buchi(here)
    free = optimal_plan(task, here, buchi, gamma=CTX.gamma)
    progress = start_progress(free, here)
    assert ws.regions[progress.target].name == "R2"  # the way on is east, along the row
    walker = SensedDisc("person", "walker", Point(1.2, 1.0), 0.0, -0.3, 0.25)  # crossing
    obs = Observation(0.5, Pose(0.3, 0.5, heading_rad), lc._STOP, here, buchi, progress,
                      (), (walker,))
    return lc.LocalCommStrategy().decide(CTX, obs, mem)


WAITING = lc.LocalCommMemory(mode="hold", waiting=True, people_only=True, hold_until_s=0.0)


@pytest.mark.parametrize(("heading_rad", "sign"), [(math.pi / 2, -1), (-math.pi / 2, 1),
                                                   (1.2, -1), (-1.0, 1)])
def test_a_robot_letting_walkers_pass_turns_towards_its_next_region(
    heading_rad: float, sign: int
) -> None:
    d = _decide(heading_rad, WAITING)
    assert d.memory.mode == "hold" and d.memory.waiting and d.plan is None  # still waiting
    assert d.command.v_mps == 0.0
    assert sign * d.command.w_radps > 0.05  # the short way round towards R2


@pytest.mark.parametrize("heading_rad", [0.0, math.pi])  # facing it, or backing to it
def test_a_robot_facing_its_way_on_stands_still_while_it_waits(heading_rad: float) -> None:
    d = _decide(heading_rad, WAITING)
    assert d.memory.mode == "hold" and d.memory.waiting
    assert abs(d.command.v_mps) < 1e-12 and abs(d.command.w_radps) < 0.05


def test_waiting_for_a_robot_is_still_standing_still() -> None:
    """Only a wait for people turns (a robot's wait keeps the paper's behaviour)."""
    d = _decide(math.pi / 2, lc.LocalCommMemory(mode="hold", waiting=True, people_only=False,
                                                hold_until_s=0.0))
    assert d.command.v_mps == 0.0 and d.command.w_radps == 0.0
