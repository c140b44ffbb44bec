"""The ``social`` family's people: social-force pedestrians on a ``crowd``-like grid.

:func:`social_walkers` has the signature of :func:`ltlfleet.eval.parts.walkers`, so the
grid builder of :mod:`ltlfleet.eval.generators` draws the workspace and the robots
exactly as for ``crowd`` and only the people differ: each walks by Helbing & Molnár's
social forces (``kind: social``, the model's default parameters), seeing the robots and
the other people, at a desired speed of 0.2-0.6 m/s. Half of them are given three free
cell centres as goals (visited in turn, cycling); the others draw their goals at run
time in the free workspace from their own seeded generator (``goals: []``).
"""

from __future__ import annotations

import math

import numpy as np

from ltlfleet.eval.parts import Data, mm

__all__ = ["social_walkers"]

_CLEARANCE_M = 1.2  # from every robot start, as the blind walkers of the other families


def social_walkers(
    rng: np.random.Generator, points: list[tuple[float, float]], count: int,
    avoid: list[tuple[float, float]],
) -> list[Data]:  # fmt: skip
    """``count`` social-force people starting at ``points`` (free cell centres) at least
    1.2 m from every point of ``avoid`` (the robot starts)."""
    people: list[Data] = []
    far = [p for p in points if min((math.dist(p, q) for q in avoid), default=9.0) > _CLEARANCE_M]
    for j in range(count):
        if not far:
            break
        start = far.pop(int(rng.integers(len(far))))
        motion: Data = {"kind": "social", "start": list(start),
                        "speed_mps": mm(rng.uniform(0.2, 0.6))}  # fmt: skip
        if rng.random() < 0.5:
            picks = rng.choice(len(points), size=min(3, len(points)), replace=False)
            motion["goals"] = [list(points[int(g)]) for g in picks]
        people.append({"name": f"person{j}", "radius_m": 0.25, "motion": motion})
    return people
