"""Comm-free rules tick by tick: room to pass, a keeper that gives way when the other
robot cannot, held discs that sensing shows are gone, backing to a goal behind."""

from __future__ import annotations

import math
from functools import cache

from ltlfleet.control.nominal import start_progress
from ltlfleet.coordination.standoff import cut_regions
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.setup import Prepared, prepare
from ltlfleet.runtime.strategies import AgentContext, Observation, SensedDisc
from ltlfleet.runtime.strategies.comm_free_problem import track_discs
from ltlfleet.runtime.strategies.comm_free_standoff import (
    KEEP_LIMIT,
    STALL_S,
    Standoff,
    Verdict,
    resolve,
)

# Two rooms joined by a one-cell corridor R10-R12 (the rows above and below it blocked).
CORRIDOR = """
name: standoff-unit
workspace:
  grid: {rows: 3, cols: 7, cell_m: 1.0}
  obstacles: [R3, R4, R5, R17, R18, R19]
robots:
  - name: a
    start: {x_m: 3.5, y_m: 1.5, theta_rad: 0.0}
    task: "[]<> R14 && []<> R8"
  - name: b
    start: {x_m: 4.3, y_m: 1.5, theta_rad: 3.14159}
    task: "[]<> R8 && []<> R14"
strategy: comm-free
seed: 0
"""

OPEN = CORRIDOR.replace("  obstacles: [R3, R4, R5, R17, R18, R19]\n", "")


@cache  # building a robot's MPC solvers is the slow part
def _prepared(text: str) -> Prepared:
    return prepare(parse_scenario_text(text))


def _obs(prep: Prepared, i: int, t: float, other: SensedDisc) -> Observation:
    ctx = prep.contexts[i]
    start = prep.scenario.robots[i].start
    pose = Pose(start.x_m, start.y_m, start.theta_rad)
    region = ctx.workspace.region_index_at(pose.point)
    assert region is not None
    return Observation(t, pose, Command(), region, ctx.task.initial_buchi(region),
                       start_progress(prep.plans[i], region), (other,), ())


def _disc(prep: Prepared, j: int) -> SensedDisc:
    s = prep.scenario.robots[j].start
    return SensedDisc("robot", prep.scenario.robots[j].name, Point(s.x_m, s.y_m), 0.0, 0.0,
                      prep.scenario.robots[j].footprint_radius_m)


def _judge(prep: Prepared, i: int, times: list[float]) -> list[Verdict]:
    """``resolve`` for robot i at each time, stalled since STALL_S before the first."""
    ctx: AgentContext = prep.contexts[i]
    cuts = cut_regions(ctx.ts)
    s = Standoff(target=0, best_m=1.0, since_s=times[0] - STALL_S)
    out = []
    for t in times:
        v = resolve(ctx, _obs(prep, i, t, _disc(prep, 1 - i)), s, cuts)
        out.append(v)
        s = v.standoff
    return out


def _gave_way(v: Verdict) -> bool:
    return bool(v.events) or v.plan is not None or v.standoff.retreating


def test_the_robot_that_keeps_its_way_gives_way_after_keep_limit_judgements() -> None:
    # In the corridor exactly one of the two gives way at once; the other keeps its way
    # for KEEP_LIMIT - 1 judgements, and then (the other has not made way: it has no
    # refuge its task allows, say) gives way itself instead of waiting for the clock.
    prep = _prepared(CORRIDOR)
    times = [STALL_S * (k + 1) for k in range(KEEP_LIMIT)]
    first = [_judge(prep, i, times[:1])[0] for i in (0, 1)]
    assert sorted(_gave_way(v) for v in first) == [False, True]
    keeper = [_gave_way(v) for v in first].index(False)
    verdicts = _judge(prep, keeper, times)
    assert [_gave_way(v) for v in verdicts] == [False] * (KEEP_LIMIT - 1) + [True]
    assert f"kept its way {KEEP_LIMIT} times" in verdicts[-1].events[0].detail
    # a pause longer than 2 STALL_S between judgements starts the count again
    late = _judge(prep, keeper, [times[0], times[0] + 3 * STALL_S, times[0] + 4 * STALL_S])
    assert not any(_gave_way(v) for v in late[:2])


def test_where_there_is_room_to_pass_the_first_judgement_leaves_it_to_the_passing_rule() -> None:
    prep = _prepared(OPEN)
    for i in (0, 1):
        first, second = _judge(prep, i, [STALL_S, 2 * STALL_S])
        assert not _gave_way(first)
        assert second.standoff.kept == 1 or _gave_way(second)  # judged by the rule now
    corridor = _prepared(CORRIDOR)
    assert any(_gave_way(_judge(corridor, i, [STALL_S])[0]) for i in (0, 1))


def test_a_held_disc_that_would_be_sensed_where_it_is_held_is_dropped() -> None:
    other = SensedDisc("robot", "r", Point(1.0, 0.0), 0.0, 0.0, 0.2)

    class Obs:  # the fields track_discs reads
        def __init__(self, t: float, x_m: float) -> None:
            self.time_s, self.people, self.robots = t, (), ()
            self.pose = Pose(x_m, 0.0, 0.0)

    seen = ((other, 0.0),)
    kw = {"passing": frozenset({"r"}), "pass_hold_s": 6.0, "sensing_radius_m": 0.8}
    assert track_discs(seen, Obs(1.0, 0.0), 1.5, **kw) == seen  # type: ignore[arg-type]
    # the robot drove on towards where the other one was lost: nothing is sensed there
    assert track_discs(seen, Obs(1.0, 0.5), 1.5, **kw) == ()  # type: ignore[arg-type]
    # without the sensing radius (as before) the ghost stayed for pass_hold_s
    assert track_discs(seen, Obs(1.0, 0.5), 1.5, passing=frozenset({"r"}),  # type: ignore[arg-type]
                       pass_hold_s=6.0) == seen


def test_a_goal_behind_is_driven_to_backwards_not_turned_to_on_the_spot() -> None:
    from ltlfleet.runtime.strategies.comm_free import REVERSE_RAD, drive_to

    ctx = _prepared(CORRIDOR).contexts[0]
    here = Pose(1.0, 1.0, 0.0)
    ahead = drive_to(here, Point(2.0, 1.0), ctx)
    behind = drive_to(here, Point(0.0, 1.0), ctx)
    assert ahead.v_mps > 0.3 and behind.v_mps < -0.3  # no half turn first (9 s at w_max)
    assert abs(behind.w_radps) < 1e-9
    assert drive_to(here, Point(0.0, 1.0), ctx, reverse=False).v_mps == 0.0  # turn first
    side = drive_to(here, Point(1.0, 2.0), ctx)  # 90 degrees: turn first, as before
    assert side.v_mps == 0.0 and side.w_radps > 0.0
    # just past REVERSE_RAD off the heading: backwards, turning the back towards it
    a = REVERSE_RAD + 0.2
    off = drive_to(here, Point(1.0 + math.cos(a), 1.0 + math.sin(a)), ctx)
    assert off.v_mps <= 0.0 and off.w_radps < 0.0


def test_a_robot_standing_still_holds_a_lost_robot_only_for_hold_s() -> None:
    from dataclasses import replace

    from ltlfleet.runtime.strategies.comm_free import CommFreeMemory

    prep = _prepared(CORRIDOR)
    ctx, strategy = prep.contexts[0], prep.strategies[0]
    ghost = SensedDisc("robot", "b", Point(4.7, 1.5), 0.0, 0.0, 0.2)  # 1.2 m: not sensed
    t = 10.0
    memory = CommFreeMemory(active=True, tracked=((ghost, t - 3.0),), passing=frozenset({"b"}))
    base = replace(_obs(prep, 0, t, ghost), robots=())
    moving = strategy.decide(ctx, replace(base, last_command=Command(0.3, 0.0)), memory)
    assert [d.name for d, _ in moving.memory.tracked] == ["b"]  # a pass under way
    still = strategy.decide(ctx, replace(base, last_command=Command(0.0, 0.0)), memory)
    assert still.memory.tracked == ()  # standing still behind a robot it cannot see


def test_the_strategy_reverses_only_back_to_the_target_the_mpc_drove_to() -> None:
    # Reversing at any waypoint made a robot shuttle across the edge between two goals
    # every tick (exp3: 671 "cycles" in 200 s); after an MPC encounter it saves the turn.
    import math
    from dataclasses import replace

    from ltlfleet.runtime.strategies.comm_free import CommFreeMemory

    prep = _prepared(CORRIDOR)
    ctx, strategy = prep.contexts[0], prep.strategies[0]
    obs = replace(_obs(prep, 0, 10.0, _disc(prep, 1)), robots=())
    goal = ctx.centres[obs.progress.target]
    away = math.atan2(goal.y_m - obs.pose.y_m, goal.x_m - obs.pose.x_m) + math.pi
    obs = replace(obs, pose=Pose(obs.pose.x_m - 0.3, obs.pose.y_m, away))
    after_mpc = CommFreeMemory(backing_to=obs.progress.target)
    assert strategy.decide(ctx, obs, after_mpc).command.v_mps < -0.1
    assert strategy.decide(ctx, obs, CommFreeMemory()).command.v_mps == 0.0
    other = CommFreeMemory(backing_to=obs.progress.target + 1)
    assert strategy.decide(ctx, obs, other).command.v_mps == 0.0
