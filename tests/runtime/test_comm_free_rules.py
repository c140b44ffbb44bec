"""Comm-free rules tick by tick: room to pass, a keeper that gives way when the other
robot cannot, held discs that sensing shows are gone, backing to a goal behind."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

from ltlfleet.control.nominal import start_progress
from ltlfleet.coordination.standoff import TURN_S, cut_regions, gives_way
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.setup import Prepared, prepare
from ltlfleet.runtime.strategies import AgentContext, Observation, SensedDisc
from ltlfleet.runtime.strategies.comm_free_meeting import BLOCK_S, Meeting, blocked_by
from ltlfleet.runtime.strategies.comm_free_problem import track_discs
from ltlfleet.runtime.strategies.comm_free_standoff import (
    KEEP_LIMIT,
    STALL_S,
    Standoff,
    Verdict,
    meet,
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


def _obs(prep: Prepared, i: int, t: float, other: SensedDisc, pose: Pose | None = None
         ) -> Observation:
    ctx = prep.contexts[i]
    start = prep.scenario.robots[i].start
    pose = pose or Pose(start.x_m, start.y_m, start.theta_rad)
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
    # the count belongs to the meeting: pauses between judgements do not restart it
    # (counted in a row within 2 STALL_S, a robot judging every 7 s never gave way)
    late = _judge(prep, keeper, [times[0], times[0] + 3 * STALL_S, times[0] + 6 * STALL_S])
    assert [_gave_way(v) for v in late] == [False] * (KEEP_LIMIT - 1) + [True]


def test_where_there_is_room_to_pass_the_first_judgement_leaves_it_to_the_passing_rule() -> None:
    prep = _prepared(OPEN)
    for i in (0, 1):
        first, second = _judge(prep, i, [STALL_S, 2 * STALL_S])
        assert not _gave_way(first)
        m = second.standoff.meeting(prep.scenario.robots[1 - i].name)
        assert (m is not None and m.kept == 1) or _gave_way(second)  # judged by the rule now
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
    from ltlfleet.control.nominal import REVERSE_RAD
    from ltlfleet.runtime.strategies.comm_free import drive_to

    ctx = _prepared(CORRIDOR).contexts[0]
    here = Pose(1.0, 1.0, 0.0)
    ahead = drive_to(here, Point(2.0, 1.0), ctx)
    behind = drive_to(here, Point(0.0, 1.0), ctx)
    assert ahead.v_mps > 0.3 and behind.v_mps < -0.3  # no half turn first (9 s at w_max)
    assert abs(behind.w_radps) < 1e-9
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


def test_a_goal_behind_is_driven_to_backwards_whatever_drove_the_robot_last() -> None:
    # Reversing only back to the target the MPC had driven to, the seed-41 corridor
    # misses still turned on the spot for 30-50 s of 180 s (9 s a half turn at w_max).
    from ltlfleet.runtime.strategies.comm_free import CommFreeMemory

    prep = _prepared(CORRIDOR)
    ctx, strategy = prep.contexts[0], prep.strategies[0]
    obs = replace(_obs(prep, 0, 10.0, _disc(prep, 1)), robots=())
    goal = ctx.centres[obs.progress.target]
    away = math.atan2(goal.y_m - obs.pose.y_m, goal.x_m - obs.pose.x_m) + math.pi
    obs = replace(obs, pose=Pose(obs.pose.x_m - 0.3, obs.pose.y_m, away))
    assert strategy.decide(ctx, obs, CommFreeMemory()).command.v_mps < -0.1


def _met(prep: Prepared, i: int, t: float) -> Standoff:
    """Robot i's memory after the tick at ``t`` on which the two first sense each other."""
    ctx = prep.contexts[i]
    return meet(Standoff(), ctx, _obs(prep, i, t, _disc(prep, 1 - i)), cut_regions(ctx.ts))


def test_both_robots_of_a_meeting_keep_its_verdict_whenever_each_judges() -> None:
    # The two meet 10 s before the shared clock's turn ticks over; the robot that gives
    # way is stalled and judges just before it, the other one just after it, when the
    # first has already moved 0.2 m towards the other (its MPC lunges). Judged afresh on
    # the clock (and the positions) of each judgement, both gave way (or neither): the
    # verdict must be the meeting's, taken on its first tick.
    prep = _prepared(CORRIDOR)
    ctxs = prep.contexts
    cuts = cut_regions(ctxs[0].ts)
    start = TURN_S - 10.0
    mems = [_met(prep, i, start) for i in (0, 1)]
    sides = [(r.name, ctxs[0].workspace.region_index_at(Point(r.start.x_m, r.start.y_m)),
              Point(r.start.x_m, r.start.y_m)) for r in prep.scenario.robots]
    fresh = [gives_way(ctxs[0].ts, cuts, ctxs[0].centres, sides[0], sides[1], 0),  # type: ignore[arg-type]
             gives_way(ctxs[0].ts, cuts, ctxs[0].centres, sides[1], sides[0], 1)]  # type: ignore[arg-type]
    assert fresh[0] == fresh[1]  # what judging afresh on the clock did: both (or neither)
    giver = [bool(m.gives(start)) for m in (mems[i].meeting(prep.scenario.robots[1 - i].name)
                                            for i in (0, 1)) if m is not None].index(True)
    verdicts: list[Verdict] = [Verdict(Standoff()), Verdict(Standoff())]
    for i, t in ((giver, TURN_S - 0.5), (1 - giver, TURN_S + 0.5)):
        other = _disc(prep, 1 - i)
        if i != giver:  # the giver has come 0.2 m closer meanwhile
            dx = 0.2 if other.position.x_m < _disc(prep, i).position.x_m else -0.2
            other = SensedDisc("robot", other.name, Point(other.position.x_m + dx,
                               other.position.y_m), 0.0, 0.0, other.radius_m)
        s = replace(mems[i], target=0, best_m=1.0, since_s=t - STALL_S)
        verdicts[i] = resolve(ctxs[i], _obs(prep, i, t, other), s, cuts)
    assert sorted(_gave_way(v) for v in verdicts) == [False, True]
    for i in (0, 1):  # and the verdict is the one of the meeting's first tick
        m = mems[i].meeting(prep.scenario.robots[1 - i].name)
        assert m is not None and m.start_s == start
        assert _gave_way(verdicts[i]) == m.gives(TURN_S)
    # a meeting longer than TURN_S reverses the verdict (the ways here are close)
    m0, m1 = (mems[i].meeting(prep.scenario.robots[1 - i].name) for i in (0, 1))
    assert m0 is not None and m1 is not None
    for t in (start, start + TURN_S - 0.1, start + TURN_S + 0.1, start + 2.5 * TURN_S):
        assert m0.gives(t) != m1.gives(t)
    assert m0.gives(start) != m0.gives(start + TURN_S + 0.1)


def test_a_giver_that_is_not_stalled_steps_aside_for_a_robot_standing_still_beside_it() -> None:
    # A robot that keeps making progress (e.g. crossing back and forth over the edge of
    # its goal region, each crossing an accepting visit) is never stalled, so it never
    # judged, and the robot it stood in front of waited (eval corridor-0003 of seed 9:
    # robot2 stalled 77 s beside robot0). Now the one of the two that gives way in the
    # meeting steps aside once the other has stood still beside it for BLOCK_S.
    prep = _prepared(CORRIDOR)
    cuts = cut_regions(prep.contexts[0].ts)
    gives = [_met(prep, i, 0.0).meeting(prep.scenario.robots[1 - i].name) for i in (0, 1)]
    giver = [m is not None and m.gives(0.0) for m in gives].index(True)

    def first_give_way(i: int, vx_mps: float) -> float | None:
        ctx, s = prep.contexts[i], _met(prep, i, 0.0)
        d = _disc(prep, 1 - i)
        other = SensedDisc("robot", d.name, d.position, vx_mps, 0.0, d.radius_m)
        for k in range(1, 80):
            t = 0.1 * k
            obs = _obs(prep, i, t, other)
            s = replace(meet(s, ctx, obs, cuts), target=0, best_m=1.0, since_s=t)  # progress
            v = resolve(ctx, obs, s, cuts)
            if _gave_way(v):
                return t
            s = v.standoff
        return None

    t = first_give_way(giver, 0.0)
    assert t is not None and BLOCK_S <= t <= BLOCK_S + 0.15
    assert first_give_way(1 - giver, 0.0) is None  # the keeper goes on
    assert first_give_way(giver, 0.2) is None  # the other robot moves: not blocked


def test_a_robot_parked_in_a_corridor_steps_aside_whatever_the_meetings_verdict() -> None:
    # A robot whose plan stays where it is (its task is done) and that stands in a cut
    # region (a way between regions) gives way to the robot it meets there even when
    # the map rule would have it keep its way: it has nothing to lose by stepping aside.
    from types import SimpleNamespace

    prep = _prepared(CORRIDOR)
    cuts = cut_regions(prep.contexts[0].ts)
    meets = [_met(prep, i, 0.0).meeting(prep.scenario.robots[1 - i].name) for i in (0, 1)]
    keeper = [m is not None and m.gives(STALL_S) for m in meets].index(False)
    ctx = prep.contexts[keeper]
    s = replace(_met(prep, keeper, 0.0), target=0, best_m=1.0, since_s=0.0)
    obs = _obs(prep, keeper, STALL_S, _disc(prep, 1 - keeper))
    assert obs.region in cuts
    assert not _gave_way(resolve(ctx, obs, s, cuts))  # on its way: it keeps its way
    here = obs.region
    parked = replace(obs, progress=start_progress(
        SimpleNamespace(prefix=(here,), suffix=(here,)), here))  # type: ignore[arg-type]
    assert parked.progress.stays
    v = resolve(ctx, parked, s, cuts)
    assert _gave_way(v) and "parked in its way" in v.events[0].detail


def test_the_two_sides_of_a_meeting_give_way_complementarily_at_every_turn() -> None:
    # Seeded random positions of the two robots (free cells of both maps, anywhere in
    # the cell): the meetings the two start on the same tick have opposite verdicts at
    # every instant of the meeting, its odd turns included.
    import numpy as np

    rng = np.random.default_rng(11)
    for text in (CORRIDOR, OPEN):
        prep = _prepared(text)
        ws = prep.contexts[0].workspace
        free = [i for i in range(len(ws.regions)) if i not in ws.blocked]
        for _ in range(20):
            a, b = (int(x) for x in rng.choice(free, size=2, replace=False))
            pts = [Point(ws.regions[k].centre.x_m + rng.uniform(-0.4, 0.4),
                         ws.regions[k].centre.y_m + rng.uniform(-0.4, 0.4)) for k in (a, b)]
            start = float(rng.uniform(0.0, 100.0))
            meets: list[Meeting] = []
            for i in (0, 1):
                ctx = prep.contexts[i]
                other = SensedDisc("robot", prep.scenario.robots[1 - i].name, pts[1 - i],
                                   0.0, 0.0, 0.15)
                obs = _obs(prep, i, start, other, Pose(pts[i].x_m, pts[i].y_m, 0.0))
                obs = replace(obs, region=ws.region_index_at(pts[i]))
                m = meet(Standoff(), ctx, obs, cut_regions(ctx.ts)).meeting(other.name)
                assert m is not None
                meets.append(m)
            for t in start + np.array([0.0, 10.0, TURN_S - 0.1, TURN_S + 0.1, 95.0, 130.0]):
                assert meets[0].gives(float(t)) != meets[1].gives(float(t))


def test_a_robot_held_just_beyond_the_sensing_disc_still_blocks_a_giver() -> None:
    """A giver shuttling on its own cycle is never stalled; the robot it blocks, pinned
    1.1 m away (beyond the 0.8 m disc), is sensed only now and then and held in between
    (seed 37 corridor-0009: 60 s). Held, it counts as standing there."""
    m = Meeting("b", 0.0, 0.0, True, True, still_s=0.0, anchor=Point(0.0, 0.0))
    b = SensedDisc("robot", "b", Point(1.1, 0.0), 0.0, 0.0, 0.15)
    pose = Pose(0.0, 0.0, 0.0)
    obs = Observation(BLOCK_S + 0.1, pose, Command(), 0, frozenset({0}),
                      None, (), ())  # type: ignore[arg-type]
    assert blocked_by((m,), obs) is None  # not sensed this tick
    assert blocked_by((m,), obs, held=(b,)) == b
    assert blocked_by((replace(m, even=False, odd=False),), obs, held=(b,)) is None  # keeps
    person = replace(b, kind="person")
    assert blocked_by((m,), obs, held=(person,)) is None
