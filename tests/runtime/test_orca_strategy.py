"""The ``orca`` strategy in the runtime: plan following, reproducible, unshielded by default."""

from __future__ import annotations

from typing import Any

import pytest

from ltlfleet.errors import ScenarioError
from ltlfleet.io.report import build_report, report_json
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.world.scenario import Scenario, scenario_from_dict


def corridor_swap(seed: int, **extra: Any) -> Scenario:
    """Two robots swap the ends of a 1 m wide corridor of six cells, head-on."""
    data: dict[str, Any] = {
        "name": "swap",
        "workspace": {"grid": {"rows": 1, "cols": 6, "cell_m": 1.0}},
        "robots": [
            {"name": "a", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "<> R6"},
            {"name": "b", "start": {"x_m": 5.5, "y_m": 0.5, "theta_rad": 3.14159}, "task": "<> R1"},
        ],
        "strategy": "orca",
        "duration_s": 40,
        "seed": seed,
    }
    data.update(extra)
    return scenario_from_dict(data)


def test_head_on_in_a_corridor_both_arrive_without_contact_and_reproducibly() -> None:
    sc = corridor_swap(0)
    assert not sc.shield.enabled  # a baseline: unshielded unless asked
    first = build_report(run_scenario(sc), sc)
    assert first["totals"]["collisions"] == 0
    assert all(r["satisfied"] and r["replans"] == 0 for r in first["robots"])
    assert all(r["min_dist_robot_m"] >= 0.3 for r in first["robots"])
    assert not any(e["kind"] == "shield" for e in first["events"])
    again = build_report(run_scenario(sc), sc)
    assert report_json(again) == report_json(first)


def test_nominal_in_the_same_corridor_collides() -> None:
    """The same swap is not trivial: the nominal controller (unshielded) drives into it."""
    sc = corridor_swap(0, strategy="nominal", shield=False)
    rep = build_report(run_scenario(sc), sc)
    assert rep["totals"]["collisions"] >= 1


def test_baselines_default_to_no_shield_unless_the_file_says_enabled() -> None:
    assert not corridor_swap(0).shield.enabled
    assert not corridor_swap(0, shield={"others_speed_max_mps": 0.5}).shield.enabled
    assert corridor_swap(0, shield=True).shield.enabled
    assert corridor_swap(0, shield={"enabled": True}).shield.enabled
    assert corridor_swap(0, strategy="nominal").shield.enabled  # not a baseline: on


def test_orca_section_reaches_the_agents_and_bad_keys_name_their_path() -> None:
    sc = corridor_swap(3, orca={"time_horizon_s": 4.0, "perturbation_mps": 0.0})
    ctx = prepare(sc).contexts[0]
    assert ctx.orca.time_horizon_s == 4.0 and ctx.orca.perturbation_mps == 0.0
    assert ctx.seed == 3
    with pytest.raises(ScenarioError, match=r"orca\.time_horizon_s"):
        corridor_swap(0, orca={"time_horizon_s": -1})
    with pytest.raises(ScenarioError, match=r"orca\.horizon"):
        corridor_swap(0, orca={"horizon": 1})
