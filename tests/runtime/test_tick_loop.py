"""One tick loop: the in-process runner and the simulator server record the same run.

The same scenario runs in-process (:func:`ltlfleet.runtime.setup.run_scenario`) and through
:class:`~ltlfleet.runtime.sim_server.SimServer` with one agent per robot in a thread on a
shared in-process bus; positions, applied commands, human flags and events must be equal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ltlfleet.io.scenario import load_scenario, parse_scenario_text
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario
from support.threaded import threaded_run

ROOT = Path(__file__).resolve().parents[2]
EXP1 = ROOT / "examples" / "paper" / "exp1_local_comm.yaml"

# acceleration-limited robots (the trace holds the command as applied, not as asked) and a
# human input that cannot be read (its note must arrive as in-process: human_input_unavailable)
LIMITED = """
name: limited
workspace:
  grid: {rows: 3, cols: 4, cell_m: 1.0}
robots:
  - name: a
    start: {x_m: 0.5, y_m: 0.5}
    task: "[]<> R1 && []<> R4"
    a_max_mps2: 0.5
  - name: b
    start: {x_m: 3.5, y_m: 2.5}
    task: "[]<> R12 && []<> R9"
    a_max_mps2: 0.5
human_inputs: [{robot: a, timeline: nowhere.csv}]
duration_s: 4
dt_s: 0.1
seed: 5
"""


def _through_the_server(sc: Scenario, duration_s: float) -> RunResult:
    params = RuntimeParams.model_validate({"tick_timeout_s": 10.0})
    result, server = threaded_run(sc, params, duration_s)
    tr = server.stats.to_json()
    assert tr["late"] == 0 and tr["dropped"] == 0
    return result


def _events(res: RunResult) -> list[tuple[float, str, str, str]]:
    return [(e.time_s, e.robot, e.kind, e.detail) for e in res.events]


def _same_run(a: RunResult, b: RunResult) -> None:
    assert np.array_equal(a.trace.times_s, b.trace.times_s)
    assert np.array_equal(a.trace.robots, b.trace.robots)  # x, y, theta, v, w per tick
    assert np.array_equal(a.trace.human_driven, b.trace.human_driven)
    assert np.array_equal(a.trace.people, b.trace.people)
    assert _events(a) == _events(b)
    assert a.stats == b.stats
    assert a.collisions == b.collisions
    assert a.final_plans == b.final_plans  # the agents report their plans in their commands


def test_exp1_in_process_and_through_the_simulator_server_are_one_run() -> None:
    sc = load_scenario(EXP1)
    reference = run_scenario(sc, duration_s=12.5)
    assert any(e.kind == "conflict" for e in reference.events)  # the agents talked
    assert reference.final_plans != reference.plans  # one replanned (at 11.7 s)
    _same_run(reference, _through_the_server(sc, 12.5))


def test_applied_commands_and_setup_notes_are_recorded_alike() -> None:
    sc = parse_scenario_text(LIMITED)
    reference = run_scenario(sc)
    assert any(e.kind == "human_input_unavailable" for e in reference.events)
    _same_run(reference, _through_the_server(sc, sc.duration_s))
