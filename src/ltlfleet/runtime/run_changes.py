"""Changes at run time: a robot's new task, a newly discovered static obstacle.

The one place where a running robot is given a new task (:func:`change_task`: the live
web view uses it, and so will the ROS 2 bridge) or learns that cells are blocked
(:func:`set_blocked`). Both replan from the robot's current region and install the new
plan in its :class:`~ltlfleet.runtime.agent.Agent`; both validate first and change
nothing when the change cannot be made (a formula that does not parse, a task with no
accepting run from here), so the robot keeps its task.

The simulator's ground truth (regions, Büchi sets, trap entries, collision checks) must
follow: :func:`synced_model` gives the :class:`~ltlfleet.sim.world.SimModel` and
:class:`~ltlfleet.sim.world.WorldState` that match the agents, to be returned from the
runner's ``before_tick`` hook (:mod:`ltlfleet.runtime.tick_hook`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from ltlfleet.geometry import Pose
from ltlfleet.planning import Plan, Task, compile_text, optimal_plan
from ltlfleet.planning.product import with_obstacles
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.strategies.mixed_initiative import MicMemory, MixedInitiative
from ltlfleet.sim.world import SimModel, WorldState
from ltlfleet.world import TransitionSystem, Workspace

__all__ = ["change_task", "compile_ltl", "install_plan", "set_blocked", "synced_model"]


def compile_ltl(ts: TransitionSystem, ltl: str) -> Task:
    """Parse, translate and compile ``ltl`` on ``ts`` (its drivable moves, as every task is);
    LtlSyntaxError (with its column)."""
    return compile_text(ts, ltl)


def _fresh_memory(agent: Agent) -> Any:
    """The strategy's memory for a new plan: the inner strategy starts afresh; a takeover
    in progress (the mixed-initiative wrapper's clock) carries on."""
    strat, mem = agent.strategy, agent.memory
    if isinstance(strat, MixedInitiative) and isinstance(mem, MicMemory):
        return replace(mem, inner=strat.inner.initial_memory())
    return strat.initial_memory()


def install_plan(agent: Agent, task: Task, buchi: frozenset[int], plan: Plan, **ctx: Any) -> None:
    """Make ``agent`` follow ``plan`` for ``task`` from its current region and ``buchi``.

    ``ctx`` replaces other fields of its context (``workspace``, ``ts``). Counts a replan.
    """
    agent.ctx = replace(agent.ctx, task=task, **ctx)
    agent.buchi = buchi
    agent.set_plan(plan)  # laps, progress, the route's Büchi set, the replan count
    agent.memory = _fresh_memory(agent)


def _region(agent: Agent, pose: Pose | None) -> int:
    if pose is not None:
        # The agent tracks its region when it steps, so between ticks it may be one tick
        # behind the world; catch up first so agent and simulator agree on region and set.
        agent._track(pose)
    if agent.region is None:
        raise ValueError(f"robot {agent.ctx.name} is outside every region")
    return agent.region


def change_task(agent: Agent, ltl: str, *, pose: Pose | None = None) -> Plan:
    """Change a robot's task at run time: replan from its current region with the new automaton.

    The new automaton starts afresh in the robot's current region (its Büchi set is the
    initial set after reading that region's label); the workspace, with any cells blocked
    so far, stays. Raises LtlSyntaxError (with the column) for a formula that does not
    parse and InfeasibleTaskError (with the reason) when it has no accepting run from
    here; the agent is unchanged then. ``pose``: the robot's pose now, if it moved since
    the agent last stepped. Returns the new plan.
    """
    region = _region(agent, pose)
    task = compile_ltl(agent.ctx.ts, ltl)
    buchi = task.initial_buchi(region)
    plan = optimal_plan(task, region, buchi, gamma=agent.ctx.gamma, robot=agent.ctx.name)
    install_plan(agent, task, buchi, plan)
    return plan


def set_blocked(
    agents: Sequence[Agent],
    base_ws: Workspace,
    base_tasks: Sequence[Task],
    blocked: frozenset[int],
    *,
    poses: Sequence[Pose] | None = None,
) -> tuple[Plan, ...]:
    """Make ``blocked`` (region indices) the cells blocked at run time, for the whole team.

    A newly discovered static obstacle: ``base_ws`` and ``base_tasks[i]`` are the
    workspace and robot i's task without run-time blocks (unblocking is setting a
    smaller set). Every robot keeps its Büchi set and replans from its current region.
    All or nothing: ValueError when a robot is in a newly blocked cell, and
    InfeasibleTaskError (with the reason) when some robot has no accepting run avoiding
    the cells; no agent is changed then. Returns the new plans, in robot order.
    """
    ws = Workspace(
        base_ws.regions, base_ws.obstacles, base_ws.bounds, base_ws.blocked | blocked, base_ws.grid
    )
    staged = []
    for i, agent in enumerate(agents):
        region = _region(agent, None if poses is None else poses[i])
        if region in blocked - base_ws.blocked:
            raise ValueError(f"robot {agent.ctx.name} is in {base_ws.regions[region].name}")
        task = with_obstacles(base_tasks[i], blocked)
        buchi = agent.buchi
        plan = optimal_plan(task, region, buchi, gamma=agent.ctx.gamma, robot=agent.ctx.name)
        staged.append((task, buchi, plan))
    for agent, (task, buchi, plan) in zip(agents, staged, strict=True):
        install_plan(agent, task, buchi, plan, workspace=ws, ts=task.ts)
    return tuple(plan for _, _, plan in staged)


def synced_model(
    model: SimModel, world: WorldState, agents: Sequence[Agent]
) -> tuple[SimModel, WorldState]:
    """The simulator's model and world with the agents' tasks, Büchi sets and workspace."""
    robots = tuple(
        rm if rm.task is a.ctx.task else replace(rm, task=a.ctx.task)
        for rm, a in zip(model.robots, agents, strict=True)
    )
    states = tuple(
        rs if rs.buchi == a.buchi else replace(rs, buchi=a.buchi)
        for rs, a in zip(world.robots, agents, strict=True)
    )
    ws = agents[0].ctx.workspace if agents else model.workspace
    return replace(model, workspace=ws, robots=robots), replace(world, robots=states)
