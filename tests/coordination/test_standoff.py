"""The message-free standoff rule: cut regions, refuges, who gives way; portals; traps."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ltlfleet.coordination import LocalTrajectory
from ltlfleet.coordination.motion import detour_point, portal_point, trap_stop
from ltlfleet.coordination.people import MeetingRule, meeting_regions, person_conflicts
from ltlfleet.coordination.standoff import (
    TURN_SPAN_MOVES,
    cut_regions,
    gives_way,
    my_side,
    refuge_route,
    room_to_pass,
    route_length,
)
from ltlfleet.coordination.trajectory import path_regions
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Box, MovingDisc, Point, Polygon, Pose
from ltlfleet.world import (
    Region,
    TransitionSystem,
    Workspace,
    grid_workspace,
    polygon_workspace,
    transition_system,
)


def _random_ts(seed: int) -> tuple[Workspace, TransitionSystem]:
    rng = np.random.default_rng(seed)
    rows, cols = int(rng.integers(2, 7)), int(rng.integers(2, 7))
    cells = [f"R{k}" for k in range(1, rows * cols + 1)]
    blocked = [c for c in cells if rng.random() < 0.25]
    ws = grid_workspace(rows, cols, 1.0, obstacle_cells=blocked)
    conn = int(rng.choice([4, 8]))
    return ws, transition_system(ws, connectivity=conn)  # type: ignore[arg-type]


def _components(ts: TransitionSystem, removed: int) -> int:
    free = [i for i in range(ts.num_regions) if ts.is_free(i) and i != removed]
    seen: set[int] = set()
    count = 0
    for s in free:
        if s in seen:
            continue
        count += 1
        stack = [s]
        seen.add(s)
        while stack:
            v = stack.pop()
            for w in (int(j) for j in ts.neighbours(v)):
                if w != removed and ts.is_free(w) and w not in seen:
                    seen.add(w)
                    stack.append(w)
    return count


@pytest.mark.parametrize("seed", range(25))
def test_cut_regions_are_exactly_the_regions_whose_removal_disconnects(seed: int) -> None:
    _, ts = _random_ts(seed)
    base = _components(ts, -1)
    brute = {i for i in range(ts.num_regions) if ts.is_free(i) and _components(ts, i) > base}
    assert cut_regions(ts) == brute


@pytest.mark.parametrize("seed", range(25))
def test_exactly_one_robot_gives_way_and_refuges_are_safe_to_stand_in(seed: int) -> None:
    ws, ts = _random_ts(seed)
    cuts = cut_regions(ts)
    centres = [r.centre for r in ws.regions]
    rng = np.random.default_rng(seed)
    free = [i for i in range(ts.num_regions) if ts.is_free(i)]
    for _ in range(10):
        a, b = (int(x) for x in rng.choice(free, size=2))
        pa = Point(centres[a].x_m + rng.uniform(-0.4, 0.4), centres[a].y_m)
        pb = Point(centres[b].x_m, centres[b].y_m + rng.uniform(-0.4, 0.4))
        one = gives_way(ts, cuts, centres, ("r1", a, pa), ("r2", b, pb))
        two = gives_way(ts, cuts, centres, ("r2", b, pb), ("r1", a, pa))
        assert one != two  # the verdict is shared: exactly one gives way
        later = gives_way(ts, cuts, centres, ("r1", a, pa), ("r2", b, pb), turn=3)
        assert later != gives_way(ts, cuts, centres, ("r2", b, pb), ("r1", a, pa), turn=3)
        ways = [route_length(refuge_route(ts, x, y, cuts, my_side(centres, px, py)))
                for x, y, px, py in ((a, b, pa, pb), (b, a, pb, pa))]
        close = ways[0] == ways[1] or abs(ways[0] - ways[1]) <= TURN_SPAN_MOVES
        # odd turns of the shared clock: the other one gives way, unless its way to a
        # refuge is much longer than this one's (or it has none)
        assert later == (two if close else one)
        route = refuge_route(ts, a, b, cuts, my_side(centres, pa, pb))
        if route:
            assert b not in route
            assert route[-1] not in cuts
            assert route[-1] not in {int(j) for j in ts.neighbours(b)}
            for x, y in itertools.pairwise((a, *route)):
                assert y in {int(j) for j in ts.neighbours(x)}
                assert centres[y].distance_to(pa) < centres[y].distance_to(pb)


def test_one_cell_corridor_refuge_is_beside_the_mouth() -> None:
    # rooms of 2 columns x 3 rows joined by a corridor R3-R5 ... in the middle row
    ws = grid_workspace(3, 7, 1.0, obstacle_cells=["R3", "R4", "R5", "R17", "R18", "R19"])
    ts = transition_system(ws)
    cuts = cut_regions(ts)
    assert {ts.names[c] for c in cuts} == {"R9", "R10", "R11", "R12", "R13"}
    centres = [r.centre for r in ws.regions]
    me, other = ts.index_of("R12"), ts.index_of("R11")
    route = refuge_route(ts, me, other, cuts, my_side(centres, centres[me], centres[other]))
    assert route is not None
    assert [ts.names[r] for r in route][:1] == ["R13"]
    assert ts.names[route[-1]] in {"R6", "R20", "R14"}
    # the robot deeper in the corridor has the longer way back: the other one gives way
    assert gives_way(ts, cuts, centres, ("b", ts.index_of("R13"), centres[ts.index_of("R13")]),
                     ("a", ts.index_of("R11"), centres[ts.index_of("R11")]))


def _rooms() -> Workspace:
    regions = [
        Region("corridor", Box(0, 2, 8, 3), frozenset()),
        Region("bay", Polygon((Point(0, 3), Point(2, 3), Point(2, 5), Point(0, 5))), frozenset()),
        Region("hall", Polygon((Point(2, 3), Point(8, 3), Point(8, 5), Point(2, 5))), frozenset()),
    ]
    return polygon_workspace(regions, obstacle_regions=["hall"])


def test_portal_goes_through_the_shared_edge_not_the_blocked_hall() -> None:
    ws = _rooms()
    corridor, bay = ws.index_of("corridor"), ws.index_of("bay")
    p = portal_point(ws, bay, corridor, 0.25)
    assert p is not None and p.y_m == pytest.approx(2.75) and 0.0 < p.x_m < 2.0
    goal = ws.regions[corridor].centre
    via = detour_point(ws, Point(1.0, 4.0), bay, corridor, goal, footprint_m=0.2,
                       margin_m=0.03)
    assert via == portal_point(ws, bay, corridor, 0.23)  # footprint + margin
    # on a plain grid the centre line is clear: no detour
    grid = grid_workspace(3, 3, 1.0)
    assert detour_point(grid, Point(0.5, 0.5), 0, 1, grid.regions[1].centre,
                        footprint_m=0.2, margin_m=0.03) is None


def test_trap_stop_keeps_the_centre_out_of_trap_regions() -> None:
    ws = grid_workspace(1, 3, 1.0)
    go = Command(0.35, 0.0)
    traps = frozenset({1})
    assert trap_stop(ws, Pose(0.99, 0.5, 0.0), go, traps, dt_s=0.1) == Command(0.0, 0.0)
    assert trap_stop(ws, Pose(0.5, 0.5, 0.0), go, traps, dt_s=0.1) == go
    assert trap_stop(ws, Pose(0.99, 0.5, 3.14159), go, traps, dt_s=0.1) == go  # away


def test_people_in_the_way_are_conflicts_people_walking_away_are_not() -> None:
    ws = grid_workspace(1, 6, 1.0)
    pts = [Point(0.5 + 0.05 * k, 0.5) for k in range(20)]
    names = tuple(ws.regions[r].name for r in path_regions(ws, pts))
    me = LocalTrajectory("rosie0", 0.0, 0, tuple((p.x_m, p.y_m) for p in pts), names, 3.0)
    towards = [("walker", MovingDisc(1.4, 0.5, 0.25, vx_mps=-0.4))]
    away = [("walker", MovingDisc(1.4, 0.5, 0.25, vx_mps=0.4))]
    kw = {"sensing_radius_m": 0.8, "step_m": 0.05, "horizon_s": 4.0}
    (c,) = person_conflicts(ws, me, towards, **kw)  # type: ignore[arg-type]
    assert c.other == "walker" and "R2" in c.regions and c.message.potential_m == -np.inf
    assert person_conflicts(ws, me, away, **kw) == ()  # type: ignore[arg-type]
    # a person standing still right in front of the robot is in its way
    still = [("walker", MovingDisc(0.9, 0.5, 0.25))]
    assert person_conflicts(ws, me, still, near_m=0.6, **kw)  # type: ignore[arg-type]


def test_a_person_is_in_the_way_only_where_the_paths_meet_in_space_and_time() -> None:
    """The local-comm meeting rule (docs/coordination.md, People): a walker who crosses
    the robot's way long after it has passed, or who walks behind a robot driving away,
    shares regions with its trajectory but does not meet it; a walker coming head-on
    does, and only the regions near the meeting count. Shared regions (the rule before)
    made the robot back off from all of them."""
    ws = grid_workspace(1, 6, 1.0)
    pts = [Point(0.5 + 0.05 * k, 0.5) for k in range(40)]  # R1 -> R2 -> R3
    names = tuple(ws.regions[r].name for r in path_regions(ws, pts))
    me = LocalTrajectory("rosie0", 0.0, 0, tuple((p.x_m, p.y_m) for p in pts), names, 3.0)
    rule = MeetingRule(speed_mps=0.35, reach_m=0.55)
    kw = {"step_m": 0.05, "horizon_s": 4.0}
    old = {"sensing_radius_m": 2.5, "step_m": 0.05, "horizon_s": 4.0}
    behind = MovingDisc(-0.8, 0.5, 0.25, vx_mps=0.3)  # follows, slower than the robot
    assert person_conflicts(ws, me, [("w", behind)], **old)  # type: ignore[arg-type]
    assert meeting_regions(ws, me, behind, rule, **kw) == frozenset()  # type: ignore[arg-type]
    tall = grid_workspace(3, 6, 1.0)  # the same cells in the bottom row, room above
    late = MovingDisc(0.6, 2.3, 0.25, vy_mps=-0.4)  # crosses R1 after the robot has left
    assert person_conflicts(tall, me, [("w", late)], **old)  # type: ignore[arg-type]
    assert meeting_regions(tall, me, late, rule, **kw) == frozenset()  # type: ignore[arg-type]
    head_on = MovingDisc(3.5, 0.5, 0.25, vx_mps=-0.5)  # meets it in R2/R3, about 3 s out
    got = meeting_regions(ws, me, head_on, rule, **kw)  # type: ignore[arg-type]
    assert got and got <= {"R2", "R3"} and "R1" not in got
    (c,) = person_conflicts(ws, me, [("w", head_on)], meeting=rule, **old)  # type: ignore[arg-type]
    assert c.regions == got
    standing = MovingDisc(1.2, 0.5, 0.25)  # standing on the way: met at once
    assert meeting_regions(ws, me, standing, rule, **kw)  # type: ignore[arg-type]


def test_room_to_pass_in_halls_and_open_cells_not_in_a_one_cell_corridor() -> None:
    # rooms of 2 columns x 3 rows joined by a one-cell corridor in the middle row
    ws = grid_workspace(3, 7, 1.0, obstacle_cells=["R3", "R4", "R5", "R17", "R18", "R19"])
    kw = {"footprint_m": 0.15, "pass_m": 0.65}
    assert not room_to_pass(ws, Point(3.5, 1.5), Point(4.7, 1.5), **kw)  # in the corridor
    assert not room_to_pass(ws, Point(1.5, 1.5), Point(2.7, 1.5), **kw)  # at its mouth
    assert room_to_pass(ws, Point(0.5, 1.5), Point(1.7, 1.5), **kw)  # in a 3 m room
    assert room_to_pass(ws, Point(0.5, 1.5), Point(1.7, 1.5), footprint_m=0.15,
                        pass_m=2.7) is False  # 2.8 m of centres, 2.9 m asked
    assert room_to_pass(ws, Point(1.7, 1.5), Point(0.5, 1.5), **kw)  # symmetric
    # a 1.55 m hall along the arena's edge above an open room: room, also diagonally
    hall = polygon_workspace([Region("room", Box(0, 0, 6, 2.3), frozenset({"room"})),
                              Region("hall", Box(0, 2.3, 6, 3.85), frozenset({"hall"}))])
    assert room_to_pass(hall, Point(2.0, 3.05), Point(2.9, 3.05), footprint_m=0.2, pass_m=0.75)
    assert room_to_pass(hall, Point(2.0, 3.5), Point(2.8, 2.8), footprint_m=0.2, pass_m=0.75)
