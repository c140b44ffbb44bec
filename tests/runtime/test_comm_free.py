"""The comm-free strategy in closed loop through the in-process runner."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from ltlfleet.control.nominal import advance_progress, start_progress
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import Observation
from ltlfleet.runtime.strategies.comm_free import DEEPER_M, _deeper

CORRIDOR = """
name: corridor-head-on
workspace:
  grid: {rows: 2, cols: 6, cell_m: 1.0}
robots:
  - name: rosie0
    start: {x_m: 0.5, y_m: 0.5, theta_rad: 0.0}
    task: "[]<> R6 && []<> R1"
people:
  - name: walker
    motion: {kind: scripted, waypoints: [[5.8, 0.5], [1.5, 0.5], [1.5, 1.7]], speed_mps: 0.3}
strategy: comm-free
duration_s: 90
dt_s: 0.1
seed: 0
"""

# The bottom row is forbidden by the task: its cells are trap regions of every Büchi set.
TRAPPED = """
name: corridor-with-traps
workspace:
  grid: {rows: 3, cols: 6, cell_m: 1.0}
robots:
  - name: rosie0
    start: {x_m: 0.5, y_m: 1.5, theta_rad: 0.0}
    task: "[]<> R12 && []<> R7 && [] !(R1 || R2 || R3 || R4 || R5 || R6)"
people:
  - name: walker
    motion: {kind: scripted, waypoints: [[5.8, 1.45], [1.5, 1.45], [1.5, 2.7]],
             speed_mps: 0.3}
strategy: comm-free
duration_s: 120
dt_s: 0.1
seed: 0
"""


def _run(text: str, strategy: str) -> RunResult:
    return run_scenario(parse_scenario_text(text), strategy=strategy)


def _count(res: RunResult, kind: str) -> int:
    return sum(1 for e in res.events if e.kind == kind)


def test_nominal_collides_with_the_person_in_the_corridor() -> None:
    """The baseline: following the plan blindly (no shield) walks into the person."""
    assert _run(CORRIDOR + "shield: {enabled: false}\n", "nominal").collisions > 0


def test_comm_free_dodges_the_person_and_keeps_patrolling() -> None:
    res = _run(CORRIDOR, "comm-free")
    assert res.collisions == 0
    (stats,) = res.stats
    assert stats.suffix_cycles >= 1
    assert stats.satisfied
    assert _count(res, "mpc_activation") >= 1
    assert _count(res, "solver_failure") == 0
    assert stats.max_abs_v <= 0.35 + 1e-9 and stats.max_abs_w <= 0.35 + 1e-9


@pytest.mark.parametrize("strategy", ["comm-free"])
def test_comm_free_never_enters_trap_regions_while_dodging(strategy: str) -> None:
    res = _run(TRAPPED, strategy)
    (stats,) = res.stats
    assert stats.trap_entries == 0
    assert res.collisions == 0
    assert stats.suffix_cycles >= 1
    assert _count(res, "mpc_activation") >= 1


def test_lost_discs_are_held_for_hold_s_then_dropped() -> None:
    from dataclasses import replace

    from ltlfleet.geometry import Point
    from ltlfleet.runtime.strategies import SensedDisc
    from ltlfleet.runtime.strategies.comm_free_problem import extrapolate, track_discs

    disc = SensedDisc("person", "p", Point(1.0, 0.0), -0.5, 0.0, 0.25)

    class Obs:  # the two fields track_discs reads
        def __init__(self, t: float, people: tuple[SensedDisc, ...]) -> None:
            self.time_s, self.people, self.robots = t, people, ()

    seen = track_discs((), Obs(0.0, (disc,)), 1.5)  # type: ignore[arg-type]
    assert seen == ((disc, 0.0),)
    held = track_discs(seen, Obs(1.0, ()), 1.5)  # type: ignore[arg-type]
    assert held == seen
    assert extrapolate(disc, 0.0, 1.0).position == Point(0.5, 0.0)
    assert track_discs(held, Obs(2.0, ()), 1.5) == ()  # type: ignore[arg-type]
    again = replace(disc, position=Point(0.9, 0.0))
    assert track_discs(held, Obs(1.2, (again,)), 1.5) == ((again, 1.2),)  # type: ignore[arg-type]


def _head_on(rows: int, cols: int, duration_s: float) -> str:
    """Two robots at the two ends of the middle row of cells, facing each other, each
    patrolling both ends: their first moves run exactly head-on along one line."""
    row = rows // 2
    y = row + 0.5
    left, right = row * cols + 1, row * cols + cols
    return f"""
name: head-on
workspace:
  grid: {{rows: {rows}, cols: {cols}, cell_m: 1.0}}
robots:
  - name: west
    start: {{x_m: 0.5, y_m: {y}, theta_rad: 0.0}}
    task: "[]<> R{right} && []<> R{left}"
    footprint_radius_m: 0.2
  - name: east
    start: {{x_m: {cols - 0.5}, y_m: {y}, theta_rad: 3.141592653589793}}
    task: "[]<> R{left} && []<> R{right}"
    footprint_radius_m: 0.2
strategy: comm-free
duration_s: {duration_s}
dt_s: 0.1
seed: 0
"""


def test_exact_head_on_meeting_passes_and_both_robots_keep_patrolling() -> None:
    """The symmetric standoff: before the passing rule both robots backed off and came
    back in step for the whole run (0 suffix cycles each in these 200 s; now 2 each)."""
    res = _run(_head_on(3, 6, 200.0), "comm-free")
    assert res.collisions == 0
    for stats in res.stats:
        assert stats.suffix_cycles >= 1, stats.name
        assert stats.satisfied
        assert stats.trap_entries == 0
        assert stats.max_abs_v <= 0.35 + 1e-9 and stats.max_abs_w <= 0.35 + 1e-9
    assert _count(res, "mpc_activation") >= 2
    assert _count(res, "solver_failure") == 0


def test_passing_point_is_right_of_the_disc_and_admissible() -> None:
    from ltlfleet.control.mpc.controller import MovingDisc
    from ltlfleet.control.mpc.passing import PassingRule, in_the_way, passing_point
    from ltlfleet.geometry import Box, Point, Pose

    rule = PassingRule(0.2, clearance_m=0.05, gap_m=0.3)  # passing distance 0.75 m
    west = Pose(3.5, 1.5, math.pi)  # heading west to (1.5, 1.5): its right is north
    goal = Point(1.5, 1.5)
    ahead = (MovingDisc(2.7, 1.5, 0.2, vx_mps=0.3),)
    p = passing_point(west, goal, ahead, rule, workspace=Box(0, 0, 6, 3))
    assert p is not None
    assert p.x_m == pytest.approx(2.7) and p.y_m == pytest.approx(2.25)
    # The oncoming robot applies the same rule from its side: it aims south of us.
    east = Pose(2.7, 1.5, 0.0)
    q = passing_point(east, Point(4.5, 1.5), (MovingDisc(3.5, 1.5, 0.2),), rule,
                      workspace=Box(0, 0, 6, 3))
    assert q is not None and q.y_m == pytest.approx(0.75)
    # Behind, beside (laterally clear) or beyond the goal: nothing is in the way.
    assert in_the_way(west, goal, (MovingDisc(4.2, 1.5, 0.2),), rule) is None
    assert in_the_way(west, goal, (MovingDisc(2.7, 2.3, 0.2),), rule) is None
    assert in_the_way(west, goal, (MovingDisc(0.2, 1.5, 0.2),), rule) is None
    # Clamped into the arena (0.1 m inside by default) ...
    narrow = passing_point(west, goal, ahead, rule, workspace=Box(0, 1, 6, 2))
    assert narrow is not None and narrow.y_m == pytest.approx(1.9)
    # ... and never aimed into a trap region (or a static obstacle).
    trap = Box(2.0, 2.0, 3.0, 3.0)
    assert passing_point(west, goal, ahead, rule, workspace=Box(0, 0, 6, 3),
                         traps=(trap,)) is None
    assert passing_point(west, goal, ahead, rule, workspace=Box(0, 0, 6, 3),
                         static=(trap,)) is None
    # A shape 0.25 m from the point clears the 0.2 m footprint, not the footprint plus a
    # 0.1 m band (asked of a robot that was not passing last tick).
    near = Box(2.0, 2.5, 3.0, 3.0)
    assert passing_point(west, goal, ahead, rule, static=(near,)) is not None
    assert passing_point(west, goal, ahead, rule, static=(near,), band_m=0.1) is None


def test_a_robot_being_passed_is_held_longer_at_its_last_position() -> None:
    from ltlfleet.geometry import Point
    from ltlfleet.runtime.strategies import SensedDisc
    from ltlfleet.runtime.strategies.comm_free_problem import extrapolate, track_discs

    other = SensedDisc("robot", "r", Point(1.0, 0.0), -0.3, 0.0, 0.2)

    class Obs:  # the fields track_discs reads
        def __init__(self, t: float) -> None:
            self.time_s, self.people, self.robots = t, (), ()

    seen = ((other, 0.0),)
    assert track_discs(seen, Obs(3.0), 1.5) == ()  # type: ignore[arg-type]
    kept = track_discs(seen, Obs(3.0), 1.5, passing=frozenset({"r"}),  # type: ignore[arg-type]
                       pass_hold_s=6.0)
    assert kept == seen
    assert track_discs(seen, Obs(6.5), 1.5, passing=frozenset({"r"}),  # type: ignore[arg-type]
                       pass_hold_s=6.0) == ()
    assert extrapolate(other, 0.0, 3.0, 0.0).position == Point(1.0, 0.0)


def test_a_robot_velocity_that_flips_every_tick_averages_out_a_steady_one_is_followed() -> None:
    from ltlfleet.geometry import Point
    from ltlfleet.runtime.strategies import SensedDisc
    from ltlfleet.runtime.strategies.comm_free_problem import track_discs

    class Obs:  # the fields track_discs reads
        def __init__(self, t: float, robots: tuple[SensedDisc, ...],
                     people: tuple[SensedDisc, ...] = ()) -> None:
            self.time_s, self.robots, self.people = t, robots, people

    def estimate(kind: str, vx: list[float]) -> list[float]:
        tracked: tuple[tuple[SensedDisc, float], ...] = ()
        out = []
        for k, v in enumerate(vx):
            d = SensedDisc(kind, "b", Point(1.0, 0.0), v, 0.0, 0.15)  # type: ignore[arg-type]
            obs = Obs(0.1 * k, (d,)) if kind == "robot" else Obs(0.1 * k, (), (d,))
            tracked = track_discs(tracked, obs, 1.5)  # type: ignore[arg-type]
            out.append(tracked[0][0].vx_mps)
        return out

    flipping = estimate("robot", [0.35 * (-1) ** k for k in range(30)])
    assert max(abs(v) for v in flipping[10:]) < 0.1
    assert estimate("robot", [0.35] * 10)[-1] > 0.3  # within a second
    assert estimate("person", [0.35 * (-1) ** k for k in range(5)])[-1] == 0.35  # as sensed


def _crossing(angle_deg: float, strategy: str, shield: bool) -> RunResult:
    """A walker at 0.6 m/s (the evaluation's fastest) crosses open space straight through
    the cell where the robot starts its patrol, 3 m away at t = 0."""
    from ltlfleet.world.scenario import scenario_from_dict

    a = math.radians(angle_deg)
    dx, dy = 3 * math.cos(a), 3 * math.sin(a)
    walk = [[3.5 + dx, 3.5 + dy], [3.5 - dx, 3.5 - dy]]
    return run_scenario(scenario_from_dict({
        "name": "crossing",
        "workspace": {"grid": {"rows": 7, "cols": 7, "cell_m": 1.0}},
        "robots": [{"name": "r", "start": {"x_m": 3.5, "y_m": 3.5},
                    "task": "[]<> R25 && []<> R32"}],
        "people": [{"name": "w", "motion": {"kind": "scripted", "waypoints": walk,
                                           "speed_mps": 0.6}}],
        "strategy": strategy, "duration_s": 9, "dt_s": 0.1, "shield": {"enabled": shield},
    }))  # fmt: skip


@pytest.mark.parametrize("angle_deg", [0.0, 45.0, 90.0, 135.0])
def test_a_walker_crossing_open_space_does_not_hit_a_comm_free_robot(angle_deg: float) -> None:
    assert _count(_crossing(angle_deg, "nominal", False), "collision") >= 1  # walked into
    assert _count(_crossing(angle_deg, "comm-free", True), "collision") == 0


def _two_rooms(name: str, robots: list[tuple[str, float, float, float, str]], seed: int,
               duration_s: float) -> str:
    """The eval `corridor` layout of 3 x 10 cells: two 3x2 rooms joined by the one-cell
    corridor R13-R18; robots (name, x, y, heading, task)."""
    rows = "".join(
        f"  - name: {robot}\n    start: {{x_m: {x}, y_m: {y}, theta_rad: {th}}}\n"
        f"    task: \"{task}\"\n"
        for robot, x, y, th, task in robots
    )
    return (
        "name: " + name + "\nworkspace:\n  grid: {rows: 3, cols: 10, cell_m: 1.0}\n"
        "  obstacles: [R3, R4, R5, R6, R7, R8, R23, R24, R25, R26, R27, R28]\n"
        f"robots:\n{rows}connectivity: 8\nstrategy: comm-free\nseed: {seed}\n"
        f"duration_s: {duration_s}\n"
    )


# corridor-0000 of the sweep: a swap through a one-cell corridor (R13-R18). The two
# robots meet in it at t = 18 s, back off out of each other's sensing disc and come
# back; judged only against robots sensed that tick, the standoff rule first saw the
# other robot at 35 s (at the peak of a lunge, when the stall clock had just restarted).
SWAP = _two_rooms("swap", [("robot0", 1.5, 0.5, -0.957, "[]<> R20 && []<> R21"),
                              ("robot1", 9.5, 1.5, 1.119, "[]<> R12 && []<> R30")], 0, 25)


def test_a_corridor_standoff_is_resolved_within_seconds_of_the_meeting() -> None:
    res = run_scenario(parse_scenario_text(SWAP))
    gave = [e for e in res.events if e.kind == "conflict" and "standoff" in e.detail]
    assert gave, "nobody gave way in 10 s of standoff"  # before: the first at 35.2 s
    assert _count(res, "collision") == 0


def test_head_on_with_no_room_to_pass_the_giver_gives_way_at_once() -> None:
    """The robot that gives way acts on the first tick of the meeting, not after 3 s
    stalled, and it is the only one: before, its MPC backed off and lunged back until
    it was stalled (22.3 s here; seed 31 corridor-0057: 14 s, and the other robot
    backed off too)."""
    res = run_scenario(parse_scenario_text(SWAP))
    met = min(e.time_s for e in res.events if e.kind == "mpc_activation")
    gave = [e for e in res.events if e.kind == "conflict" and "standoff" in e.detail]
    assert gave and "(head-on)" in gave[0].detail
    assert gave[0].time_s - met < 0.5
    assert {e.robot for e in gave if e.time_s < met + 10.0} == {gave[0].robot}


class _InRegion:
    """The fields :func:`retreat_target` reads: the time, the region, nobody sensed."""

    def __init__(self, t: float, region: int) -> None:
        self.time_s, self.region, self.robots = t, region, ()
        self.pose = Pose(0.5, 0.5, 0.0)


def test_a_retreat_that_enters_no_region_of_its_route_for_wait_s_is_given_up() -> None:
    from ltlfleet.runtime.strategies.comm_free_standoff import WAIT_S, Standoff, retreat_target

    s = Standoff(since_s=10.0, retreat=(2, 3), refuge=3, other="b", wait_until_s=math.inf)
    s1, to = retreat_target(None, _InRegion(12.0, 1), s)  # type: ignore[arg-type]
    assert to == 2 and s1.retreat == (2, 3)
    s2, to = retreat_target(None, _InRegion(20.0, 2), s1)  # type: ignore[arg-type]
    assert to == 3 and s2.step_s == 20.0  # a region entered: the clock restarts
    s3, to = retreat_target(None, _InRegion(20.0 + WAIT_S - 0.1, 2), s2)  # type: ignore[arg-type]
    assert to == 3
    s4, to = retreat_target(None, _InRegion(20.0 + WAIT_S + 0.1, 2), s3)  # type: ignore[arg-type]
    assert to is None and not s4.retreating  # stuck on the way (before: backing off forever)


def test_a_robot_in_its_refuge_waits_at_least_refuge_min_s_with_nobody_in_sight() -> None:
    """Released as soon as it lost the other robot from sight, a robot that had backed
    out of a corridor drove straight back in, to meet the other head-on again (seed 41,
    corridor-0006: twice in 15 s)."""
    from ltlfleet.runtime.strategies.comm_free_standoff import (
        REFUGE_MIN_S,
        WAIT_S,
        Standoff,
        retreat_target,
    )

    s = Standoff(since_s=10.0, retreat=(), refuge=3, other="b", wait_until_s=math.inf)
    arrived_s, refuge = 12.0, 3
    s1, to = retreat_target(None, _InRegion(arrived_s, refuge), s)  # type: ignore[arg-type]
    assert to == 3 and s1.wait_until_s == arrived_s + WAIT_S
    early = _InRegion(arrived_s + REFUGE_MIN_S - 0.1, refuge)
    s2, to = retreat_target(None, early, s1)  # type: ignore[arg-type]
    assert to == 3  # before: released at 12 s
    late = _InRegion(arrived_s + REFUGE_MIN_S + 0.1, refuge)
    s3, to = retreat_target(None, late, s2)  # type: ignore[arg-type]
    assert to is None and not s3.retreating


# Two adjacent goals, and a robot parked beside their shared edge so the MPC drives.
SHUTTLE = """
name: shuttle
workspace:
  grid: {rows: 2, cols: 3, cell_m: 1.0}
robots:
  - name: a
    start: {x_m: 0.5, y_m: 0.5, theta_rad: 0.0}
    task: "[]<> R1 && []<> R2"
  - name: b
    start: {x_m: 1.2, y_m: 1.2, theta_rad: 0.0}
    task: "[]<> R5"
strategy: comm-free
duration_s: 60
seed: 0
"""


def test_the_mpc_does_not_shuttle_across_the_edge_of_two_goals() -> None:
    """Before, the MPC crossed R1's and R2's shared edge back every tick, each crossing a
    visit: 66 "cycles" in 60 s. Now the robot goes 0.2 m into a region at least (the MPC
    DEEPER_M, the follower to within pass_radius_m of the centre) before it heads back:
    0.8 m a cycle or more, at 0.35 m/s at most."""
    sc = parse_scenario_text(SHUTTLE)
    res = run_scenario(sc)
    a, spec = res.stats[0], sc.robots[0]
    assert 2 <= a.suffix_cycles <= sc.duration_s * spec.v_max_mps / (4 * 0.2)
    assert res.collisions == 0


def test_going_back_the_follower_first_passes_its_own_regions_centre() -> None:
    """Sent back to R1 on entering R2, the follower drives on to R2's centre and then
    backs out; driving both ways, aimed straight at R1, it backed across the edge at
    once, every time (exp3: 671 "cycles" in 200 s)."""
    prep = prepare(parse_scenario_text(SHUTTLE))
    ctx, strategy, plan = prep.contexts[0], prep.strategies[0], prep.plans[0]
    r1, r2 = ctx.ts.names.index("R1"), ctx.ts.names.index("R2")
    progress = advance_progress(start_progress(plan, r1), r2)
    assert (progress.previous, progress.last, progress.target) == (r1, r2, r1)
    just_in = Observation(10.0, Pose(1.05, 0.5, 0.0), Command(0.3, 0.0), r2,
                          ctx.task.initial_buchi(r2), progress, (), ())
    memory = strategy.initial_memory()
    assert strategy.decide(ctx, just_in, memory).command.v_mps > 0.1  # on to the centre
    at_centre = replace(just_in, pose=Pose(1.45, 0.5, 0.0))
    passed = replace(memory, nominal=r2)  # the nominal memory: R2's centre passed
    assert strategy.decide(ctx, at_centre, passed).command.v_mps < -0.1  # then back


def test_the_mpc_goes_deeper_once_per_entry_not_at_every_tick() -> None:
    """In R2, sent back to R1: the MPC tracks R2's centre until the robot is 0.25 m from
    R1, then heads back and is not sent in again until it next enters R2. Asked afresh at
    every tick, the rule flipped at its threshold (in one tick, back the next: seed 31,
    rooms-0044, two robots locked at +-0.35 m/s for 150 s)."""
    prep = prepare(parse_scenario_text(SHUTTLE))
    ctx, plan = prep.contexts[0], prep.plans[0]
    r1, r2 = ctx.ts.names.index("R1"), ctx.ts.names.index("R2")
    progress = advance_progress(start_progress(plan, r1), r2)
    assert (progress.previous, progress.last, progress.target) == (r1, r2, r1)

    def at(x_m: float) -> Observation:
        return Observation(0.0, Pose(x_m, 0.5, 0.0), Command(), r2, frozenset({0}), progress,
                           (), ())

    edge_m = 1.0
    aim, deep = _deeper(ctx, at(edge_m + DEEPER_M - 0.01), progress, None)
    assert aim == ctx.centres[r2] and deep is None
    aim, deep = _deeper(ctx, at(edge_m + DEEPER_M + 0.01), progress, deep)
    assert aim is None and deep == r2
    aim, deep = _deeper(ctx, at(edge_m + DEEPER_M - 0.01), progress, deep)
    assert aim is None and deep == r2  # heading back: not sent in again
    aim, deep = _deeper(ctx, replace(at(0.5), region=r1), progress, deep)
    assert deep is None  # left R2: the next entry goes deeper again


BESIDE_A_WALL = """
name: beside-a-wall
workspace:
  grid: {rows: 3, cols: 6, cell_m: 1.0}
  obstacles: [R17]
robots:
  - name: a
    start: {x_m: 5.5, y_m: 1.5, theta_rad: 3.14159}
    task: "[]<> R7 && []<> R12"
strategy: comm-free
seed: 0
"""


def test_a_passing_point_is_taken_up_only_with_room_to_spare() -> None:
    """Heading west from R12 to R11 with a robot in the way whose passing point clears the
    obstacle R17 by the footprint plus half the band: a robot already passing keeps
    passing, one that was not keeps tracking R11. With one threshold for both, the rule
    flipped every tick at it and the MPC drove forwards and backwards in turn (seed 37,
    corridor-0001)."""
    from ltlfleet.runtime.strategies.comm_free import PASS_BAND_M, CommFreeMemory, make
    from ltlfleet.sim.sensing import SensedDisc

    prep = prepare(parse_scenario_text(BESIDE_A_WALL))
    ctx, plan = prep.contexts[0], prep.plans[0]
    r12 = ctx.ts.names.index("R12")
    progress = start_progress(plan, r12)
    assert ctx.ts.names[progress.target] == "R11"
    r = ctx.footprint_radius_m
    pass_m = 2 * r + ctx.mpc.clearance_m + ctx.mpc.pass_gap_m
    point_y = 2.0 - (r + PASS_BAND_M / 2)  # R17's lower edge is y = 2
    other = SensedDisc("robot", "b", Point(4.9, 1.5 + (point_y - 1.5) - pass_m), 0.0, 0.0, r)
    obs = Observation(10.0, Pose(5.5, 1.5, math.pi), Command(), r12, ctx.task.initial_buchi(r12),
                      progress, (other,), ())
    strategy = make(ctx)
    for aside in (False, True):
        memory = CommFreeMemory(active=True, aside=aside)
        assert strategy.decide(ctx, obs, memory).memory.aside is aside


# seed 41, corridor-0006: the right room (R7, R8, R15, R16, R23, R24) of a 3 x 8 corridor
# layout; the corridor R10-R14 is entered from R15.
MOUTH = """
name: mouth
workspace:
  grid: {rows: 3, cols: 8, cell_m: 1.0}
  obstacles: [R3, R4, R5, R6, R19, R20, R21, R22]
robots:
  - name: robot0
    start: {x_m: 6.94, y_m: 1.76, theta_rad: 0.34}
    task: "[]<> R7 && []<> R17"
  - name: robot1
    start: {x_m: 6.92, y_m: 1.12, theta_rad: -0.3}
    task: "[]<> R17 && []<> R8"
connectivity: 8
strategy: comm-free
seed: 0
"""


def test_a_giver_with_no_refuge_steps_aside_away_from_the_other_robot() -> None:
    """Two robots side by side in R15, both bound into the corridor: every region next to
    R15 is next to the other robot's region, so there is no refuge; before, both "held"
    and their MPCs froze 0.64 m apart for the last 44 s of the episode. The giver steps
    into the neighbour farthest from the other robot (R24), not a cut region (R14, R15)."""
    from ltlfleet.coordination.standoff import cut_regions
    from ltlfleet.runtime.strategies.comm_free_meeting import Meeting
    from ltlfleet.runtime.strategies.comm_free_standoff import STALL_S, Standoff, resolve
    from ltlfleet.sim.sensing import SensedDisc

    prep = prepare(parse_scenario_text(MOUTH))
    ctx, plan = prep.contexts[0], prep.plans[0]
    names = ctx.ts.names
    r15 = names.index("R15")
    progress = start_progress(plan, r15)
    other = SensedDisc("robot", "robot1", Point(6.92, 1.12), 0.0, 0.0, ctx.footprint_radius_m)
    obs = Observation(20.0, Pose(6.94, 1.76, 0.34), Command(), r15,
                      ctx.task.initial_buchi(r15), progress, (other,), ())
    gives = Meeting("robot1", 0.0, 20.0, even=True, odd=True, chance=True)
    s = Standoff(target=progress.target, best_m=1.0, since_s=20.0 - STALL_S,
                 meetings=(gives,))
    verdict = resolve(ctx, obs, s, cut_regions(ctx.ts))
    assert [e.kind for e in verdict.events] == ["conflict"]
    assert "stepping aside into R24" in verdict.events[0].detail
    assert verdict.standoff.refuge == names.index("R24")
