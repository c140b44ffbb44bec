"""Seeded random standoff scenarios: a swap through a one-cell corridor, two rooms with
two doors (tests/runtime/test_standoffs.py, benchmarks/standoffs.py).

Grid cells are numbered row by row from the lower left (``R1`` is column 0, row 0).
"""

from __future__ import annotations

import math

import numpy as np

from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.world.scenario import Scenario


def _cell(row: int, col: int, cols: int) -> str:
    return f"R{row * cols + col + 1}"


def _robot(name: str, row: int, col: int, theta: float, task: str) -> str:
    return (f"  - name: {name}\n    start: {{x_m: {col + 0.5}, y_m: {row + 0.5}, "
            f"theta_rad: {theta:.3f}}}\n    task: \"{task}\"\n")


def corridor_swap(seed: int, *, strategy: str = "comm-free", duration_s: float = 180.0
                  ) -> Scenario:
    """Two rooms joined by a one-cell corridor; each robot must visit a cell in the other
    room and come back, so they meet in the corridor (a forced swap)."""
    rng = np.random.default_rng(seed)
    rows = 3
    left, length, right = int(rng.integers(2, 4)), int(rng.integers(2, 5)), int(rng.integers(2, 4))
    cols = left + length + right
    lane = int(rng.integers(0, rows))
    walls = [_cell(r, c, cols) for r in range(rows) for c in range(left, left + length)
             if r != lane]
    def room_cell(lo: int, hi: int) -> tuple[int, int]:
        return int(rng.integers(0, rows)), int(rng.integers(lo, hi))
    a0, b0 = room_cell(0, left), room_cell(left + length, cols)
    ga, gb = room_cell(left + length, cols), room_cell(0, left)
    home_a, home_b = room_cell(0, left), room_cell(left + length, cols)
    thetas = rng.uniform(-math.pi, math.pi, size=2)
    robots = (
        _robot("rosie0", *a0, float(thetas[0]),
               f"[]<> {_cell(*ga, cols)} && []<> {_cell(*home_a, cols)}")
        + _robot("rosie1", *b0, float(thetas[1]),
                 f"[]<> {_cell(*gb, cols)} && []<> {_cell(*home_b, cols)}")
    )
    text = (f"name: corridor-swap-{seed}\nworkspace:\n  grid: {{rows: {rows}, cols: {cols}, "
            f"cell_m: 1.0}}\n  obstacles: [{', '.join(walls)}]\nrobots:\n{robots}"
            f"strategy: {strategy}\nduration_s: {duration_s}\ndt_s: 0.1\nseed: {seed}\n")
    return parse_scenario_text(text, source=f"corridor_swap({seed})")


def two_rooms(seed: int, *, robots: int = 4, strategy: str = "comm-free",
              duration_s: float = 180.0) -> Scenario:
    """Two 3-column rooms split by a wall with two one-cell doors; every robot patrols a
    cell in each room, half of them starting on each side."""
    rng = np.random.default_rng(seed)
    rows, side = int(rng.integers(4, 6)), 3
    cols = 2 * side + 1
    doors = (int(rng.integers(0, 2)), int(rng.integers(rows - 2, rows)))
    walls = [_cell(r, side, cols) for r in range(rows) if r not in doors]
    starts = rng.permutation([(r, c) for r in range(rows) for c in range(cols) if c != side])
    text = []
    for k in range(robots):
        r, c = (int(v) for v in starts[k])
        own, far = (0, side) if c < side else (side + 1, cols)
        other = (side + 1, cols) if c < side else (0, side)
        g1 = _cell(int(rng.integers(0, rows)), int(rng.integers(*other)), cols)
        g2 = _cell(int(rng.integers(0, rows)), int(rng.integers(own, far)), cols)
        theta = float(rng.uniform(-math.pi, math.pi))
        text.append(_robot(f"rosie{k}", r, c, theta, f"[]<> {g1} && []<> {g2}"))
    body = (f"name: two-rooms-{seed}\nworkspace:\n  grid: {{rows: {rows}, cols: {cols}, "
            f"cell_m: 1.0}}\n  obstacles: [{', '.join(walls)}]\nrobots:\n{''.join(text)}"
            f"strategy: {strategy}\nduration_s: {duration_s}\ndt_s: 0.1\nseed: {seed}\n")
    return parse_scenario_text(body, source=f"two_rooms({seed})")


def longest_still_s(xy: np.ndarray, dt_s: float, radius_m: float = 0.25) -> float:
    """The longest time the robot stayed within ``radius_m`` of one point (a standoff or
    a deadlock shows here; a robot patrolling never stands still for long)."""
    best, start = 0, 0
    for k in range(1, len(xy)):
        while np.hypot(*(xy[k] - xy[start])) > radius_m:
            start += 1
        best = max(best, k - start)
    return best * dt_s
