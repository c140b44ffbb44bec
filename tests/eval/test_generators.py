"""Scenario generators: valid, feasible, seeded, in the families' ranges."""

from __future__ import annotations

import math

import pytest

from ltlfleet.eval import FAMILIES, generate
from ltlfleet.eval.generators import feasibility_problem
from ltlfleet.world import Workspace


def _all_covered(ws: Workspace) -> bool:
    """Every point of a fine lattice over the bounds lies in some region."""
    b = ws.bounds
    from ltlfleet.geometry import Point

    steps = 40
    for i in range(steps):
        for j in range(steps):
            x = b.xmin_m + (i + 0.5) * (b.xmax_m - b.xmin_m) / steps
            y = b.ymin_m + (j + 0.5) * (b.ymax_m - b.ymin_m) / steps
            if ws.region_index_at(Point(x, y)) is None:
                return False
    return True


@pytest.mark.parametrize("family", FAMILIES)
def test_generated_scenarios_are_feasible_and_reproducible(family: str) -> None:
    for seed in range(4):
        g = generate(family, seed)
        assert feasibility_problem(g.scenario) is None
        assert generate(family, seed).data == g.data  # seeded: the same draw again
        assert 2 <= len(g.scenario.robots) <= 6
        for p in g.scenario.people:
            assert 0.2 <= p.motion.speed_mps <= 0.6
        spec = g.scenario.workspace
        if spec.grid is not None:
            assert 3 <= spec.grid.rows <= 12 and 4 <= spec.grid.cols <= 12
        else:
            assert _all_covered(g.scenario.workspace_model())
    assert generate(family, 1).data != generate(family, 2).data


def test_family_specific_ranges() -> None:
    grids = [generate("grid", s).scenario for s in range(12)]
    assert all(len(sc.people) <= 3 for sc in grids)
    assert any(sc.workspace.obstacles for sc in grids)  # a few blocked cells
    assert {sc.connectivity for sc in grids} == {4, 8}
    assert all(len(generate("crowd", s).scenario.people) >= 4 for s in range(4))
    hil = generate("hil", 0).scenario
    assert hil.human_inputs and hil.human_inputs[0].source == "adversarial"
    rooms = generate("rooms", 0).scenario
    assert rooms.workspace.grid is None and rooms.workspace.regions


def test_at_least_30_percent_of_corridor_episodes_force_a_swap() -> None:
    n = 30
    swaps = 0
    for seed in range(n):
        g = generate("corridor", seed)
        if not g.meta["swap"]:
            continue
        swaps += 1
        sc = g.scenario
        ws = sc.workspace_model()
        cols = sc.workspace.grid.cols if sc.workspace.grid else 0
        # robots 0 and 1 start in opposite rooms and must reach a cell of the other room
        x0, x1 = sc.robots[0].start.x_m, sc.robots[1].start.x_m
        assert x0 < 2 and x1 > cols - 2
        goal0 = sc.robots[0].task.split()[1]
        assert ws.regions[ws.names.index(goal0)].centre.x_m > cols - 2
    assert swaps / n >= 0.3
    assert math.isfinite(swaps)
