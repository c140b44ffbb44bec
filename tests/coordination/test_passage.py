"""Passage depth (coordination.passage) and the priority term it gives local-comm.

docs/coordination.md: a robot deeper inside a one-way passage outranks a shallower one,
so in a corridor swap the robot with the shorter way out yields; the key stays a strict
total order (the no-deadlock argument's step 1).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlfleet.coordination import LocalTrajectory, order, outranks
from ltlfleet.coordination.passage import passage_depth
from ltlfleet.coordination.standoff import cut_regions
from ltlfleet.world import transition_system
from ltlfleet.world.grid import grid_workspace


def _corridor_ts(connectivity: int = 8):  # type: ignore[no-untyped-def]
    """3 x 7 cells, R3-R5 and R17-R19 blocked: the middle row R8-R14 joins two rooms."""
    ws = grid_workspace(3, 7, 1.0, obstacle_cells=("R3", "R4", "R5", "R17", "R18", "R19"))
    return transition_system(ws, connectivity=connectivity)  # type: ignore[arg-type]


def test_depth_counts_moves_out_of_a_one_cell_corridor() -> None:
    for conn in (4, 8):
        depth = passage_depth(_corridor_ts(conn))
        assert [depth[f"R{k}"] for k in range(9, 14)] == [1, 2, 3, 2, 1]
        assert all(depth[r] == 0 for r in ("R1", "R2", "R8", "R14", "R16", "R20", "R21"))


def test_open_grid_has_no_passages() -> None:
    depth = passage_depth(transition_system(grid_workspace(5, 6, 1.0), connectivity=4))
    assert set(depth.values()) == {0}


@pytest.mark.parametrize("seed", range(20))
def test_depth_is_the_distance_to_the_nearest_non_cut_region(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rows, cols = int(rng.integers(3, 9)), int(rng.integers(3, 9))
    n = rows * cols
    blocked = {f"R{k + 1}" for k in rng.choice(n, size=int(rng.integers(0, n // 3)),
                                               replace=False)}
    ws = grid_workspace(rows, cols, 1.0, obstacle_cells=tuple(sorted(blocked)))
    ts = transition_system(ws, connectivity=int(rng.choice([4, 8])))  # type: ignore[arg-type]
    cuts = cut_regions(ts)
    depth = passage_depth(ts)
    for i in range(ts.num_regions):
        if not ts.is_free(i):
            assert ts.names[i] not in depth
            continue
        d = depth[ts.names[i]]
        nbr = [depth[ts.names[int(j)]] for j in ts.neighbours(i) if ts.is_free(int(j))]
        if i not in cuts:
            assert d == 0
        elif any(depth[ts.names[k]] == 0 and k not in cuts for k in range(ts.num_regions)
                 if ts.is_free(k)):
            assert d >= 1 and d == 1 + min(nbr)  # BFS distance, one move at a time


def _m(robot: str, region: str, pot: float, waited: float = 0.0) -> LocalTrajectory:
    return LocalTrajectory(robot, 0.0, 0, ((0.0, 0.0),), (region,), pot, "plan", (), waited)


def test_deeper_in_a_passage_outranks_a_shorter_remaining_plan() -> None:
    """Eval corridor-0000 (seed 7): robot1, two cells into the corridor, was ranked below
    robot0 standing at its mouth (smaller D) and backed out the whole corridor; both
    robots completed no cycle in 180 s."""
    depth = passage_depth(_corridor_ts())
    inside = _m("b", "R10", pot=9.0)
    mouth = _m("a", "R9", pot=2.0)
    assert outranks(mouth, inside)  # without the depth term: the smaller D wins
    assert outranks(inside, mouth, depth) and not outranks(mouth, inside, depth)
    assert order([mouth, inside], depth) == ("b", "a")
    lost = _m("c", "R11", pot=math.inf)  # a lost task ranks last, deep or not
    # a robot that has gone STARVING_S without an accepting visit outranks every depth
    # (eval corridor-0002: a cycle that never leaves the corridor starved a robot outside)
    from ltlfleet.coordination.priority import STARVING_S
    starving = _m("e", "R8", pot=9.0, waited=STARVING_S)
    assert outranks(starving, inside, depth) and outranks(starving, _m("f", "R11", 0.0), depth)
    assert outranks(mouth, lost, depth) and outranks(_m("d", "R1", 50.0), lost, depth)


@given(st.lists(st.tuples(st.floats(0, 100) | st.just(math.inf), st.integers(0, 9),
                          st.sampled_from(["R1", "R9", "R10", "R11", "R12"])),
                min_size=2, max_size=8, unique_by=lambda x: x[1]))
def test_priority_with_depth_is_a_strict_total_order(items: list[tuple[float, int, str]]) -> None:
    depth = {"R1": 0, "R9": 1, "R10": 2, "R11": 3, "R12": 2}
    msgs = [_m(f"r{k}", reg, p) for p, k, reg in items]
    for x in msgs:
        assert not outranks(x, x, depth)
        for y in msgs:
            if x is not y:
                assert outranks(x, y, depth) != outranks(y, x, depth)
                for z in msgs:
                    if outranks(x, y, depth) and outranks(y, z, depth):
                        assert outranks(x, z, depth)


def test_region_facts_are_kept_per_transition_system() -> None:
    """Cuts and depth are computed once per transition system, and a changed map (a new
    transition system, as a run builds when a region is blocked) gets its own."""
    open_ts = transition_system(grid_workspace(3, 7, 1.0), connectivity=4)
    assert cut_regions(open_ts) is cut_regions(open_ts) == frozenset()
    assert passage_depth(open_ts) is passage_depth(open_ts)
    walled = _corridor_ts(4)
    assert passage_depth(walled)["R11"] == 3 and set(passage_depth(open_ts).values()) == {0}
    assert dataclasses.replace(open_ts, blocked=walled.blocked).blocked == walled.blocked
    assert cut_regions(dataclasses.replace(open_ts, blocked=walled.blocked)) == cut_regions(walled)


def test_among_starving_robots_the_deeper_one_still_ranks_first() -> None:
    """Eval corridor-0020 (seed 17): robot0 at a corridor's mouth, one move from its goal,
    and robot1 in the room had both gone STARVING_S without an accepting visit; with
    depth dropped for starving robots the aged D sent robot0 back through the whole
    5-cell corridor, and neither robot completed a cycle in 180 s. Starving lifts a
    robot above every depth; among starving robots depth comes first again, then the
    aged D (so the order stays a strict total order: the law above, with ages)."""
    from ltlfleet.coordination.priority import STARVING_S

    depth = passage_depth(_corridor_ts())
    mouth = _m("z", "R9", pot=9.0, waited=STARVING_S + 1.0)
    inside = _m("y", "R10", pot=30.0, waited=STARVING_S)
    room = _m("a", "R1", pot=1.0, waited=STARVING_S + 20.0)
    assert order([room, mouth, inside], depth) == ("y", "z", "a")
    assert outranks(room, _m("b", "R11", pot=0.0), depth)  # above every depth
    assert outranks(_m("b", "R1", 1.0, STARVING_S), _m("a", "R1", 5.0, STARVING_S), depth)


@given(st.lists(st.tuples(st.floats(0, 100) | st.just(math.inf), st.integers(0, 9),
                          st.sampled_from(["R1", "R9", "R10", "R11", "R12"]),
                          st.floats(0, 60)),
                min_size=2, max_size=8, unique_by=lambda x: x[1]))
def test_priority_with_ages_is_a_strict_total_order(
        items: list[tuple[float, int, str, float]]) -> None:
    depth = {"R1": 0, "R9": 1, "R10": 2, "R11": 3, "R12": 2}
    msgs = [_m(f"r{k}", reg, p, w) for p, k, reg, w in items]
    for x in msgs:
        assert not outranks(x, x, depth)
        for y in msgs:
            if x is not y:
                assert outranks(x, y, depth) != outranks(y, x, depth)
