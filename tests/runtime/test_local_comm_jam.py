"""local-comm: a robot stuck on its plan defers to a stuck robot in its way.

Eval scenario corridor-0001 (seed 9, kept verbatim but cut to 80 s): 3 x 8 cells, a
4-cell corridor, robot1 and robot3 with the same task ``GF R15 && GF R8`` in the 2 x 3
block at the right end. At 48-51 s robot3 (higher priority) took its plan R15 -> R7 ->
R8 and robot1 stopped at its leaf in R16, 0.46 m from it: robot3's safety stop held it
for good, but deference counted only holding robots whose trajectory shared a region
with its own, and robot1's hold trajectory is R16 alone, off robot3's route; robot1
waited for robot3's plan (through R15) to clear. Both stood still to the end of the
180 s run (stalled 129 s and 130 s, one suffix cycle each). A holding robot whose body
alone stops the stuck robot's move now counts too (``local_comm_jam.blockers``).
"""

from __future__ import annotations

from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario

CORRIDOR_0001 = """
name: corridor-0001
workspace:
  grid: {rows: 3, cols: 8, cell_m: 1.0}
  obstacles: [R3, R4, R5, R6, R19, R20, R21, R22]
robots:
- name: robot0
  start: {x_m: 0.5, y_m: 2.5, theta_rad: -2.818}
  task: '[]<> R10 && []<> R18'
- name: robot1
  start: {x_m: 7.5, y_m: 2.5, theta_rad: -1.333}
  task: '[]<> R15 && []<> R8'
- name: robot2
  start: {x_m: 1.5, y_m: 1.5, theta_rad: -1.194}
  task: '[]<> R1 && []<> R2'
- name: robot3
  start: {x_m: 6.5, y_m: 2.5, theta_rad: 1.016}
  task: '[]<> R15 && []<> R8'
people: []
connectivity: 8
strategy: local-comm
seed: 900028
duration_s: 80.0
"""


def _run_safely(text: str) -> tuple[RunResult, list[tuple[str, int, float]]]:
    """Run the scenario; assert no collision, at-fault contact or trap entry; return the
    result and each robot's (name, suffix cycles, longest stall) for the messages."""
    res = run_scenario(parse_scenario_text(text))
    seen = [(st.name, st.suffix_cycles, round(st.stalled_s, 1)) for st in res.stats]
    assert res.collisions == 0
    assert all(st.trap_entries == 0 and st.collisions_at_fault == 0 for st in res.stats), seen
    return res, seen


def test_a_holding_robot_beside_the_route_is_deferred_to_not_waited_on_forever() -> None:
    res, seen = _run_safely(CORRIDOR_0001)
    # deadlocked from 51 s: one cycle each and 29-30 s stalled at 80 s (now 2 and 11-14 s)
    pair = [st for st in res.stats if st.name in ("robot1", "robot3")]
    assert all(st.suffix_cycles >= 2 for st in pair), seen
    assert max(st.stalled_s for st in res.stats) < 25.0, seen


# Eval scenario corridor-0016 (seed 43, kept verbatim but cut to 120 s): a 2-cell
# corridor between two 2 x 3 rooms. From 90 s robot0 (in R8, bound east for R9) and
# robot2 (in R14, bound west for R13) stood 0.53 m apart, each stopping the other's move
# by its safety stop, both on their plans: their broadcasts, clipped to the sensing disc,
# were R8 and R14 alone, so neither was the other's conflict nor, not holding, its
# blocker; both stood still to the end (stalled 94 s and 90 s at 180 s). Deferring to
# robot0, robot2 then found no leaf (a wall to the east, robot0 to the south-west):
# robot0 goes round it (local_comm_jam.stuck_yielders).
CORRIDOR_0016 = """
name: corridor-0016
workspace:
  grid: {rows: 3, cols: 6, cell_m: 1.0}
  obstacles: [R3, R4, R15, R16]
robots:
- name: robot0
  start: {x_m: 0.5, y_m: 1.5, theta_rad: 0.101}
  task: '[]<> R11 && []<> R13'
- name: robot1
  start: {x_m: 5.5, y_m: 2.5, theta_rad: 0.927}
  task: '[]<> R8 && []<> R5'
- name: robot2
  start: {x_m: 0.5, y_m: 0.5, theta_rad: 0.366}
  task: '[]<> R13 && []<> R14'
- name: robot3
  start: {x_m: 5.5, y_m: 1.5, theta_rad: 1.709}
  task: '[]<> R17 && []<> R5'
people: []
connectivity: 8
strategy: local-comm
seed: 4300145
duration_s: 120.0
"""


def test_two_robots_on_their_plans_that_stop_each_other_do_not_wait_for_ever() -> None:
    # the lower-ranked one defers to a robot on its plan that stands still in its way
    # (local_comm_jam.blockers); the other goes round it when it finds no way out
    res, seen = _run_safely(CORRIDOR_0016)
    # before: robot0 stalled 34.2 s and robot2 29.7 s at 120 s (now 10.6 s and 12.9 s)
    assert max(st.stalled_s for st in res.stats) < 20.0, seen
