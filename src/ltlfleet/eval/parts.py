"""Pieces every scenario family draws from: task templates, robot entries, headings, walkers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["TEMPLATES", "Data", "heading", "mm", "robot_entry", "walkers"]

Data = dict[str, Any]
TEMPLATES = (
    "[]<> {a} && []<> {b} && [] !{c}",
    "<> ({a} && <> {b}) && [] !{c}",
    "[]<> {a} && []<> {b}",
)


def mm(x: float) -> float:
    return round(float(x), 3)


def robot_entry(name: str, xy: tuple[float, float], theta: float, task: str) -> Data:
    return {"name": name, "start": {"x_m": xy[0], "y_m": xy[1], "theta_rad": mm(theta)},
            "task": task}  # fmt: skip


def heading(rng: np.random.Generator) -> float:
    return float(rng.uniform(-math.pi, math.pi))


def walkers(
    rng: np.random.Generator, points: list[tuple[float, float]], count: int,
    avoid: list[tuple[float, float]],
) -> list[Data]:  # fmt: skip
    """``count`` people walking (goal-seeking or random walk) between ``points``."""
    people: list[Data] = []
    starts = [p for p in points if min((math.dist(p, q) for q in avoid), default=9.0) > 1.2]
    for j in range(count):
        if not starts:
            break
        start = starts.pop(int(rng.integers(len(starts))))
        speed = mm(rng.uniform(0.2, 0.6))
        if rng.random() < 0.7:
            goals = [points[int(g)] for g in rng.choice(len(points), size=min(3, len(points)),
                                                       replace=False)]  # fmt: skip
            motion: Data = {"kind": "goal-seeking", "start": list(start),
                            "goals": [list(g) for g in goals], "speed_mps": speed}  # fmt: skip
        else:
            motion = {"kind": "random-walk", "start": list(start), "speed_mps": speed}
        people.append({"name": f"person{j}", "radius_m": 0.25, "motion": motion})
    return people
