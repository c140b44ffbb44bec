"""The shield's guarantee in closed loop, on seeded random episodes and on the hard cases.

Each test also runs the same episodes without the shield and checks that they do have
the contacts the shield removes, so that the test would fail if the shield did nothing.
Faults are counted from the trace (tests/support/contacts.py): at contact onset, the
robot's own velocity closes on the other body.
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from ltlfleet.io.report import build_report
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.scenario import Scenario, scenario_from_dict
from support.contacts import Contacts, contacts
from support.episodes import random_episode, with_shield

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes() -> list[tuple[Scenario, Contacts, RunResult, Contacts, RunResult]]:
    out = []
    for seed in SEEDS:
        sc = random_episode(seed)
        on = run_scenario(with_shield(sc, True))
        off = run_scenario(with_shield(sc, False))
        out.append((sc, contacts(on), on, contacts(off), off))
    return out


def test_random_episodes_keep_the_guarantee(episodes: list[Any]) -> None:
    """Walkers that do not react, adversarial drivers, a_max on half of them: no fault."""
    assert any(sc.human_inputs for sc, *_ in episodes)
    assert any(sc.robots[0].a_max_mps2 is not None for sc, *_ in episodes)
    for sc, c_on, on, _, _ in episodes:
        assert c_on.at_fault == 0, c_on.details
        assert c_on.obstacle == 0
        assert sum(s.trap_entries for s in on.stats) == 0, sc.name
        # and as the report counts them (report schema 2)
        assert sum(s.collisions_at_fault for s in on.stats) == 0
        assert sum(dict(s.collisions_by_kind)["obstacle"] for s in on.stats) == 0


def test_unshielded_nominal_has_the_contacts_on_the_same_episodes(episodes: list[Any]) -> None:
    on = sum(c_on.bodies for _, c_on, _, _, _ in episodes)
    off_fault = sum(c_off.at_fault for _, _, _, c_off, _ in episodes)
    off = sum(c_off.bodies for _, _, _, c_off, _ in episodes)
    assert off_fault >= 3
    assert sum(s.collisions_at_fault for *_, off in episodes for s in off.stats) >= 3
    assert 2 * on <= off  # measured: far fewer contacts of any kind with the shield


def test_interventions_are_shield_events_in_the_report(episodes: list[Any]) -> None:
    sc, _, on, _, off = episodes[0]
    counts = build_report(on, sc)["totals"]["event_counts"]
    assert counts.get("shield", 0) >= 1
    assert not any(e.kind == "shield" for e in off.events)


def _corridor(shield: bool) -> Scenario:
    return scenario_from_dict({
        "name": "head-on",
        "workspace": {"grid": {"rows": 1, "cols": 6, "cell_m": 1.0}},
        "robots": [
            {"name": "a", "start": {"x_m": 0.5, "y_m": 0.5, "theta_rad": 0.0},
             "task": "[]<> R6 && []<> R1"},
            {"name": "b", "start": {"x_m": 5.5, "y_m": 0.5, "theta_rad": math.pi},
             "task": "[]<> R1 && []<> R6"},
        ],
        "duration_s": 20, "dt_s": 0.1, "shield": {"enabled": shield},
    })  # fmt: skip


def test_robots_closing_head_on_never_touch() -> None:
    off = contacts(run_scenario(_corridor(False)))
    on = contacts(run_scenario(_corridor(True)))
    assert off.at_fault >= 1
    assert on.bodies == 0 and on.obstacle == 0


def _crossing(angle_deg: float, shield: bool, strategy: str = "local-comm",
              speed_mps: float = 0.4) -> Scenario:  # fmt: skip
    """A robot on its way (or, under local-comm, holding for the walker) while a walker
    crosses open space straight at it."""
    cx, cy = 3.5, 3.5
    a = math.radians(angle_deg)
    dx, dy = 3 * math.cos(a), 3 * math.sin(a)
    walk = [[cx + dx, cy + dy], [cx - dx, cy - dy]]
    return scenario_from_dict({
        "name": "crossing",
        "workspace": {"grid": {"rows": 7, "cols": 7, "cell_m": 1.0}},
        "robots": [{"name": "r", "start": {"x_m": cx, "y_m": cy}, "task": "[]<> R25 && []<> R32"}],
        "people": [{"name": "w", "motion": {"kind": "scripted", "waypoints": walk,
                                           "speed_mps": speed_mps}}],
        "strategy": strategy, "duration_s": 16, "dt_s": 0.1, "shield": {"enabled": shield},
    })  # fmt: skip


@pytest.mark.parametrize("angle_deg", [45.0, 90.0])
def test_a_walker_crossing_open_space_does_not_hit_the_robot(angle_deg: float) -> None:
    off = run_scenario(_crossing(angle_deg, False))
    assert contacts(off).person >= 1  # it stood still and was walked into
    on = run_scenario(_crossing(angle_deg, True))
    assert contacts(on).person == 0
    assert any(e.kind == "shield" and e.detail.startswith("evade") for e in on.events)


@pytest.mark.parametrize("strategy", ["local-comm", "comm-free"])
def test_a_faster_walker_crossing_open_space_does_not_hit_either_strategy(strategy: str) -> None:
    """0.55 m/s at 135 degrees (from behind the robot's left): neither strategy's robot
    is touched. Unshielded, the local-comm robot is; the comm-free MPC dodges people
    itself, so there the shield must just not get in its way."""
    on = run_scenario(_crossing(135.0, True, strategy, 0.55))
    assert contacts(on).person == 0 and contacts(on).at_fault == 0
    if strategy == "local-comm":
        assert contacts(run_scenario(_crossing(135.0, False, strategy, 0.55))).person >= 1


def test_the_run_command_turns_the_shield_off(tmp_path: Any) -> None:
    """``ltlfleet run --shield off``: the unshielded baseline (same scenario, contacts)."""
    import json

    import yaml

    from ltlfleet.cli.main import main

    path = tmp_path / "head_on.yaml"
    path.write_text(yaml.safe_dump(_corridor(True).model_dump(mode="json", exclude_none=True)))
    counts = {}
    for choice in ("on", "off"):
        out = tmp_path / choice
        assert main(["run", str(path), "--shield", choice, "--quiet", "--out", str(out)]) == 0
        rep = json.loads((out / "report.json").read_text())
        counts[choice] = rep["totals"]["collisions_at_fault"]
    assert counts == {"on": 0, "off": counts["off"]} and counts["off"] >= 1
