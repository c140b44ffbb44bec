"""Seeded random episodes for the shield's tests: grids, blocked cells, robots with
tasks like ``[]<> A && []<> B && [] !C``, walkers that never react to robots (random
walks and walkers heading through the robots' goals), optionally an adversarial person
driving one robot and an acceleration bound on every robot.

Every episode is feasible (checked by planning); the sensing radius is what the
shield's guarantee assumes (:func:`ltlfleet.control.shield.required_sensing_radius_m`),
so the tests measure the guarantee inside its assumptions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ltlfleet.control.shield.filter import required_sensing_radius_m
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.runtime.setup import prepare
from ltlfleet.world.config import ShieldParams
from ltlfleet.world.scenario import Scenario, scenario_from_dict

FOOTPRINT_M = 0.15
PERSON_M = 0.25


def _centre(cell: int, cols: int) -> tuple[float, float]:
    return (cell % cols + 0.5, cell // cols + 0.5)


def sensing_for(a_max: float | None, dt_s: float = 0.1) -> float:
    """The sensing radius the guarantee needs, at least the paper's 0.8 m."""
    need = required_sensing_radius_m(
        UnicycleParams(a_max_mps2=a_max), ShieldParams(), radius_m=FOOTPRINT_M,
        other_radius_m=PERSON_M, dt_s=dt_s,
    )  # fmt: skip
    return max(0.8, round(need + 0.01, 2))


def _draw(rng: np.random.Generator, *, adversary: bool | None) -> dict[str, Any]:
    rows, cols = (int(v) for v in rng.integers(4, 8, size=2))
    cells = [int(c) for c in rng.permutation(rows * cols)]
    blocked = cells[: int(rng.integers(0, 3))]
    free = cells[len(blocked) :]
    n_robots = int(rng.integers(2, 4))
    starts, free = free[:n_robots], free[n_robots:]
    a_max = None if rng.random() < 0.5 else float(rng.uniform(0.5, 2.0))
    sensing = sensing_for(a_max)
    robots = []
    goals: list[tuple[float, float]] = []
    for i, s in enumerate(starts):
        a, b, c = (int(x) for x in rng.choice(len(free), size=3, replace=False))
        x, y = _centre(s, cols)
        task = f"[]<> R{free[a] + 1} && []<> R{free[b] + 1} && [] !R{free[c] + 1}"
        robots.append({
            "name": f"r{i}", "start": {"x_m": x, "y_m": y, "theta_rad": float(rng.uniform(-3, 3))},
            "task": task, "sensing_radius_m": sensing, "a_max_mps2": a_max,
        })  # fmt: skip
        goals += [_centre(free[a], cols), _centre(free[b], cols)]
    people = []
    for k in range(int(rng.integers(1, 4))):
        speed = float(rng.uniform(0.2, 0.6))
        while True:
            px, py = float(rng.uniform(0.3, cols - 0.3)), float(rng.uniform(0.3, rows - 0.3))
            if min(np.hypot(px - r["start"]["x_m"], py - r["start"]["y_m"]) for r in robots) > 1.2:
                break
        if rng.random() < 0.5:
            motion = {"kind": "random-walk", "start": [px, py], "speed_mps": speed,
                      "seed": int(rng.integers(1 << 30))}  # fmt: skip
        else:  # straight through the robots' goals and starts, ignoring them
            pts = [list(goals[int(j)]) for j in rng.permutation(len(goals))[:3]]
            motion = {"kind": "goal-seeking", "start": [px, py], "goals": pts, "speed_mps": speed}
        people.append({"name": f"p{k}", "radius_m": PERSON_M, "motion": motion})
    data: dict[str, Any] = {
        "name": "shield-episode",
        "workspace": {"grid": {"rows": rows, "cols": cols, "cell_m": 1.0},
                      "obstacles": [f"R{c + 1}" for c in blocked]},
        "robots": robots, "people": people, "connectivity": int(rng.choice([4, 8])),
        "duration_s": 30.0, "dt_s": 0.1, "seed": int(rng.integers(1 << 30)),
    }  # fmt: skip
    if adversary if adversary is not None else rng.random() < 0.5:
        target = str(rng.choice(["person", "obstacle", "trap", "robot"]))
        data["human_inputs"] = [{"robot": "r0", "source": "adversarial", "target": target,
                                 "start_s": 2.0, "end_s": 25.0}]  # fmt: skip
    return data


def random_episode(seed: int, *, adversary: bool | None = None) -> Scenario:
    """A feasible random episode (redrawn from the same seed until planning succeeds)."""
    rng = np.random.default_rng(seed)
    for _ in range(50):
        sc = scenario_from_dict(_draw(rng, adversary=adversary))
        try:
            prepare(sc)
        except InfeasibleTaskError:
            continue
        return sc
    raise AssertionError(f"no feasible episode from seed {seed}")


def with_shield(sc: Scenario, enabled: bool) -> Scenario:
    return sc.model_copy(update={"shield": sc.shield.model_copy(update={"enabled": enabled})})
