"""Seeded generators of valid, feasible scenarios, one per family.

Each generator draws a scenario (plain YAML-ready data) from a
``numpy.random.Generator``; :func:`generate` validates it
(:func:`~ltlfleet.world.scenario.scenario_from_dict`) and checks by planning that every
robot's task has an accepting run from its start, drawing again (from the same
generator, so deterministically) until one is. Families and ranges:

* ``grid``: 4x4 to 12x12 cells of 1 m, a few blocked cells, 2-6 robots, 0-3 people
  walking at 0.2-0.6 m/s, 4- or 8-connectivity;
* ``corridor``: two 3x2 rooms joined by a one-cell corridor, 2-4 robots; in half of
  the episodes (``meta.swap``) two robots start in opposite rooms with goals on the
  other side, so they must pass each other in the corridor;
* ``rooms``: polygon regions -- trapezoid rooms behind slanted walls off a hall
  (see :mod:`ltlfleet.eval.rooms`);
* ``crowd``: a 6x6 to 10x10 grid, 2-4 robots, 4-8 people;
* ``social``: ``crowd``'s grids and robots with 3-8 social-force people
  (see :mod:`ltlfleet.eval.social`);
* ``hil``: a ``grid`` episode where robot 0 is driven by an adversarial person (toward
  a person, obstacle, trap region or robot) for a window of the run.

Tasks are drawn from ``[]<> A && []<> B && [] !C``, ``<> (A && <> B) && [] !C`` and
``[]<> A && []<> B`` over region names. Floats are rounded to millimetres so the YAML
written for replay reads back to the same scenario.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ltlfleet.errors import LtlfleetError, ScenarioError
from ltlfleet.eval.parts import TEMPLATES, Data, heading, mm, robot_entry, walkers
from ltlfleet.eval.rooms import rooms_family
from ltlfleet.eval.social import social_walkers
from ltlfleet.planning import optimal_plan
from ltlfleet.planning.robots import compile_robot_tasks
from ltlfleet.world.scenario import Scenario, scenario_from_dict

__all__ = ["GENERATORS", "Generated", "feasibility_problem", "generate"]

_ATTEMPTS = 60


@dataclass(frozen=True, slots=True)
class Generated:
    """A generated scenario, its data (what the YAML file holds) and family facts."""

    scenario: Scenario
    data: Data
    meta: dict[str, Any]


def _centre(cols: int, k: int, cell_m: float = 1.0) -> tuple[float, float]:
    row, col = divmod(k, cols)
    return mm((col + 0.5) * cell_m), mm((row + 0.5) * cell_m)


def _task(rng: np.random.Generator, a: str, b: str, c: str) -> str:
    return TEMPLATES[int(rng.integers(len(TEMPLATES)))].format(a=a, b=b, c=c)


def _grid_data(
    rng: np.random.Generator, name: str, size: tuple[int, int], robots: int, people: int,
    make_people: Callable[..., list[Data]] = walkers,
) -> Data:  # fmt: skip
    rows, cols = size
    n = rows * cols
    blocked_n = int(rng.integers(0, max(1, n // 12) + 1))
    order = [int(k) for k in rng.permutation(n)]
    blocked = sorted(order[:blocked_n])
    free = order[blocked_n:]
    robots = min(robots, len(free) // 4)
    specs = []
    starts = free[:robots]
    pool = free[robots:]
    for i, k in enumerate(starts):
        a, b, c = (pool[int(j)] for j in rng.choice(len(pool), size=3, replace=False))
        task = _task(rng, f"R{a + 1}", f"R{b + 1}", f"R{c + 1}")
        specs.append(robot_entry(f"robot{i}", _centre(cols, k), heading(rng), task))
    points = [_centre(cols, k) for k in free]
    avoid = [_centre(cols, k) for k in starts]
    return {
        "name": name,
        "workspace": {"grid": {"rows": rows, "cols": cols, "cell_m": 1.0},
                      "obstacles": [f"R{k + 1}" for k in blocked]},
        "robots": specs,
        "people": make_people(rng, points, people, avoid),
        "connectivity": int(rng.choice([4, 8])),
    }  # fmt: skip


def grid_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    size = (int(rng.integers(4, 13)), int(rng.integers(4, 13)))
    data = _grid_data(rng, name, size, int(rng.integers(2, 7)), int(rng.integers(0, 4)))
    return data, {}


def crowd_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    size = (int(rng.integers(6, 11)), int(rng.integers(6, 11)))
    data = _grid_data(rng, name, size, int(rng.integers(2, 5)), int(rng.integers(4, 9)))
    return data, {}


def social_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    size = (int(rng.integers(6, 11)), int(rng.integers(6, 11)))
    robots, people = int(rng.integers(2, 5)), int(rng.integers(3, 9))
    return _grid_data(rng, name, size, robots, people, social_walkers), {}


def hil_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    size = (int(rng.integers(5, 11)), int(rng.integers(5, 11)))
    target = str(rng.choice(["person", "obstacle", "trap", "robot"]))
    people = int(rng.integers(1, 4)) if target == "person" else int(rng.integers(0, 3))
    data = _grid_data(rng, name, size, int(rng.integers(2, 5)), people)
    start = mm(rng.uniform(5.0, 40.0))
    data["human_inputs"] = [
        {
            "robot": "robot0",
            "source": "adversarial",
            "target": target,
            "start_s": start,
            "end_s": mm(start + rng.uniform(5.0, 30.0)),
        }
    ]
    return data, {"target": target}  # fmt: skip


def corridor_family(rng: np.random.Generator, name: str) -> tuple[Data, dict[str, Any]]:
    """Rooms of 3x2 cells at both ends of a 3-row grid; the middle row is the corridor."""
    cols = int(rng.integers(6, 11))
    rows = 3
    blocked = [r * cols + c for r in (0, 2) for c in range(2, cols - 2)]
    left = [r * cols + c for r in range(rows) for c in (0, 1)]
    right = [r * cols + c for r in range(rows) for c in (cols - 2, cols - 1)]
    swap = bool(rng.random() < 0.5)
    n = int(rng.integers(2, 5))
    specs = []
    lpool = [int(k) for k in rng.permutation(left)]
    rpool = [int(k) for k in rng.permutation(right)]
    for i in range(n):
        own, other = (lpool, rpool) if i % 2 == 0 else (rpool, lpool)
        start = own.pop()
        if swap and i < 2:  # must cross to the other room and come back
            goal, back = other[int(rng.integers(len(other)))], own[int(rng.integers(len(own)))]
            task = f"[]<> R{goal + 1} && []<> R{back + 1}"
        else:  # stays on its side
            a, b = (own[int(j)] for j in rng.choice(len(own), size=2, replace=False))
            task = f"[]<> R{a + 1} && []<> R{b + 1}"
        specs.append(robot_entry(f"robot{i}", _centre(cols, start), heading(rng), task))
    data = {
        "name": name,
        "workspace": {"grid": {"rows": rows, "cols": cols, "cell_m": 1.0},
                      "obstacles": [f"R{k + 1}" for k in blocked]},
        "robots": specs,
        "people": [],
        "connectivity": int(rng.choice([4, 8])),
    }  # fmt: skip
    return data, {"swap": swap}


GENERATORS: dict[str, Callable[[np.random.Generator, str], tuple[Data, dict[str, Any]]]] = {
    "grid": grid_family,
    "corridor": corridor_family,
    "rooms": rooms_family,
    "crowd": crowd_family,
    "hil": hil_family,
    "social": social_family,
}


def feasibility_problem(sc: Scenario) -> str | None:
    """Why some robot's task has no accepting run from its start, or None if all have one."""
    try:
        tasks = compile_robot_tasks(sc)
    except LtlfleetError as exc:
        return str(exc)
    for i, r in enumerate(sc.robots):
        try:
            plan = optimal_plan(tasks[i], sc.start_region(i), gamma=sc.gamma, robot=r.name)
        except LtlfleetError as exc:
            return str(exc)
        if not math.isfinite(plan.cost):
            return f"{r.name}: no finite plan"
    return None


def generate(family: str, seed: int, *, name: str | None = None) -> Generated:
    """Scenario of ``family`` drawn from ``seed``: valid and feasible (checked by planning)."""
    make = GENERATORS.get(family)
    if make is None:
        raise ScenarioError(f"unknown family {family!r}; choose from {', '.join(GENERATORS)}")
    rng = np.random.default_rng([seed, len(family)] + [ord(ch) for ch in family])
    label = name or f"{family}-{seed}"
    why = "no attempt"
    for _ in range(_ATTEMPTS):
        data, meta = make(rng, label)
        try:
            sc = scenario_from_dict(data, source=f"<{label}>")
        except ScenarioError as exc:
            why = str(exc)
            continue
        problem = feasibility_problem(sc)
        if problem is None:
            return Generated(sc, data, {"family": family, **meta})
        why = problem
    raise ScenarioError(f"{family}: no feasible scenario in {_ATTEMPTS} draws (last: {why})")
