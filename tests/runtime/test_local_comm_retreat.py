"""local-comm in a one-cell corridor: a yielder with no way round backs out, committed.

Eval scenario corridor-0020 (seed 17, kept verbatim but cut to 135 s): 3 x 9 cells, a
5-cell corridor R12-R16 between two 2 x 3 rooms, both robots shuttling between the
rooms. Before the passage retreat, from 75 s to 180 s the two oscillated inside the
corridor: the yielder's tree found no leaf out of it, so it held a cell further in;
the keeper, held by its safety stop, deferred to the holder; the roles swapped, and
the passage depth (read at the yielder's new cell) and the starving exception flipped
the order again. Neither robot completed a cycle in 180 s (unshielded nominal without
people: 101 s and 126 s). Now the yielder backs out to a refuge listing the keeper in
``yields_to`` until the pair is out of conflict (docs/coordination.md, "Passage
retreat"), and robot1 completes its first cycle at 123 s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ltlfleet.coordination import Conflict, LocalTrajectory, outranks
from ltlfleet.coordination.priority import STARVING_S
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Pose
from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import Observation
from ltlfleet.runtime.strategies import local_comm_jam as jam
from ltlfleet.runtime.strategies import local_comm_retreat as retreat

CORRIDOR_0020 = """
name: corridor-0020
workspace:
  grid: {rows: 3, cols: 9, cell_m: 1.0}
  obstacles: [R3, R4, R5, R6, R7, R21, R22, R23, R24, R25]
robots:
- name: robot0
  start: {x_m: 1.5, y_m: 2.5, theta_rad: 2.7}
  task: '[]<> R27 && []<> R10'
- name: robot1
  start: {x_m: 7.5, y_m: 2.5, theta_rad: -0.152}
  task: '[]<> R10 && []<> R9'
people: []
connectivity: 8
strategy: local-comm
seed: 1700071
duration_s: 135.0
"""


def test_a_corridor_oscillation_ends_with_the_yielder_backing_out() -> None:
    res = run_scenario(parse_scenario_text(CORRIDOR_0020))
    seen = [(st.name, st.suffix_cycles, round(st.stalled_s, 1)) for st in res.stats]
    assert res.collisions == 0
    assert all(st.trap_entries == 0 and st.collisions_at_fault == 0 for st in res.stats), seen
    assert any(st.suffix_cycles >= 1 for st in res.stats), seen  # none before, in 180 s
    assert max(st.stalled_s for st in res.stats) < 60.0, seen


def _msg(robot: str, region: str, rng: np.random.Generator, yields_to: tuple[str, ...] = (),
         mode: str = "plan") -> LocalTrajectory:
    return LocalTrajectory(robot, 0.0, 0, ((0.0, 0.0),), (region,),
                           float(rng.uniform(0.0, 30.0)), mode,  # type: ignore[arg-type]
                           yields_to, float(rng.uniform(0.0, 2.0 * STARVING_S)))


def test_a_committed_yielder_is_outranked_by_its_keeper_whatever_the_keys() -> None:
    """The lemma the no-deadlock argument needs of a retreat: while the yielder lists the
    keeper (and the keeper does not list it), every depth, D and age ranks the keeper
    first, seen from either side; once the commitment ends the key decides again."""
    rng = np.random.default_rng(11)
    flipped = 0
    for _ in range(300):
        depth = {f"R{i}": int(rng.integers(0, 6)) for i in range(6)}
        a, b = (f"R{int(rng.integers(0, 6))}" for _ in range(2))
        keeper = _msg("k" + str(rng.integers(0, 3)), a, rng)
        plain = _msg("y" + str(rng.integers(0, 3)), b, rng)
        r = retreat.Retreat(keeper.robot, (1, 2), until_s=float(rng.uniform(1.0, 40.0)))
        bound = r.until_s
        during = retreat.committed_to(r, bound - 1e-6)
        yielder = LocalTrajectory(plain.robot, 0.0, 0, plain.points, plain.regions,
                                  plain.potential_m, "local", during, plain.waited_s)
        assert outranks(keeper, yielder, depth) and not outranks(yielder, keeper, depth)
        assert retreat.committed_to(r, bound) == ()
        flipped += outranks(plain, keeper, depth)
    assert flipped > 0  # without the commitment the order does flip on such keys


def test_a_commitment_is_bounded_and_a_renewal_never_stretches_it() -> None:
    rng = np.random.default_rng(5)
    for _ in range(200):
        old = retreat.Retreat("k", (1,), float(rng.uniform(0.0, 50.0)))
        moves = int(rng.integers(1, 12))
        now = float(rng.uniform(0.0, 50.0))
        new = retreat.Retreat("k", (1,) * moves, now + retreat.commitment_s(moves))
        got = retreat.renewed(old, new, now)
        assert got.until_s <= new.until_s < math.inf
        if now < old.until_s:
            assert got.until_s <= old.until_s
        other = retreat.renewed(old, retreat.Retreat("j", new.route, new.until_s), now)
        assert other.until_s == new.until_s  # another keeper: its own bound


def _corridor_ctx(name: str) -> Any:
    sc = parse_scenario_text(CORRIDOR_0020)
    return next(c for c in prepare(sc).contexts if c.name == name)


def _obs(ctx: Any, region: str, x_m: float, theta_rad: float = 0.0) -> Observation:
    ws = ctx.workspace
    here = ws.index_of(region)
    return Observation(50.0, Pose(x_m, 1.5, theta_rad), Command(), here,
                       ctx.task.initial_buchi(here), None, (), ())  # type: ignore[arg-type]


def test_the_retreat_backs_out_along_the_corridor_away_from_the_keeper() -> None:
    """robot0 in R13 yielding to robot1 in R12 backs out R14, R15, R16, R17 to a refuge
    of the right-hand room off robot1's line (not a cut vertex, not beside R12); in the
    open it does not retreat (Algorithm 1 handles it)."""
    ctx = _corridor_ctx("robot0")
    ws = ctx.workspace
    keeper = LocalTrajectory("robot1", 0.0, 0, ((2.7, 1.5),), ("R12", "R13"), 5.0)
    conflict = [Conflict("robot1", frozenset({"R12", "R13"}), keeper)]
    r = retreat.plan_retreat(ctx, _obs(ctx, "R13", 3.4), conflict)
    assert r is not None and r.keeper == "robot1"
    names = [ws.regions[i].name for i in r.route]
    assert names[:4] == ["R14", "R15", "R16", "R17"] and names[-1] in ("R8", "R26", "R18")
    assert r.until_s == 50.0 + retreat.commitment_s(len(r.route))
    assert retreat.plan_retreat(ctx, _obs(ctx, "R18", 8.5), conflict) is None  # in the open
    person = LocalTrajectory("p0", 0.0, 0, ((2.7, 1.5),), ("R12",), -math.inf)
    assert retreat.plan_retreat(ctx, _obs(ctx, "R13", 3.4),
                                [Conflict("p0", frozenset({"R12"}), person)]) is None


def test_a_keeper_does_not_defer_to_a_holding_robot_committed_to_it() -> None:
    """Deference to a holding yielder inverted the pair and the new yielder held too
    (cause (b) of the oscillation): a robot that lists the stuck one in ``yields_to``
    is never among its blockers; one that does not list it still is."""
    ctx = _corridor_ctx("robot1")
    obs = _obs(ctx, "R13", 3.5, math.pi)
    me = LocalTrajectory("robot1", 0.0, 0, ((3.5, 1.5), (2.5, 1.5)), ("R13", "R12"), 5.0)
    want = Command(0.3, 0.0)
    for listed, counts in (((), True), (("robot1",), False)):
        holder = LocalTrajectory("robot0", 0.0, 0, ((2.8, 1.5),), ("R12",), 9.0, "hold",
                                 listed, 0.0)
        assert bool(jam.blockers(ctx, obs, me, [holder], want)) == counts


def test_a_retreat_never_backs_towards_another_robot_and_is_given_up_when_one_is_there() -> None:
    """Seed-23 corridor-0033: a robot yielding to one behind it backed into the corridor
    towards a third robot standing in it, and the two stood nose to nose until the
    commitment ran out (66 s). A robot heard on the retreat's side vetoes the route; one
    heard only once the retreat is under way ends it."""
    from ltlfleet.runtime.strategies import Received
    from ltlfleet.runtime.strategies.local_comm_exchange import CHANNEL
    from ltlfleet.transport import codec

    ctx = _corridor_ctx("robot0")
    keeper = LocalTrajectory("robot1", 0.0, 0, ((2.7, 1.5),), ("R12", "R13"), 5.0)
    conflict = [Conflict("robot1", frozenset({"R12", "R13"}), keeper)]
    obs = _obs(ctx, "R13", 3.4)
    free = retreat.plan_retreat(ctx, obs, conflict)
    assert free is not None and not retreat.blocked(ctx, obs, free)
    third = LocalTrajectory("robot2", 0.0, 0, ((4.1, 1.5),), ("R14",), 7.0)
    heard = (Received(CHANNEL, "robot2", codec.encode(third)),)
    crowded = Observation(obs.time_s, obs.pose, obs.last_command, obs.region, obs.buchi,
                          obs.progress, (), (), messages=heard)
    assert retreat.plan_retreat(ctx, crowded, conflict) is None
    assert retreat.blocked(ctx, crowded, free)  # planned before robot2 was heard
    behind = LocalTrajectory("robot2", 0.0, 0, ((1.2, 1.5),), ("R11",), 7.0)
    aside = (Received(CHANNEL, "robot2", codec.encode(behind)),)
    assert not retreat.blocked(ctx, Observation(obs.time_s, obs.pose, obs.last_command,
                                                obs.region, obs.buchi, obs.progress, (), (),
                                                messages=aside), free)
