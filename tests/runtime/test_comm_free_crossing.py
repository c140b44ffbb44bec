"""The comm-free crossing rule: who waits where two robots' ways cross."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ltlfleet.coordination.crossing import MIN_CROSSING_SIN, reaches_crossing_first
from ltlfleet.geometry import Point
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario


def test_two_robots_never_both_reach_the_crossing_first() -> None:
    """Judged from the same two lines and speeds, exactly one robot goes first wherever
    the lines cross ahead of both; never both (which would be a collision course)."""
    rng = random.Random(11)
    crossings = 0
    for _ in range(5000):
        a, b = Point(rng.uniform(-1, 1), rng.uniform(-1, 1)), Point(rng.uniform(-1, 1),
                                                                     rng.uniform(-1, 1))
        ha, hb = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
        sa, sb = rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5)
        va, vb = (sa * math.cos(ha), sa * math.sin(ha)), (sb * math.cos(hb), sb * math.sin(hb))
        b_first = reaches_crossing_first(a, va, sa, b, vb, me="a", other="b")
        a_first = reaches_crossing_first(b, vb, sb, a, va, me="b", other="a")
        assert not (a_first and b_first)
        d = (b.x_m - a.x_m, b.y_m - a.y_m)
        sin = math.sin(hb - ha)
        ahead_a = (d[0] * math.sin(hb) - d[1] * math.cos(hb)) / sin > 0 if sin else False
        ahead_b = (d[0] * math.sin(ha) - d[1] * math.cos(ha)) / sin > 0 if sin else False
        if abs(sin) >= MIN_CROSSING_SIN and ahead_a and ahead_b:
            crossings += 1
            assert a_first or b_first
    assert crossings > 500


def test_a_robot_standing_still_is_not_yielded_to() -> None:
    here, there = Point(0.0, -0.6), Point(-0.6, 0.0)
    assert reaches_crossing_first(here, (0.0, 1.0), 0.35, there, (0.35, 0.0), me="b",
                                  other="a")
    assert not reaches_crossing_first(here, (0.0, 1.0), 0.35, there, (0.0, 0.0), me="b",
                                      other="a")


# Two robots bound for the centre cell R5 of a 3x3 grid at the same time, one from below
# and one from the left (eval grid-0010 of seed 23, robot0 and robot3, at t = 12.7 s).
CROSSING = """
name: crossing
workspace:
  grid: {rows: 3, cols: 3, cell_m: 1.0}
robots:
  - name: a
    start: {x_m: 1.5, y_m: 0.2, theta_rad: 1.5708}
    task: "<> R8"
  - name: b
    start: {x_m: 0.25, y_m: 1.5, theta_rad: 0.0}
    task: "<> R6"
strategy: comm-free
duration_s: 16
seed: 0
"""


def _entered_s(res: RunResult, robot: int, region: str) -> float:
    ws, tr = res.model.workspace, res.trace
    for t, row in zip(tr.times_s, tr.robots[:, robot], strict=True):
        i = ws.region_index_at(Point(float(row[0]), float(row[1])))
        if i is not None and ws.regions[i].name == region:
            return float(t)
    return math.inf


@pytest.mark.parametrize("back_m", [0.0, 0.1, 0.2])
def test_at_a_perpendicular_crossing_one_robot_waits_and_neither_backs_off(
        back_m: float) -> None:
    """Without the rule both MPCs backed off from the other (0.85 m reversed by one robot
    with ``back_m`` 0): now the later one stands, the other drives on, neither drives
    backwards before it is in its goal region, and both are there within 3.5 s of
    driving there alone (5 s each)."""
    text = CROSSING.replace("y_m: 0.2,", f"y_m: {0.2 + back_m:.2f},")
    res = run_scenario(parse_scenario_text(text))
    tr = res.trace
    dt = float(tr.times_s[1] - tr.times_s[0])
    for i, goal in enumerate(("R8", "R6")):
        there = _entered_s(res, i, goal)
        assert there < 8.5
        before = tr.times_s < there
        assert float(np.clip(-tr.robots[before, i, 3], 0.0, None).sum() * dt) < 0.05
    assert res.collisions == 0
    gaps = np.hypot(*(tr.robots[:, 0, :2] - tr.robots[:, 1, :2]).T)
    assert gaps.min() >= 0.3  # the two footprints never touch
