"""The local-comm strategy end to end: corridor swap, four-robot junction, the paper's exp1.

Scenarios run in-process with the simulator. Progress is checked on the visit word (the
regions each robot entered, in order): a robot whose task is ``GF A & GF B`` makes
progress when it enters A and B alternately.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import ltlfleet.runtime.strategies.local_comm as lc
from ltlfleet.control.tree.sampling import LocalTreeResult, TreeContext, retrack
from ltlfleet.coordination import LocalTrajectory
from ltlfleet.geometry import Point, Pose
from ltlfleet.io.scenario import load_scenario, parse_scenario_text
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.transport import codec
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.world.scenario import Scenario, scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]


def _corridor(duration_s: float) -> Scenario:
    """3 x 7 cells; the middle row's cells R10-R12 form a one-cell corridor."""
    return scenario_from_dict({
        "workspace": {"grid": {"rows": 3, "cols": 7, "cell_m": 1.0},
                      "obstacles": ["R3", "R4", "R5", "R17", "R18", "R19"]},
        "robots": [
            {"name": "a", "start": {"x_m": 0.5, "y_m": 1.5, "theta_rad": 0.0},
             "task": "[]<> R14 && []<> R8"},
            {"name": "b", "start": {"x_m": 6.5, "y_m": 1.5, "theta_rad": math.pi},
             "task": "[]<> R8 && []<> R14"},
        ],
        "strategy": "local-comm", "duration_s": duration_s, "dt_s": 0.1, "seed": 0,
    })


def _junction(duration_s: float) -> Scenario:
    """7 x 7 cells: an open 3 x 3 centre with four one-cell-wide arms; robots swap ends."""
    n = 7
    free = {r * n + c + 1 for r in range(n) for c in range(n)
            if (2 <= r <= 4 and 2 <= c <= 4) or r == 3 or c == 3}
    obst = [f"R{k}" for k in range(1, n * n + 1) if k not in free]
    w, e, s, nn = "R22", "R28", "R4", "R46"
    robots = [
        ("w", 0.5, 3.5, 0.0, e, w), ("e", 6.5, 3.5, math.pi, w, e),
        ("s", 3.5, 0.5, math.pi / 2, nn, s), ("n", 3.5, 6.5, -math.pi / 2, s, nn),
    ]
    return scenario_from_dict({
        "workspace": {"grid": {"rows": n, "cols": n, "cell_m": 1.0}, "obstacles": obst},
        "robots": [
            {"name": name, "start": {"x_m": x, "y_m": y, "theta_rad": th},
             "task": f"[]<> {g1} && []<> {g2}"}
            for name, x, y, th, g1, g2 in robots
        ],
        "strategy": "local-comm", "duration_s": duration_s, "dt_s": 0.1, "seed": 0,
    })


def _alternations(word: Sequence[int], a: int, b: int) -> int:
    """How many times the robot switched between entering ``a`` and entering ``b``."""
    last, switches = None, 0
    for r in word:
        if r in (a, b) and r != last:
            if last is not None:
                switches += 1
            last = r
    return switches


def _footprint_gap(res: RunResult) -> float:
    xy = res.trace.robots[:, :, :2]
    best = math.inf
    n = xy.shape[1]
    for i in range(n):
        for j in range(i + 1, n):
            d = np.hypot(*(xy[:, i] - xy[:, j]).T).min()
            ri, rj = res.model.robots[i], res.model.robots[j]
            best = min(best, float(d) - ri.footprint_radius_m - rj.footprint_radius_m)
    return best


@pytest.fixture
def trees(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[tuple[Pose, Any, TreeContext, Any]]]:
    """Record every Algorithm-1 call the strategy makes."""
    seen: list[tuple[Pose, Any, TreeContext, Any]] = []
    real = lc.grow_local_tree  # type: ignore[attr-defined]  # the name the strategy calls

    def spy(start: Pose, buchi: frozenset[int], ctx: TreeContext,
            rng: np.random.Generator) -> LocalTreeResult:
        res = real(start, buchi, ctx, rng)
        seen.append((start, buchi, ctx, res))
        return res

    monkeypatch.setattr(lc, "grow_local_tree", spy)
    yield seen


def _check_trees(seen: list[tuple[Pose, Any, TreeContext, LocalTreeResult]]) -> None:
    for _start, buchi, ctx, res in seen:
        for i, node in enumerate(res.nodes):
            assert ctx.task.potential(node.region, node.buchi) < math.inf
            chain = [i]
            while res.nodes[chain[-1]].parent >= 0:
                chain.append(res.nodes[chain[-1]].parent)
            regions = [res.nodes[0].region]
            for k in reversed(chain[:-1]):
                regions.extend(res.nodes[k].entered)
            assert retrack(ctx.task, buchi, regions) == node.buchi
        if res.leaf is not None:
            assert res.nodes[res.leaf].region not in ctx.conflict_regions


def test_corridor_swap(trees: list[tuple[Pose, Any, TreeContext, LocalTreeResult]]) -> None:
    res = run_scenario(_corridor(150.0))
    assert res.collisions == 0
    assert _footprint_gap(res) > 0.0
    kinds = Counter(e.kind for e in res.events)
    assert kinds["conflict"] >= 1 and kinds["replan"] >= 1
    ws = res.model.workspace
    r8, r14 = ws.index_of("R8"), ws.index_of("R14")
    for s in res.stats:
        # both robots get through the corridor and back: task progress despite the conflict
        assert _alternations(s.visit_word, r8, r14) >= 2, s
    assert trees, "Algorithm 1 never ran"
    _check_trees(trees)


@pytest.mark.parametrize("seed", range(10))
def test_short_corridor_never_touches_a_wall(seed: int) -> None:
    """40 s of the corridor under ten run seeds: the trees' arcs keep the footprint off
    the walls (seed 0 used to clip the corridor's corner by 7 mm while backing out of
    it on a curved edge whose chord, not arc, had been checked)."""
    res = run_scenario(_corridor(40.0), seed=seed)
    assert res.collisions == 0
    fp = res.model.robots[0].footprint_radius_m
    for s in res.stats:
        assert s.min_dist_obstacle_m >= fp, s


def test_four_robots_at_a_junction(
    trees: list[tuple[Pose, Any, TreeContext, LocalTreeResult]],
) -> None:
    res = run_scenario(_junction(120.0))
    assert res.collisions == 0
    assert _footprint_gap(res) > 0.0
    kinds = Counter(e.kind for e in res.events)
    assert kinds["conflict"] >= 2
    ws = res.model.workspace
    goals = {"w": ("R22", "R28"), "e": ("R28", "R22"), "s": ("R4", "R46"), "n": ("R46", "R4")}
    for s in res.stats:
        home, far = (ws.index_of(g) for g in goals[s.name][::-1])
        assert _alternations(s.visit_word, home, far) >= 1, s  # reached the far end
    _check_trees(trees)


def test_exp1_local_comm_140s() -> None:
    sc = load_scenario(ROOT / "examples" / "paper" / "exp1_local_comm.yaml")
    res = run_scenario(sc, strategy="local-comm")
    assert res.collisions == 0
    for s in res.stats:
        assert s.suffix_cycles >= 1 and s.satisfied, s
        assert s.max_abs_v <= 0.35 + 1e-9 and s.max_abs_w <= 0.35 + 1e-9
    kinds = Counter(e.kind for e in res.events)
    assert kinds["conflict"] >= 1 and kinds["replan"] >= 1


def test_broadcast_is_a_clipped_local_trajectory_and_runs_are_reproducible() -> None:
    bus = InProcessBus()
    sub = bus.subscribe("fleet/robot/*/local_traj")
    sc = _corridor(8.0)
    first = run_scenario(sc, bus=bus)
    msgs = [codec.decode(s.payload) for s in sub.drain()]
    assert msgs and all(isinstance(m, LocalTrajectory) for m in msgs)
    for m in msgs:
        assert isinstance(m, LocalTrajectory)
        x0, y0 = m.points[0]
        inside = [math.hypot(x - x0, y - y0) <= 0.8 for x, y in m.points]
        assert all(inside[:-1])  # the path runs to the first point outside B(p, R)
        assert m.regions[0] == sc.workspace_model().regions[
            sc.workspace_model().region_index_at(Pose(x0, y0).point) or 0].name
    second = run_scenario(sc)
    assert first.events == second.events
    assert np.array_equal(first.trace.robots, second.trace.robots)


def test_no_leaf_means_hold_and_retry_never_a_crash() -> None:
    sc = _corridor(40.0)
    starved = scenario_from_dict({**sc.model_dump(), "local_comm": {"max_samples": 1}})
    res = run_scenario(starved)
    holds = [e for e in res.events if e.kind == "hold" and "no leaf" in e.detail]
    assert holds, "a one-sample tree should fail at least once"
    assert len({e.time_s for e in holds}) >= 2  # retried, not given up
    assert res.collisions == 0
    # the report counts each of them as a tree failure (docs/report.md)
    from ltlfleet.io.report import build_report

    rep = build_report(res, starved)
    assert rep["totals"]["tree_failures"] == len(holds) >= 2
    assert sum(r["tree_failures"] for r in rep["robots"]) == len(holds)
    assert rep["totals"]["solver_failures"] == 0  # local-comm runs no MPC


def test_upcoming_regions_follow_prefix_then_cycle() -> None:
    from ltlfleet.control.nominal import start_progress
    from ltlfleet.coordination.motion import upcoming_regions
    from ltlfleet.planning import Plan

    plan = Plan(prefix=(0, 1, 2), suffix=(2, 3, 4), prefix_buchi=(0, 0, 1),
                suffix_buchi=(1, 0, 0), prefix_cost=2.0, suffix_cost=3.0)
    progress = start_progress(plan, 0)
    assert upcoming_regions(progress, 6) == [1, 2, 3, 4, 2, 3]


def test_the_run_seed_drives_the_sampling_trees() -> None:
    """Same seed, same run; another seed (``--seed``), other trees and so another path."""
    from ltlfleet.io.scenario import load_scenario
    from ltlfleet.runtime.setup import run_scenario

    root = Path(__file__).resolve().parents[2]
    sc = load_scenario(root / "examples" / "paper" / "exp1_local_comm.yaml")
    first = run_scenario(sc, duration_s=25, seed=1, strategy="local-comm")
    again = run_scenario(sc, duration_s=25, seed=1, strategy="local-comm")
    other = run_scenario(sc, duration_s=25, seed=2, strategy="local-comm")
    assert any(e.kind == "replan" for e in first.events)  # a tree was grown
    assert np.array_equal(first.trace.robots, again.trace.robots)
    assert not np.array_equal(first.trace.robots, other.trace.robots)


def test_local_comm_yields_to_a_person_in_its_way_and_keeps_patrolling() -> None:
    """A walker coming down the corridor towards the robot is a conflict (people outrank
    robots, coordination.people): the robot runs Algorithm 1 around the walker's regions
    and replans instead of standing in its way. Nominal hits the walker here."""
    from runtime.test_comm_free import CORRIDOR

    res = run_scenario(parse_scenario_text(CORRIDOR), strategy="local-comm")
    yields = [e for e in res.events if e.kind == "conflict" and "walker" in e.detail]
    assert yields and yields[0].detail.startswith("yield to walker")
    (st,) = res.stats
    assert res.collisions == 0
    assert st.min_dist_human_m > 0.2 + 0.25
    assert st.suffix_cycles >= 1


LONG_TRIP = """
name: long-trip
workspace:
  grid: {rows: 3, cols: 7, cell_m: 1.0}
  obstacles: [R3, R4, R5, R17, R18, R19]
robots:
- name: robot0
  start: {x_m: 1.5, y_m: 0.5, theta_rad: 2.26}
  task: '[]<> R7 && []<> R8'
- name: robot1
  start: {x_m: 5.5, y_m: 0.5, theta_rad: -2.68}
  task: '[]<> R9 && []<> R13'
- name: robot2
  start: {x_m: 1.5, y_m: 2.5, theta_rad: 2.006}
  task: '[]<> R8 && []<> R15'
connectivity: 4
strategy: local-comm
seed: 2
duration_s: 180.0
"""


def test_a_long_trip_is_not_starved_by_short_cycles() -> None:
    """Eval scenario corridor-0002: robot0 must cross a 3-cell corridor (R10-R12) that
    robot1's 4 m cycle runs through, to a goal next to robot2's 1 m cycle. Its remaining
    plan cost is always the largest, so it loses every conflict unless its age (time
    since its last accepting visit) outweighs that; when only the time spent yielding
    aged a robot, it completed no cycle in 180 s (docs/coordination.md, step 3)."""
    res = run_scenario(parse_scenario_text(LONG_TRIP))
    assert res.collisions == 0 and all(st.trap_entries == 0 for st in res.stats)
    assert all(st.suffix_cycles >= 1 for st in res.stats), [st.suffix_cycles for st in res.stats]


def test_after_yielding_to_a_walker_who_has_gone_the_route_is_not_kept_blocked() -> None:
    """A person moves on, so the regions a robot planned around while yielding to one are
    not kept blocked at the leaf if the person is out of the way of the unblocked plan:
    a plan kept around them sent robots of the crowd family on long detours long after
    the walker had gone. (Robot conflicts keep the paper's blocked replan.)"""
    from ltlfleet.control.nominal import start_progress
    from ltlfleet.planning import optimal_plan
    from ltlfleet.runtime.strategies import Observation

    ctx = _patrol_context("walker-gone")
    ws, task = ctx.workspace, ctx.task
    here = ws.index_of("R1")
    buchi = task.initial_buchi(here)
    o_conf = frozenset({ws.index_of("R2"), ws.index_of("R3")})
    around = optimal_plan(task, here, buchi, gamma=ctx.gamma, blocked=o_conf)
    assert not o_conf & set(around.prefix)
    obs = Observation(5.0, Pose(0.5, 0.5, 0.0), lc._STOP, here, buchi,
                      start_progress(around, here), (), ())
    for people_only, keeps_detour in ((True, False), (False, True)):
        mem = lc.LocalCommMemory(mode="local", branch=(), branch_start_s=0.0, pending=around,
                                 blocked=o_conf, people_only=people_only)
        plan = lc.LocalCommStrategy().decide(ctx, obs, mem).plan
        assert plan is not None
        assert bool(o_conf & set(plan.prefix + plan.suffix)) != keeps_detour


HALL_WALKER = """
name: hall-walker
workspace:
  regions:
  - {name: room0, polygon: [[0.0, 0.0], [2.583, 0.0], [2.898, 2.92], [0.0, 2.92]]}
  - {name: room1, polygon: [[2.783, 0.0], [5.094, 0.0], [4.974, 2.92], [3.098, 2.92]]}
  - {name: room2, polygon: [[5.294, 0.0], [8.104, 0.0], [8.104, 2.92], [5.174, 2.92]]}
  - {name: wall0, polygon: [[2.583, 0.0], [2.783, 0.0], [3.098, 2.92], [2.898, 2.92]]}
  - {name: wall1, polygon: [[5.094, 0.0], [5.294, 0.0], [5.174, 2.92], [4.974, 2.92]]}
  - {name: hall0, box: [0.0, 2.92, 3.098, 4.366]}
  - {name: hall1, box: [3.098, 2.92, 5.174, 4.366]}
  - {name: hall2, box: [5.174, 2.92, 8.104, 4.366]}
  obstacles: [wall0, wall1]
robots:
- name: robot0
  start: {x_m: 3.987, y_m: 1.46, theta_rad: -2.575}
  task: '[]<> hall2 && []<> room2'
people:
- name: person0
  radius_m: 0.25
  motion:
    kind: goal-seeking
    start: [4.136, 3.643]
    goals: [[1.549, 3.643], [4.136, 3.643], [6.639, 3.643]]
    speed_mps: 0.576
strategy: local-comm
seed: 1
duration_s: 60.0
"""


def test_a_walker_pacing_the_hall_is_let_pass_not_backed_away_from() -> None:
    """Eval scenario rooms-0001 (robot0 alone): a walker paces the hall the robot must
    cross at 0.58 m/s, passing every 9 s. When a yield to a person meant leaving the
    sensing disc and the conflict regions, the robot backed into its room at every pass
    and completed no cycle in 180 s; giving way -- stepping out of the walker's
    predicted path and letting them pass -- it completes its first in 35 s."""
    res = run_scenario(parse_scenario_text(HALL_WALKER))
    (st,) = res.stats
    assert res.collisions == 0 and st.trap_entries == 0
    assert any(e.kind == "hold" and "letting them pass" in e.detail for e in res.events)
    assert st.suffix_cycles >= 1


def test_letting_walkers_pass_waits_at_least_a_second_and_goes_round_them_after_8_s() -> None:
    """A robot waiting for walkers to pass (mode ``hold``, ``waiting``, ``people_only``):
    with nobody in its way it still waits out the first second (no flapping on the
    meeting threshold), then takes its unblocked plan; with a walker coming along its
    route it keeps waiting, and after 8 s it takes the plan round the walker's regions."""
    from ltlfleet.control.nominal import start_progress
    from ltlfleet.planning import optimal_plan
    from ltlfleet.runtime.strategies import Observation
    from ltlfleet.sim.sensing import SensedDisc

    ctx = _patrol_context("let-pass")
    ws, task = ctx.workspace, ctx.task
    here = ws.index_of("R1")
    buchi = task.initial_buchi(here)
    free = optimal_plan(task, here, buchi, gamma=ctx.gamma)
    assert ws.index_of("R2") in free.prefix  # the way on is along the bottom row
    walker = SensedDisc("person", "walker", Point(2.5, 0.5), -0.3, 0.0, 0.25)
    waiting = lc.LocalCommMemory(mode="hold", waiting=True, people_only=True, hold_until_s=0.0)

    def decide(t: float, people: tuple[SensedDisc, ...]) -> Any:
        obs = Observation(t, Pose(0.5, 0.5, 0.0), lc._STOP, here, buchi,
                          start_progress(free, here), (), people)
        return lc.LocalCommStrategy().decide(ctx, obs, waiting)

    early, late = decide(0.5, ()), decide(1.5, ())
    assert early.memory.mode == "hold" and early.plan is None
    assert late.memory.mode == "plan" and late.plan is not None
    kept, round_ = decide(3.0, (walker,)), decide(9.0, (walker,))
    assert kept.memory.mode == "hold" and kept.plan is None
    assert round_.memory.mode == "plan" and round_.plan is not None
    assert ws.index_of("R2") not in round_.plan.prefix


def _patrol_context(name: str) -> Any:
    """The agent context of one robot patrolling R1 and R5 of a 3x5 grid from R1."""
    from ltlfleet.runtime.setup import prepare

    sc = scenario_from_dict({
        "name": name, "workspace": {"grid": {"rows": 3, "cols": 5, "cell_m": 1.0}},
        "robots": [{"name": "r", "start": {"x_m": 0.5, "y_m": 0.5, "theta_rad": 0.0},
                    "task": "[]<> R1 && []<> R5"}],
        "strategy": "local-comm", "duration_s": 10, "dt_s": 0.1, "seed": 0,
    })
    return prepare(sc).contexts[0]
