"""One robot, its shield and one blind walker in open space: is the robot touched?

The robot (0.15 m, 0.35 m/s, 0.35 rad/s, 10 Hz) stands in the middle of an open 7 x 7 m
grid and its strategy proposes a fixed command (hold still, or drive straight on); the
safety shield decides what it does. A walker (0.25 m) starts ``start_m`` away at a
random bearing, heading at the robot (up to ``aim_m`` off centre), and walks like the
evaluation's random walkers: constant speed, heading diffusing with ``turn_std_radps``
per square-root second, never looking at the robot. The robot senses the walker
(centre and velocity) within 0.8 m. Used by tests/control/test_shield_evasion.py and
benchmarks/shield_duels.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ltlfleet.automata.translate import translate
from ltlfleet.control.shield.filter import ShieldInput, ShieldMap, shield, shield_map
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import MovingDisc, Pose
from ltlfleet.logic import parse
from ltlfleet.planning import compile_task
from ltlfleet.world import grid_workspace, transition_system
from ltlfleet.world.config import ShieldParams

DT = 0.1
R_ROBOT = 0.15
R_WALKER = 0.25
SENSING_M = 0.8
HOLD = Command()  # the strategy holds the robot still


def duel_map(**params: object) -> ShieldMap:
    """The open 7 x 7 grid with a task that has no trap region."""
    ws = grid_workspace(7, 7, 1.0)
    task = compile_task(transition_system(ws), translate(parse("[]<> R25")))
    return shield_map(task, ws, UnicycleParams(), R_ROBOT, DT, ShieldParams.model_validate(params))


@dataclass(frozen=True)
class Duel:
    touched: bool  # the footprints overlapped at some tick
    at_fault: bool  # at an onset the robot's velocity closed on the walker
    reversals: int  # times the applied speed changed sign


def duel(m: ShieldMap, seed: int, *, speed_mps: float, proposed: Command = HOLD,
         turn_std_radps: float = 1.0, start_m: float = 1.2, aim_m: float = 0.2,
         steps: int = 70) -> Duel:  # fmt: skip
    """Run one seeded encounter (see the module docstring)."""
    rng = np.random.default_rng([7, seed])
    pose = Pose(3.5, 3.5, float(rng.uniform(-math.pi, math.pi)))
    a = float(rng.uniform(-math.pi, math.pi))
    off = float(rng.uniform(-aim_m, aim_m))
    wx = pose.x_m + start_m * math.cos(a) - off * math.sin(a)
    wy = pose.y_m + start_m * math.sin(a) + off * math.cos(a)
    heading = a + math.pi
    last, evading, calm = Command(), False, 0
    touched = at_fault = False
    before = False
    reversals = 0
    for _ in range(steps):
        vx, vy = speed_mps * math.cos(heading), speed_mps * math.sin(heading)
        near = math.hypot(wx - pose.x_m, wy - pose.y_m) <= SENSING_M
        discs = (MovingDisc(wx, wy, R_WALKER, vx, vy),) if near else ()
        region = m.workspace.region_index_at(pose.point)
        x = ShieldInput(pose, last, region, m.task.initial_buchi(region), discs, frozenset(),
                        evading)  # fmt: skip
        res = shield(m, x, proposed)
        calm = 0 if res.action != "pass" else calm + 1
        evading = res.action == "evade" or (evading and calm < 5)
        if res.command.v_mps * last.v_mps < 0.0:
            reversals += 1
        th0 = pose.theta_rad
        pose = step_unicycle(pose, res.command, dt_s=DT, params=m.bounds)
        last = res.command
        wx, wy = wx + vx * DT, wy + vy * DT
        heading += float(rng.normal(0.0, turn_std_radps * math.sqrt(DT)))
        rel = (wx - pose.x_m, wy - pose.y_m)
        now = math.hypot(*rel) < R_ROBOT + R_WALKER
        if now and not before:
            touched = True
            for th in (th0, pose.theta_rad):
                if last.v_mps * (math.cos(th) * rel[0] + math.sin(th) * rel[1]) > 0.0:
                    at_fault = True
        before = now
    return Duel(touched, at_fault, reversals)
