"""Run-time changes: a new task from the current region, cells blocked for plans and collisions."""

from __future__ import annotations

import numpy as np
import pytest

from ltlfleet.dynamics import Command
from ltlfleet.errors import InfeasibleTaskError, LtlSyntaxError
from ltlfleet.geometry import Pose
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.remote_input import RemoteInput, with_remote_inputs
from ltlfleet.runtime.run_changes import change_task, set_blocked, synced_model
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import HumanView
from ltlfleet.runtime.strategies.mixed_initiative import MixedInitiative
from ltlfleet.runtime.tick_hook import TickState
from ltlfleet.sim.collisions import obstacle_field
from support.live import live_scenario


def _agent(i: int = 0) -> tuple[Agent, object]:
    sc = live_scenario()
    prep = prepare(sc)
    from ltlfleet.transport.bus import InProcessBus

    rm = prep.model.robots[i]
    agent = Agent(prep.contexts[i], prep.strategies[i], InProcessBus(), prep.plans[i], rm.start)
    return agent, prep


def test_change_task_replans_from_the_current_region_with_the_new_automaton() -> None:
    agent, _ = _agent()
    plan = change_task(agent, "[]<> R6 && []<> R30")
    names = agent.ctx.workspace.names
    visited = {names[r] for r in plan.prefix + plan.suffix}
    assert {"R6", "R30"} <= visited and plan.start == agent.region
    assert agent.plan is plan and agent.replans == 1
    assert agent.buchi == agent.ctx.task.initial_buchi(agent.region)


@pytest.mark.parametrize("bad", ["[]<> (R6 &&", "[]<> R99", "[] R1 && [] R2"])
def test_a_bad_task_changes_nothing(bad: str) -> None:
    agent, _ = _agent()
    task, plan, buchi = agent.ctx.task, agent.plan, agent.buchi
    with pytest.raises((LtlSyntaxError, InfeasibleTaskError)) as info:
        change_task(agent, bad)
    if isinstance(info.value, LtlSyntaxError):
        assert info.value.column >= 1
    assert agent.ctx.task is task and agent.plan is plan and agent.buchi == buchi


def test_blocked_cells_are_avoided_by_every_plan_on_seeded_random_blocks() -> None:
    rng = np.random.default_rng(16)
    for _ in range(20):
        agent0, prep = _agent(0)
        from ltlfleet.transport.bus import InProcessBus

        agent1 = Agent(prep.contexts[1], prep.strategies[1], InProcessBus(), prep.plans[1],
                       prep.model.robots[1].start)  # fmt: skip
        agents = [agent0, agent1]
        ws = prep.model.workspace
        starts = {a.region for a in agents}
        wanted = {ws.index_of(n) for n in ("R8", "R20", "R17", "R27")}
        free = [k for k in range(len(ws.regions)) if k not in starts | wanted]
        blocked = frozenset(int(k) for k in rng.choice(free, size=3, replace=False))
        try:
            plans = set_blocked(agents, ws, [c.task for c in prep.contexts], blocked)
        except InfeasibleTaskError:
            continue
        for a, plan in zip(agents, plans, strict=True):
            assert blocked.isdisjoint(plan.prefix + plan.suffix)
            assert a.ctx.workspace.blocked >= blocked and a.ctx.ts.blocked >= blocked
        model, _ = synced_model(prep.model, _world(prep), agents)
        field = obstacle_field(model.workspace)
        for k in blocked:  # the collision checks see the cell as an obstacle
            c = ws.regions[k].centre
            assert field.distances(np.array([[c.x_m, c.y_m]]))[0] <= 0.0


def _world(prep: object) -> object:
    from ltlfleet.sim.world import initial_world

    return initial_world(prep.model, np.random.default_rng(0))  # type: ignore[attr-defined]


def test_blocking_the_cell_a_robot_is_in_is_refused_and_changes_nothing() -> None:
    agent, prep = _agent()
    ws = prep.model.workspace
    plan = agent.plan
    with pytest.raises(ValueError, match="rosie0 is in R1"):
        set_blocked([agent], ws, [prep.contexts[0].task], frozenset({ws.index_of("R1")}))
    assert agent.plan is plan and not agent.ctx.workspace.blocked


def test_unblocking_restores_the_shorter_plan() -> None:
    agent, prep = _agent()
    ws = prep.model.workspace
    base = [prep.contexts[0].task]
    first = agent.plan
    on_path = next(r for r in first.prefix[1:] + first.suffix if r != agent.region)
    detour = set_blocked([agent], ws, base, frozenset({on_path}))[0]
    assert on_path not in detour.prefix + detour.suffix and detour.cost >= first.cost
    again = set_blocked([agent], ws, base, frozenset())[0]
    assert again.cost == pytest.approx(first.cost)
    assert not agent.ctx.workspace.blocked


def test_remote_input_engaged_yields_its_command_else_defers() -> None:
    class Fallback:
        def poll(self, view: HumanView) -> Command | None:
            return Command(0.1, 0.0)

    src = RemoteInput(Fallback())
    view = HumanView(0.0, Pose(0, 0, 0), (), (), frozenset())
    assert src.poll(view) == Command(0.1, 0.0)
    src.engaged = True
    assert src.poll(view) is None
    src.command = Command(0.0, 0.5)
    assert src.poll(view) == Command(0.0, 0.5)


def test_with_remote_inputs_wraps_every_robot_and_changes_no_autonomous_run() -> None:
    sc = live_scenario(duration_s=20)
    prep = prepare(sc)
    live, remote = with_remote_inputs(prep)
    assert sorted(remote) == [0, 1]
    assert all(isinstance(s, MixedInitiative) for s in live.strategies)
    a = run_scenario(sc, prepared=prep)
    b = run_scenario(sc, prepared=live)
    np.testing.assert_array_equal(a.trace.robots, b.trace.robots)


def test_before_tick_sees_every_tick_and_a_task_change_reaches_the_simulator() -> None:
    sc = live_scenario(duration_s=60)
    prep = prepare(sc)
    seen: list[int] = []

    def hook(state: TickState) -> object:
        seen.append(state.step)
        if state.step == 50:
            change_task(state.agents[0], "[]<> R6 && []<> R12", pose=state.world.robots[0].pose)
            return synced_model(state.model, state.world, state.agents)
        return None

    result = run_scenario(sc, prepared=prep, before_tick=hook)  # type: ignore[arg-type]
    assert seen == list(range(601))
    ws = prep.model.workspace
    word = result.stats[0].visit_word
    assert {ws.index_of("R6"), ws.index_of("R12")} <= set(word)
    assert ws.index_of("R20") not in word  # the old task's second target, never reached
    assert result.stats[0].satisfied  # judged by the new task (metrics were retasked)
    assert result.model.robots[0].task is not prep.model.robots[0].task
