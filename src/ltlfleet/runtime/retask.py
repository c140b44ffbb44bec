"""Change a running robot's task: replan from its current region with the new automaton.

:func:`change_task` is the library function a run-time task change goes through (the
ROS 2 agent node's ``/<robot>/task`` topic uses it). It validates before it changes
anything: a formula that does not parse raises LtlSyntaxError (with its column), one
with no accepting run from the robot's region raises InfeasibleTaskError (with the
reason), and the agent keeps its task, plan and memory then.
"""

from __future__ import annotations

from dataclasses import replace

from ltlfleet.automata.translate import translate
from ltlfleet.control.nominal import start_progress
from ltlfleet.logic import parse
from ltlfleet.planning import Plan, compile_task, optimal_plan
from ltlfleet.runtime.agent import Agent

__all__ = ["change_task"]


def change_task(agent: Agent, ltl: str) -> Plan:
    """Give ``agent`` the task ``ltl``, planned from its current region; return the plan.

    The new automaton starts in the robot's current region (its Büchi set becomes the
    initial set read on that region's label); the strategy's memory starts afresh,
    since it belonged to the old plan. Counts one replan; suffix cycles done so far
    are kept. ValueError when the robot is outside every region.
    """
    region = agent.region
    if region is None:
        raise ValueError(f"robot {agent.ctx.name} is outside every region")
    task = compile_task(agent.ctx.ts, translate(parse(ltl)))
    buchi = task.initial_buchi(region)
    plan = optimal_plan(task, region, buchi, gamma=agent.ctx.gamma, robot=agent.ctx.name)
    agent.ctx = replace(agent.ctx, task=task)
    agent.buchi = buchi
    agent.laps_done += agent.progress.laps
    agent.plan = plan
    agent.progress = start_progress(plan, region)
    agent.memory = agent.strategy.initial_memory()
    agent.replans += 1
    return plan
