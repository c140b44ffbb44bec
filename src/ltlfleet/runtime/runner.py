"""The in-process runner: every agent and the simulated world in one loop.

The tick itself (geometry, metrics, trace, stepping the world) is the one loop of
:mod:`ltlfleet.runtime.tick_loop`; this module's :class:`AgentSource` gives it the
commands: every agent drains its inbox, then every agent steps on its own detections
(and the human command, if a human input source drives it).

Deterministic: agents, people and bus deliveries are processed in a fixed order, and
all randomness comes from generators seeded from the run's seed, so the same inputs
give the same :class:`RunResult` (and report) byte for byte.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point
from ltlfleet.planning import Plan
from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.runtime.strategies import AgentContext, HumanInputSource, HumanView, Strategy
from ltlfleet.runtime.tick_hook import TickHook
from ltlfleet.runtime.tick_loop import RunResult, SourceTotals, TickCommands, Trace, run_ticks
from ltlfleet.sim.collisions import StepGeometry
from ltlfleet.sim.sensing import Detections
from ltlfleet.sim.world import SimModel, WorldState, initial_world
from ltlfleet.transport.bus import Bus, InProcessBus

__all__ = ["AgentSource", "RunResult", "Trace", "run"]


@dataclass(frozen=True, slots=True, eq=False)
class AgentSource:
    """The in-process command source: the agents themselves, stepped in robot order."""

    agent_list: tuple[Agent, ...]
    human_sources: Mapping[int, HumanInputSource]

    @property
    def agents(self) -> Sequence[Agent]:
        return self.agent_list

    @property
    def accepts_changes(self) -> bool:
        return True

    def _human_view(self, i: int, t: float, world: WorldState) -> HumanView:
        agent = self.agent_list[i]
        rxy, pxy = world.robot_xy(), world.person_xy()
        return HumanView(
            t,
            world.robots[i].pose,
            tuple(Point(float(x), float(y)) for x, y in pxy),
            tuple(Point(float(x), float(y)) for j, (x, y) in enumerate(rxy) if j != i),
            agent.ctx.task.trap_regions(agent.buchi),
        )

    def commands(
        self, k: int, t: float, model: SimModel, world: WorldState, geo: StepGeometry,
        detections: Sequence[Detections],
    ) -> TickCommands:  # fmt: skip
        for agent in self.agent_list:
            agent.receive()
        commands: list[Command] = []
        human: list[bool] = []
        events: list[TimedEvent] = []
        for i, agent in enumerate(self.agent_list):
            src = self.human_sources.get(i)
            human_cmd = None if src is None else src.poll(self._human_view(i, t, world))
            out = agent.step(t, world.robots[i].pose, detections[i], human_cmd)
            commands.append(out.command)
            human.append(out.human_driven)
            events += out.events
        return TickCommands(tuple(commands), tuple(human), tuple(events))

    def after_step(self, k: int) -> None:
        return None

    def totals(self) -> SourceTotals:
        a = self.agent_list
        return SourceTotals(tuple(x.laps for x in a), tuple(x.replans for x in a),
                            tuple(x.plan for x in a))  # fmt: skip


def run(
    model: SimModel,
    contexts: Sequence[AgentContext],
    plans: Sequence[Plan],
    strategies: Sequence[Strategy[object]],
    *,
    duration_s: float,
    seed: int,
    strategy_names: Sequence[str] = (),
    human_sources: Mapping[int, HumanInputSource] | None = None,
    person_rngs: Sequence[np.random.Generator] | None = None,
    bus: Bus | None = None,
    on_tick: Callable[[float], None] | None = None,
    initial_events: Sequence[TimedEvent] = (),
    before_tick: TickHook | None = None,
) -> RunResult:
    """Simulate ``duration_s`` seconds; ``strategies[i]`` drives robot ``i``.

    ``before_tick`` (:mod:`ltlfleet.runtime.tick_hook`) is called at the start of every
    tick, the final one included; it may pace the run and change the model and world.
    """
    n = len(model.robots)
    if not (len(contexts) == len(plans) == len(strategies) == n):
        raise ValueError("one context, plan and strategy per robot")
    rng = np.random.default_rng(seed)
    if person_rngs is None:
        person_rngs = [np.random.default_rng([seed, k]) for k in range(len(model.people))]
    the_bus: Bus = InProcessBus() if bus is None else bus
    agents = tuple(
        Agent(ctx, strat, the_bus, plan, rm.start)
        for ctx, strat, plan, rm in zip(contexts, strategies, plans, model.robots, strict=True)
    )
    world = initial_world(model, rng)
    try:
        return run_ticks(
            model, world, AgentSource(agents, dict(human_sources or {})),
            steps=max(0, round(duration_s / model.dt_s)), rng=rng, person_rngs=person_rngs,
            plans=plans, seed=seed, strategy_names=strategy_names,
            initial_events=initial_events, before_tick=before_tick, on_tick=on_tick,
        )  # fmt: skip
    finally:
        if bus is None:
            the_bus.close()
