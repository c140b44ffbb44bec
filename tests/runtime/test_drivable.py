"""Plans a robot can drive, and no run aborts because a robot is somewhere unexpected.

Measured on seeded random grids (tests/support/drivable_grids.py): nominal control
without people, 4- and 8-connectivity, random start headings and offsets: no trap
entry, and no deviation that takes the tracked Büchi set off the plan's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from ltlfleet.dynamics import Command
from ltlfleet.errors import InfeasibleTaskError
from ltlfleet.geometry import Pose
from ltlfleet.io.scenario import load_scenario
from ltlfleet.planning import optimal_plan
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import AgentContext, Decision, Observation, load_strategy
from ltlfleet.sim.sensing import Detections
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.world.scenario import Scenario, scenario_from_dict
from support.drivable_grids import random_grid_scenario

ROOT = Path(__file__).resolve().parents[2]
NONE = Detections((), ())


def _left_plan(res: Any) -> list[str]:
    return [e.detail for e in res.events if e.kind == "deviation" and "left the plan" in e.detail]


@pytest.mark.parametrize("strategy", ["nominal", "comm-free", "local-comm"])
def test_the_issue_3x3_example_never_enters_the_forbidden_cell(strategy: str) -> None:
    """``<> R5 && [] !R2`` from R1 heading 0 on an 8-connected 3x3 grid: was R1, R2."""
    sc = scenario_from_dict({
        "workspace": {"grid": {"rows": 3, "cols": 3, "cell_m": 1.0}},
        "robots": [{"name": "r0", "start": {"x_m": 0.5, "y_m": 0.5, "theta_rad": 0.0},
                    "task": "<> R5 && [] !R2"}],
        "connectivity": 8, "duration_s": 15, "strategy": strategy,
    })  # fmt: skip
    res = run_scenario(sc)
    assert res.stats[0].trap_entries == 0
    assert "R2" not in dict(res.stats[0].visits)
    assert dict(res.stats[0].visits).get("R5", 0) >= 1


@pytest.mark.parametrize("connectivity", [4, 8])
def test_nominal_on_random_grids_never_traps_nor_leaves_the_plan(connectivity: int) -> None:
    """Seeded random grids, tasks with forbidden and trigger atoms, random headings."""
    robots_with_cycle = 0
    seeds = range(10 * connectivity, 10 * connectivity + 8)
    for seed in seeds:
        sc = random_grid_scenario(seed, max_side=6, connectivity=connectivity)
        res = run_scenario(sc, duration_s=45.0)
        assert res.stats[0].trap_entries == 0, (seed, sc.robots[0].task)
        assert not _left_plan(res), (seed, _left_plan(res))
        assert not [e for e in res.events if e.kind in ("task_lost", "hold", "recovery")]
        robots_with_cycle += res.stats[0].plan_laps >= 1
    assert robots_with_cycle >= len(seeds) // 2  # they do get on with their tasks


def test_a_cut_back_into_the_trigger_region_is_a_deviation_that_stops_the_robot() -> None:
    """Pushed back into ``a`` right after leaving it (``[](a -> X(!a U b))``): the entry is
    a deviation that left the plan, the task is lost, the robot stops and says so once."""
    sc = scenario_from_dict({
        "workspace": {"grid": {"rows": 1, "cols": 4, "cell_m": 1.0},
                      "labels": {"a": ["R1"], "b": ["R4"]}},
        "robots": [{"name": "r0", "start": {"x_m": 0.5, "y_m": 0.5},
                    "task": "[]<> a && [](a -> X(!a U b))"}],
    })  # fmt: skip
    ctx = prepare(sc).contexts[0]
    ag = Agent(ctx, load_strategy("nominal")(ctx), InProcessBus(), optimal_plan(ctx.task, 0),
               Pose(0.5, 0.5))  # fmt: skip
    ag.step(0.0, Pose(1.1, 0.5, 0.0), NONE)  # R2, on the plan
    back = ag.step(0.1, Pose(0.95, 0.5, 0.0), NONE)  # back into R1 = a again
    kinds = [e.kind for e in back.events]
    assert "deviation" in kinds and "task_lost" in kinds
    assert "left the plan" in next(e.detail for e in back.events if e.kind == "deviation")
    assert back.command == Command()
    again = ag.step(0.2, Pose(0.95, 0.5, 0.0), NONE)
    assert again.command == Command() and "task_lost" not in [e.kind for e in again.events]


def _rooms() -> Scenario:
    return load_scenario(ROOT / "examples" / "rooms_polygons.yaml")


def test_a_robot_in_the_blocked_hall_recovers_to_a_free_region_and_replans() -> None:
    """rooms_polygons.yaml: the pillar blocks the hall; a robot found there (the old exit 3)
    gets a ``recovery`` event, drives to the nearest free region that keeps its task
    satisfiable, and replans there; the run goes on."""
    sc = _rooms()
    ctx = prepare(sc).contexts[0]
    ws = ctx.workspace
    hall, corridor, bay = (ws.names.index(n) for n in ("hall", "corridor", "bay"))
    ag = Agent(ctx, load_strategy("nominal")(ctx), InProcessBus(),
               optimal_plan(ctx.task, corridor), Pose(1.0, 2.5))  # fmt: skip
    pose = Pose(3.0, 3.3, 1.0)  # pushed into the hall, near the corridor
    first = ag.step(0.0, pose, NONE)
    rec = [e.detail for e in first.events if e.kind == "recovery"]
    assert rec and "blocked hall" in rec[0] and "corridor" in rec[0]
    for k in range(1, 200):  # drive it with its own commands (unicycle, no obstacles near)
        from ltlfleet.dynamics import step_unicycle

        pose = step_unicycle(pose, ag.last_command, dt_s=ctx.dt_s, params=ctx.bounds)
        out = ag.step(0.1 * k, pose, NONE)
        if out.replanned or any(e.kind == "replan" for e in out.events):
            break
    else:
        raise AssertionError("never recovered")
    assert ws.region_index_at(pose.point) == corridor and ag.plan.prefix[0] == corridor
    assert bay != hall  # (the bay is reached through the corridor, never the hall)


def test_off_the_map_recovers_too() -> None:
    sc = _rooms()
    ctx = prepare(sc).contexts[0]
    ag = Agent(ctx, load_strategy("nominal")(ctx), InProcessBus(),
               optimal_plan(ctx.task, 0), Pose(1.0, 2.5))  # fmt: skip
    out = ag.step(0.0, Pose(-0.3, 2.5, 3.1), NONE)
    rec = [e.detail for e in out.events if e.kind == "recovery"]
    assert rec and rec[0] == "outside every region: recovering to corridor"
    assert out.command.w_radps != 0.0  # turning back towards it


@dataclass(frozen=True, slots=True)
class Infeasible:
    channels: tuple[str, ...] = ()

    def initial_memory(self) -> None:
        return None

    def decide(self, ctx: AgentContext, obs: Observation, memory: None) -> Decision[None]:
        raise InfeasibleTaskError("robot r0: no accepting run — for the test")


def test_a_strategy_finding_no_run_stops_the_robot_instead_of_aborting() -> None:
    sc = _rooms()
    ctx = prepare(sc).contexts[0]
    ag = Agent(ctx, Infeasible(), InProcessBus(), optimal_plan(ctx.task, 0), Pose(1.0, 2.5))
    outs = [ag.step(0.1 * k, Pose(1.0, 2.5), NONE) for k in range(3)]
    assert all(o.command == Command() for o in outs)
    holds = [e for o in outs for e in o.events if e.kind == "hold"]
    assert len(holds) == 1 and "for the test" in holds[0].detail


@dataclass(frozen=True, slots=True)
class Ram:
    """Drives straight ahead whatever happens (a robot pushed along, or a broken planner)."""

    channels: tuple[str, ...] = ()

    def initial_memory(self) -> None:
        return None

    def decide(self, ctx: AgentContext, obs: Observation, memory: None) -> Decision[None]:
        return Decision(Command(0.35, 0.0), None)


def test_a_lost_robot_stops_while_the_others_go_on() -> None:
    """Driven into its forbidden cell, a robot stops for good with one ``task_lost`` event;
    the other robot completes its cycles. The shield is off: it would stop the ram at the
    border of R2 (its trap rule), and this test is about what happens after an entry
    (pushed by hand, or with the shield disabled); tests/runtime/test_shield_episodes.py
    covers the shield keeping robots out of trap regions."""
    sc = scenario_from_dict({
        "workspace": {"grid": {"rows": 3, "cols": 4, "cell_m": 1.0}},
        "robots": [
            {"name": "lost", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R5 && [] !R2"},
            {"name": "other", "start": {"x_m": 0.5, "y_m": 2.5}, "task": "[]<> R11 && []<> R12"},
        ],
        "duration_s": 60, "strategy": "nominal", "shield": {"enabled": False},
    })  # fmt: skip
    prep = prepare(sc)
    from dataclasses import replace

    prep = replace(prep, strategies=(Ram(), *prep.strategies[1:]))
    res = run_scenario(sc, prepared=prep)
    lost = [e for e in res.events if e.robot == "lost" and e.kind == "task_lost"]
    assert len(lost) == 1 and "R2" in lost[0].detail
    assert res.stats[0].trap_entries == 1
    after = res.trace.times_s > lost[0].time_s + 1e-9
    assert (res.trace.robots[after, 0, 3] == 0.0).all()  # stopped for good
    assert res.stats[1].plan_laps >= 2 and res.stats[1].trap_entries == 0


def test_after_a_handback_next_to_a_trap_no_diagonal_cuts_into_it() -> None:
    """8-connected 3x3, ``[] !R5``: a person drives the robot up to R4's corner by R5 and
    hands it back; the autonomous controller goes round (was: trap entry into R5)."""
    sc = scenario_from_dict({
        "workspace": {"grid": {"rows": 3, "cols": 3, "cell_m": 1.0}},
        "robots": [{"name": "r0", "start": {"x_m": 0.5, "y_m": 0.5, "theta_rad": 1.29},
                    "task": "[]<> R9 && []<> R1 && [] !R5"}],
        "human_inputs": [{"robot": "r0", "source": "scripted", "start_s": 0.0, "entries": [
            {"time_s": 0.0, "robot": "r0", "v_mps": 0.25, "w_radps": 0.0},
            {"time_s": 5.6, "robot": "r0", "takeover": False}]}],
        "connectivity": 8, "duration_s": 60, "strategy": "nominal",
    })  # fmt: skip
    res = run_scenario(sc)
    assert [e.kind for e in res.events][:2] == ["takeover", "handback"]
    assert res.stats[0].trap_entries == 0 and "R5" not in dict(res.stats[0].visits)
    assert res.stats[0].suffix_cycles >= 1
