"""The agent: neighbours-only messages, one tick late; replans restart the progress."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import optimal_plan
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.setup import prepare
from ltlfleet.runtime.strategies import (
    AgentContext,
    Decision,
    Observation,
    Outgoing,
    load_strategy,
    load_wrapper,
)
from ltlfleet.sim.sensing import Detections, SensedDisc
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.world.scenario import scenario_from_dict


@dataclass(frozen=True, slots=True)
class Chatty:
    """Says its name every tick; remembers who it heard, per tick."""

    channels: tuple[str, ...] = ("hello",)

    def initial_memory(self) -> tuple[tuple[str, ...], ...]:
        return ()

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: tuple[tuple[str, ...], ...]
    ) -> Decision[tuple[tuple[str, ...], ...]]:
        heard = tuple(f"{m.sender}:{m.payload.decode()}" for m in obs.messages)
        return Decision(
            Command(), (*memory, heard), outgoing=(Outgoing("hello", f"{obs.time_s:g}".encode()),)
        )


def contexts() -> list[AgentContext]:
    sc = scenario_from_dict(
        {
            "workspace": {"grid": {"rows": 2, "cols": 3, "cell_m": 1.0}},
            "robots": [
                {"name": n, "start": {"x_m": x, "y_m": 0.5}, "task": "[]<> R1 && []<> R3"}
                for n, x in (("a", 0.5), ("b", 1.2), ("c", 2.5))
            ],
        }
    )
    return list(prepare(sc).contexts)


def disc(name: str, x: float) -> SensedDisc:
    return SensedDisc("robot", name, Point(x, 0.5), 0.0, 0.0, 0.15)


def test_messages_come_from_sensed_neighbours_only_and_one_tick_late() -> None:
    bus = InProcessBus()
    ctxs = contexts()
    xs = {"a": 0.5, "b": 1.2, "c": 2.5}
    agents = [
        Agent(c, Chatty(), bus, optimal_plan(c.task, c.index), Pose(xs[c.name], 0.5))
        for c in ctxs
    ]
    sensed = {  # a and b see each other; c sees b; b sees both
        "a": Detections((disc("b", 1.2),), ()),
        "b": Detections((disc("a", 0.5), disc("c", 2.5)), ()),
        "c": Detections((disc("b", 1.2),), ()),
    }
    for t in (0.0, 0.1, 0.2):
        for ag in agents:
            ag.receive()
        for ag in agents:
            ag.step(t, Pose(xs[ag.ctx.name], 0.5), sensed[ag.ctx.name])
    heard = {ag.ctx.name: ag.memory for ag in agents}
    assert heard["a"] == ((), ("b:0",), ("b:0.1",))  # never c, always one tick late
    assert heard["b"] == ((), ("a:0", "c:0"), ("a:0.1", "c:0.1"))
    assert heard["c"] == ((), ("b:0",), ("b:0.1",))
    assert bus.published == 9


def test_agent_tracks_regions_and_buchi_and_counts_laps() -> None:
    ctx = contexts()[0]
    plan = optimal_plan(ctx.task, 0)
    from ltlfleet.runtime.strategies.nominal import NominalStrategy

    ag = Agent(ctx, NominalStrategy(), InProcessBus(), plan, Pose(0.5, 0.5))
    centres = ctx.centres
    b = ctx.task.initial_buchi(0)
    for r in (1, 2, 1, 0, 1, 2):
        p = centres[r]
        ag.step(0.0, Pose(p.x_m, p.y_m), Detections((), ()))
        b = ctx.task.advance(b, r)
        assert ag.region == r and ag.buchi == b
    assert ag.laps >= 1


def test_nominal_agent_pushed_into_a_trap_keeps_going_without_crashing() -> None:
    sc = scenario_from_dict(
        {
            "workspace": {"grid": {"rows": 1, "cols": 4, "cell_m": 1.0}},
            "robots": [
                {"name": "a", "start": {"x_m": 0.5, "y_m": 0.5},
                 "task": "[] !R4 && []<> R1 && []<> R2"}
            ],
        }
    )
    ctx = prepare(sc).contexts[0]
    from ltlfleet.runtime.strategies.nominal import NominalStrategy

    ag = Agent(ctx, NominalStrategy(), InProcessBus(), optimal_plan(ctx.task, 0), Pose(0.5, 0.5))
    out = ag.step(0.0, Pose(3.5, 0.5, 0.0), Detections((), ()))  # teleported into R4
    assert ag.region == 3 and ctx.task.potential(3, ag.buchi) == float("inf")
    assert not out.replanned and ag.replans == 0
    assert abs(out.command.v_mps) <= 0.35
    # and a recoverable deviation does replan
    ag2 = Agent(ctx, NominalStrategy(), InProcessBus(), optimal_plan(ctx.task, 0), Pose(0.5, 0.5))
    out2 = ag2.step(0.0, Pose(2.5, 0.5, 0.0), Detections((), ()))  # R3: off route, not a trap
    assert out2.replanned and [e.kind for e in out2.events] == ["deviation", "replan"]


@pytest.mark.parametrize("strategy", ["nominal", "local-comm", "nominal+mic"])
def test_a_robot_in_a_trap_state_stops_and_says_so_once(strategy: str) -> None:
    """Pushed into a forbidden region the task is lost: Command(0, 0), one ``hold`` event."""
    sc = scenario_from_dict(
        {
            "workspace": {"grid": {"rows": 1, "cols": 4, "cell_m": 1.0}},
            "robots": [
                {"name": "a", "start": {"x_m": 0.5, "y_m": 0.5},
                 "task": "[] !R4 && []<> R1 && []<> R2"}
            ],
        }
    )
    ctx = prepare(sc).contexts[0]
    inner = load_strategy(strategy.removesuffix("+mic"))(ctx)
    strat = load_wrapper("mic")(inner, ctx) if strategy.endswith("+mic") else inner
    ag = Agent(ctx, strat, InProcessBus(), optimal_plan(ctx.task, 0), Pose(0.5, 0.5))
    first = ag.step(0.0, Pose(3.5, 0.5, 0.0), Detections((), ()))  # pushed into R4
    assert ctx.task.potential(3, ag.buchi) == float("inf")
    assert first.command == Command(0.0, 0.0)
    holds = [e.detail for e in first.events if e.kind == "hold"]
    assert len(holds) == 1 and "task lost in R4" in holds[0] and "trap" in holds[0]
    assert not first.replanned and ag.replans == 0
    for k in range(1, 4):  # it stays stopped, and the hold is not repeated every tick
        later = ag.step(0.1 * k, Pose(3.5 + 0.01 * k, 0.5, 0.0), Detections((), ()))
        assert later.command == Command(0.0, 0.0)
        assert not [e for e in later.events if e.kind == "hold"] and not later.replanned
