"""Plans for the robots of a scenario: translate each task, compile it, plan from the start.

Robots with the same task text share one compiled :class:`Task` (same transition system).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ltlfleet.automata import Buchi
from ltlfleet.automata.translate import translate
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets
from ltlfleet.logic import parse
from ltlfleet.planning.drivable import compile_drivable
from ltlfleet.planning.plan import Plan
from ltlfleet.planning.product import Task, exclusive_regions
from ltlfleet.planning.replan import optimal_plan
from ltlfleet.world.scenario import Scenario
from ltlfleet.world.transition_system import TransitionSystem


@dataclass(frozen=True, slots=True)
class RobotPlan:
    """One robot's compiled task, start, first Büchi set and optimal plan."""

    robot: str
    task: Task
    start_region: int
    buchi: frozenset[int]
    plan: Plan

    @property
    def trap_regions(self) -> frozenset[int]:
        """Regions this robot must never enter from its start Büchi set."""
        return self.task.trap_regions(self.buchi)


def task_automaton(ts: TransitionSystem, text: str, *, budgets: Budgets = DEFAULT_BUDGETS) -> Buchi:
    """The Büchi automaton of a task given as text, read in the workspace of ``ts``.

    Region names and labels are atoms even when they start with F, G or X; the region
    names form one exclusive group (a robot is in one region at a time). Raises
    LtlSyntaxError (with its column) for a malformed formula.
    """
    atoms = frozenset(a for label in ts.labels for a in label) | frozenset(ts.names)
    return translate(parse(text, atoms=atoms), exclusive=[exclusive_regions(ts)], budgets=budgets)


def compile_text(
    ts: TransitionSystem, text: str, *, budgets: Budgets = DEFAULT_BUDGETS, what: str = ""
) -> Task:
    """A task given as text compiled on ``ts`` with its drivable moves (run-time changes)."""
    return compile_drivable(ts, task_automaton(ts, text, budgets=budgets), budgets=budgets,
                            what=what)  # fmt: skip


def robot_automaton(scenario: Scenario, robot: int) -> Buchi:
    """The Büchi automaton of a robot's task, as planning and the runtime should build it.

    The task is parsed with the scenario's declared atoms (regions and labels are atoms
    even when they start with F, G or X), translated with the region names as one
    exclusive group (a robot is in one region at a time, so the alphabet has
    ``regions + 1`` letters for the region atoms, not ``2**regions``) and within the
    scenario's budgets.
    """
    ts = scenario.transition_system()
    return translate(
        scenario.task_formula(robot),
        exclusive=[exclusive_regions(ts)],
        budgets=scenario.limits(),
    )


def compile_robot_tasks(scenario: Scenario) -> tuple[Task, ...]:
    """One compiled task per robot, in order (shared between identical task texts)."""
    ts = scenario.transition_system()
    by_text: dict[str, Task] = {}
    out = []
    for i, robot in enumerate(scenario.robots):
        if robot.task not in by_text:
            nba = robot_automaton(scenario, i)
            by_text[robot.task] = compile_drivable(
                ts, nba, budgets=scenario.limits(), what=f"product of robot {robot.name}"
            )
        out.append(by_text[robot.task])
    return tuple(out)


def plan_robots(scenario: Scenario, robots: Sequence[str] | None = None) -> tuple[RobotPlan, ...]:
    """Optimal plans (gamma from the scenario) for the named robots, or all of them.

    Raises InfeasibleTaskError naming the robot if a task has no accepting run.
    """
    names = [r.name for r in scenario.robots] if robots is None else list(robots)
    for n in names:
        scenario.robot(n)  # ScenarioError for an unknown name
    tasks = compile_robot_tasks(scenario)
    out = []
    for i, robot in enumerate(scenario.robots):
        if robot.name not in names:
            continue
        task = tasks[i]
        start = scenario.start_region(i)
        buchi = task.initial_buchi(start)
        plan = optimal_plan(task, start, buchi, gamma=scenario.gamma, robot=robot.name)
        out.append(RobotPlan(robot.name, task, start, buchi, plan))
    return tuple(out)
