"""local-comm in a one-cell corridor swap: the robot already inside is not sent back.

Eval scenario corridor-0000 (seed 7, kept verbatim): 3 x 7 cells, a 3-cell corridor
R10-R12 between two 2 x 3 rooms, two robots whose cycles both cross it twice a lap, no
people. Unshielded nominal (driving through each other) completes a first cycle at
98 s and 111 s. When the priority key ignored where the robots stood, the robot two
cells into the corridor was ranked below the one at its mouth, backed out the whole
corridor, and the next meeting often went the other way: neither robot completed a
cycle in 180 s. With the passage depth first in the key (docs/coordination.md) both do.
"""

from __future__ import annotations

from ltlfleet.io.scenario import parse_scenario_text
from ltlfleet.runtime.setup import run_scenario

CORRIDOR_0000 = """
name: corridor-0000
workspace:
  grid: {rows: 3, cols: 7, cell_m: 1.0}
  obstacles: [R3, R4, R5, R17, R18, R19]
robots:
- name: robot0
  start: {x_m: 0.5, y_m: 1.5, theta_rad: -2.26}
  task: '[]<> R20 && []<> R16'
- name: robot1
  start: {x_m: 5.5, y_m: 2.5, theta_rad: -1.099}
  task: '[]<> R1 && []<> R21'
people: []
connectivity: 8
strategy: local-comm
seed: 700021
duration_s: 180.0
"""


def test_a_corridor_swap_completes_both_cycles_in_180_s() -> None:
    res = run_scenario(parse_scenario_text(CORRIDOR_0000))
    assert res.collisions == 0
    assert all(st.trap_entries == 0 and st.collisions_at_fault == 0 for st in res.stats)
    assert all(st.suffix_cycles >= 1 for st in res.stats), [
        (st.name, st.suffix_cycles, st.stalled_s) for st in res.stats]
