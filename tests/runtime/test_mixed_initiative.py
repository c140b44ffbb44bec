"""The mic wrapper in closed loop: adversarial drivers, takeover and handback, the trace."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ltlfleet.geometry import Box, Point, distance_point_shape
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world import scenario_from_dict

# 3 x 4 cells of 1 m: R1..R4 bottom row, R5..R8, R9..R12 top row. R7 is an obstacle;
# r0 must never enter R6 (G !R6): R6 is a trap region for it, next to its route.
TRAP = Box(1.0, 1.0, 2.0, 2.0)


def scenario(seed: int, **over: Any) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    person_xy = [float(rng.uniform(0.4, 1.0)), float(rng.uniform(2.3, 2.7))]
    heading = float(rng.uniform(-3.0, 3.0))
    data: dict[str, Any] = {
        "workspace": {"grid": {"rows": 3, "cols": 4, "cell_m": 1.0}, "obstacles": ["R7"]},
        "robots": [
            {"name": "r0", "start": {"x_m": 0.5, "y_m": 0.5, "theta_rad": heading},
             "task": "[]<> R4 && []<> R9 && [] !R6"},
            {"name": "r1", "start": {"x_m": 3.5, "y_m": 2.5}, "task": "[]<> R12 && []<> R8"},
        ],
        "people": [
            {"name": "p", "motion": {"kind": "scripted", "waypoints": [person_xy, [0.6, 2.5]],
                                     "speed_mps": 0.1}}
        ],
        "mic": {"g_mix": float(rng.uniform(0.0, 1.0)),
                "mode": "convex" if seed % 2 else "additive"},
        "duration_s": 30.0,
        "seed": seed,
    }
    data.update(over)
    return data


def _run(data: dict[str, Any]) -> RunResult:
    return run_scenario(scenario_from_dict(data))


def _kinds(res: RunResult, robot: str) -> list[str]:
    return [e.kind for e in res.events if e.robot == robot]


@pytest.mark.parametrize("seed", range(20))
def test_adversarial_driver_never_enters_the_trap_nor_collides(seed: int) -> None:
    target = ("trap", "person", "obstacle", "robot")[seed % 4]
    data = scenario(seed)
    data["human_inputs"] = [
        {"robot": "r0", "source": "adversarial", "target": target, "start_s": 0.5}
    ]
    res = _run(data)
    r0 = res.stats[0]
    assert r0.trap_entries == 0
    assert r0.collisions == 0
    assert r0.min_dist_human_m > 0.0 and r0.min_dist_obstacle_m > 0.0
    xy = res.trace.robots[:, 0, :2]
    gaps = [distance_point_shape(Point(float(x), float(y)), TRAP) for x, y in xy]
    assert min(gaps) >= 0.15 - 1e-6  # never closer than d_s to the trap region
    assert res.trace.human_driven[:, 0].sum() > 0.8 * len(res.trace.times_s)
    assert "takeover" in _kinds(res, "r0") and "veto" in _kinds(res, "r0")
    assert res.strategies[0] == "nominal+mic"


def _open_field(guard: bool) -> dict[str, Any]:
    """5 x 5 cells, R13 (the centre) forbidden; kappa ignores traps (G_mix = 1)."""
    return {
        "workspace": {"grid": {"rows": 5, "cols": 5, "cell_m": 1.0}},
        "robots": [{"name": "r0", "start": {"x_m": 1.5, "y_m": 2.5},
                    "task": "[]<> R1 && []<> R25 && [] !R13"}],
        "mic": {"g_mix": 1.0, "mode": "convex", "guard": guard},
        "human_inputs": [{"robot": "r0", "source": "adversarial", "target": "trap"}],
        "duration_s": 20.0,
        "shield": {"enabled": False},  # the MIC's own guard, not the shield under it
    }


def test_without_the_guard_the_adversary_gets_into_the_trap() -> None:
    """The control experiment: the blend alone does not keep the robot out of a trap."""
    lost = _run(_open_field(guard=False))  # never a crash: the robot holds, the run goes on
    assert lost.stats[0].trap_entries > 0
    holds = [e for e in lost.events if e.robot == "r0" and e.kind == "hold"]
    assert len(holds) == 1 and "task lost in R13" in holds[0].detail
    assert lost.trace.times_s[-1] == pytest.approx(20.0, abs=0.11)
    res = _run(_open_field(guard=True))
    assert res.stats[0].trap_entries == 0
    xy = res.trace.robots[:, 0, :2]
    centre = Box(2.0, 2.0, 3.0, 3.0)
    assert min(distance_point_shape(Point(float(x), float(y)), centre) for x, y in xy) >= 0.149


def test_takeover_and_handback_follow_the_timeline_and_the_task_goes_on() -> None:
    rows = [
        {"time_s": 5.0, "robot": "r0", "v_mps": 0.3, "w_radps": 0.2},
        {"time_s": 8.0, "robot": "r0", "target": "trap"},
        {"time_s": 14.0, "robot": "r0", "takeover": False},
    ]
    data = scenario(3, duration_s=100.0)
    data["robots"] = data["robots"][:1]  # alone: after the handback the nominal drives
    data["people"] = []
    data["human_inputs"] = [{"robot": "r0", "entries": rows}]
    res = _run(data)
    times = res.trace.times_s
    driven = res.trace.human_driven[:, 0]
    on = times[driven]
    assert on.min() == pytest.approx(5.0)
    assert on.max() == pytest.approx(14.0 + 0.5, abs=0.11)  # the 0.5 s timeout
    kinds = [(round(e.time_s, 1), e.kind) for e in res.events if e.robot == "r0"]
    assert (5.0, "takeover") in kinds and any(k == "handback" for _, k in kinds)
    assert res.stats[0].trap_entries == 0 and res.stats[0].collisions == 0
    assert res.stats[0].suffix_cycles >= 1  # the task completes after the takeover


def test_far_from_everything_the_robot_follows_the_human_exactly_in_convex_mode() -> None:
    data = scenario(5, mic={"mode": "convex"})
    data["workspace"] = {"grid": {"rows": 6, "cols": 6, "cell_m": 1.0}}
    data["robots"] = [{"name": "r0", "start": {"x_m": 2.5, "y_m": 2.5}, "task": "[]<> R1"}]
    data["people"] = []
    data["human_inputs"] = [{"robot": "r0", "entries": [
        {"time_s": 0.0, "robot": "r0", "v_mps": 0.2, "w_radps": 0.1}]}]
    data["duration_s"] = 3.0
    res = _run(data)
    v, w = res.trace.robots[:-1, 0, 3], res.trace.robots[:-1, 0, 4]
    assert np.allclose(v, 0.2) and np.allclose(w, 0.1)


def test_a_timeline_file_is_read_relative_to_the_scenario(tmp_path: Path) -> None:
    (tmp_path / "drive.csv").write_text(
        "time_s,robot,v,w,takeover\n1.0,r0,0.3,0.0,on\n2.0,r0,0,0,off\n", encoding="utf-8"
    )
    (tmp_path / "s.yaml").write_text(
        "workspace: {grid: {rows: 2, cols: 3, cell_m: 1.0}}\n"
        "robots: [{name: r0, start: {x_m: 0.5, y_m: 0.5}, task: '[]<> R3'}]\n"
        "human_inputs: [{robot: r0, timeline: drive.csv}]\n"
        "duration_s: 4.0\n",
        encoding="utf-8",
    )
    sc = load_scenario(tmp_path / "s.yaml")
    assert len(sc.human_inputs[0].entries) == 2
    res = run_scenario(sc)
    on = res.trace.times_s[res.trace.human_driven[:, 0]]
    assert on.min() == pytest.approx(1.0) and on.max() == pytest.approx(2.5, abs=0.11)


def test_an_unread_timeline_is_reported_not_fatal() -> None:
    data = scenario(2, duration_s=1.0)
    data["human_inputs"] = [{"robot": "r0", "timeline": "nowhere.csv"}]
    res = _run(data)
    assert "human_input_unavailable" in _kinds(res, "r0")


@pytest.mark.parametrize("strategy", ["local-comm", "comm-free"])
def test_the_wrapper_works_around_every_strategy(strategy: str) -> None:
    data = scenario(4, strategy=strategy, duration_s=15.0)
    data["human_inputs"] = [
        {"robot": "r0", "source": "adversarial", "target": "robot", "start_s": 1.0}
    ]
    res = _run(data)
    assert res.strategies == (f"{strategy}+mic", strategy)
    assert res.stats[0].trap_entries == 0 and res.stats[0].collisions == 0
    assert "takeover" in _kinds(res, "r0")
    assert res.trace.human_driven[:, 0].any() and not res.trace.human_driven[:, 1].any()


def test_nobody_may_drive_a_robot_whose_guard_cannot_hold() -> None:
    data = scenario(6, duration_s=2.0, mic={"safety_distance_m": 0.02, "buffer_m": 0.02})
    data["human_inputs"] = [{"robot": "r0", "source": "adversarial"}]
    res = _run(data)
    notes = [e.detail for e in res.events if e.kind == "human_input_unavailable"]
    assert notes and "buffer_m=0.02 must exceed" in notes[0]
    assert res.strategies[0] == "nominal" and not res.trace.human_driven.any()
