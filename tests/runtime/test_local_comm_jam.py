"""local-comm: a robot stuck on its plan defers to a holding robot beside its route.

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


def test_a_holding_robot_beside_the_route_is_deferred_to_not_waited_on_forever() -> None:
    res = run_scenario(parse_scenario_text(CORRIDOR_0001))
    seen = [(st.name, st.suffix_cycles, round(st.stalled_s, 1)) for st in res.stats]
    assert res.collisions == 0
    assert all(st.trap_entries == 0 and st.collisions_at_fault == 0 for st in res.stats), seen
    # deadlocked from 51 s: one cycle each and 29-30 s stalled at 80 s (now 2 and 11-14 s)
    pair = [st for st in res.stats if st.name in ("robot1", "robot3")]
    assert all(st.suffix_cycles >= 2 for st in pair), seen
    assert max(st.stalled_s for st in res.stats) < 25.0, seen
