"""The task-aware move filter: diagonals (and polygon routes) a robot can drive for its task."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from ltlfleet.automata import Buchi
from ltlfleet.automata.translate import translate
from ltlfleet.io.scenario import load_scenario
from ltlfleet.logic import parse
from ltlfleet.planning import compile_drivable, drivable_system, optimal_plan
from ltlfleet.planning.drivable import undrivable_moves
from ltlfleet.world import TransitionSystem, grid_workspace, transition_system

ROOT = Path(__file__).resolve().parents[2]


def _grid8(rows: int = 3, cols: int = 3, **kw: object) -> TransitionSystem:
    return transition_system(grid_workspace(rows, cols, 1.0, **kw), connectivity=8)  # type: ignore[arg-type]


def test_the_issue_example_plans_round_the_forbidden_corner() -> None:
    """3x3, ``<> R5 && [] !R2`` from R1: the diagonal R1 -> R5 passes R2's corner."""
    ts = _grid8()
    R = ts.index_of
    assert R("R2") in ts.side_regions(R("R1"), R("R5"))
    task = compile_drivable(ts, translate(parse("<> R5 && [] !R2")))
    assert task.ts.move_cost(R("R1"), R("R5")) == float("inf")
    assert task.ts.move_cost(R("R4"), R("R5")) == 1.0  # orthogonal moves stay
    plan = optimal_plan(task, R("R1"))
    assert [ts.names[r] for r in plan.prefix] == ["R1", "R4", "R5"]
    # without the forbidden atom on a side cell the diagonal is kept
    free = compile_drivable(ts, translate(parse("<> R5 && [] !R3")))
    assert free.ts.move_cost(R("R1"), R("R5")) < 1.5


def test_a_trigger_atom_on_a_side_cell_rules_the_diagonal_out() -> None:
    """``[](a -> X(!a U b))``: clipping a side cell carrying ``a`` re-reads the trigger."""
    ts = _grid8(labels={"a": ["R2", "R5"], "b": ["R9"]})
    R = ts.index_of
    nba = translate(parse("[]<> a && [](a -> X(!a U b))"))
    drop = set(undrivable_moves(ts, nba))
    assert (R("R1"), R("R5")) in drop  # side R2 carries a, the direct move reads a once
    assert (R("R5"), R("R9")) not in drop  # unlabelled sides R6, R8: the obligation waits


def _advance(nba: Buchi, states: frozenset[int], label: frozenset[str]) -> frozenset[int]:
    out: set[int] = set()
    for b in states:
        out |= nba.successors(b, label)
    return frozenset(out)


def _brute_harmless(ts: TransitionSystem, nba: Buchi, i: int, j: int) -> bool:
    """Every way of clipping the side regions keeps every state the direct move reaches."""
    sides = ts.side_regions(i, j)
    if any(k in ts.blocked for k in sides):
        return False
    words = [w for n in range(1, len(sides) + 1) for w in itertools.permutations(sides, n)]
    for b in range(nba.num_states):
        direct = _advance(nba, frozenset({b}), ts.labels[j])
        for w in words:
            got = frozenset({b})
            for k in w:
                got = _advance(nba, got, ts.labels[k])
            if not direct <= _advance(nba, got, ts.labels[j]):
                return False
    return True


TASKS = (
    "[]<> a && []<> b && [] !c",
    "<> (a && <> b) && [] !c",
    "[]<> a && [](a -> X(!a U b))",
    "[]<> (a && X (!a U b))",
)


@pytest.mark.parametrize("seed", range(6))
def test_the_filter_keeps_exactly_the_harmless_moves(seed: int) -> None:
    """Against a brute force over Büchi states and clip orders, on labels (not masks)."""
    rng = np.random.default_rng(seed)
    cells = [f"R{k}" for k in rng.permutation(16) + 1]
    labels = {"a": cells[0:2], "b": cells[2:4], "c": cells[4:5], "d": cells[5:7]}
    ts = transition_system(
        grid_workspace(4, 4, 1.0, labels=labels, obstacle_cells=cells[7:8]), connectivity=8
    )
    nba = translate(parse(TASKS[seed % len(TASKS)]))
    out = drivable_system(ts, nba)
    diagonals = [m for m in ts.sides if ts.move_cost(*m) < float("inf")]
    assert diagonals
    for i, j in diagonals:
        kept = out.move_cost(i, j) < float("inf")
        assert kept == _brute_harmless(ts, nba, i, j), (ts.names[i], ts.names[j])
    for i in range(ts.num_regions):  # moves without side regions are never touched
        for j in ts.neighbours(i):
            if not ts.side_regions(i, int(j)):
                assert out.move_cost(i, int(j)) == ts.move_cost(i, int(j))


def test_four_connected_grids_have_no_side_regions() -> None:
    ts = transition_system(grid_workspace(4, 5, 1.0))
    assert ts.sides == {}
    nba = translate(parse("[]<> R1 && []<> R20 && [] !R7"))
    assert drivable_system(ts, nba) is ts


def test_polygon_moves_cross_the_shared_edge_off_the_blocked_hall() -> None:
    """rooms_polygons.yaml: corridor -> bay goes through the door, not past the hall."""
    sc = load_scenario(ROOT / "examples" / "rooms_polygons.yaml")
    ts = sc.transition_system()
    corridor, bay, hall = (ts.index_of(n) for n in ("corridor", "bay", "hall"))
    vias = ts.via_points(corridor, bay)
    assert len(vias) == 2
    (x1, y1), (x2, y2) = vias
    assert y1 < 3.0 < y2 and 0.0 < x1 < 2.0 and 0.0 < x2 < 2.0  # either side of the door
    assert hall not in ts.side_regions(corridor, bay)
    nba = translate(parse(sc.robots[0].task))
    assert drivable_system(ts, nba).move_cost(corridor, bay) < float("inf")
