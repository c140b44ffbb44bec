"""Product automaton, optimal prefix-suffix plans, potentials, trap states, replanning (layer 3).

See docs/planning.md for the conventions (the label of the region entered, prefix[-1] ==
suffix[0], V_P, trap regions).

>>> from ltlfleet.automata.translate import translate
>>> from ltlfleet.logic import parse
>>> from ltlfleet.world import grid_workspace, transition_system
>>> ts = transition_system(grid_workspace(5, 6, 1.0, obstacle_cells=["R14"]))
>>> task = compile_task(ts, translate(parse("[]<> R8 && []<> R20 && [] !R15")))
>>> plan = optimal_plan(task, ts.index_of("R1"))
>>> plan.prefix[-1] == plan.suffix[0], plan.suffix_cost
(True, 8.0)
>>> sorted(ts.names[r] for r in task.trap_regions(task.initial_buchi(0)))
['R15']
"""

from ltlfleet.planning.drivable import compile_drivable, drivable_system
from ltlfleet.planning.explain import explain_infeasible
from ltlfleet.planning.plan import Plan
from ltlfleet.planning.product import (
    ProductGraph,
    Task,
    compile_task,
    exclusive_regions,
    with_obstacles,
)
from ltlfleet.planning.replan import PlanTable, optimal_plan, plan_table, plan_value
from ltlfleet.planning.robots import (
    RobotPlan,
    compile_robot_tasks,
    compile_text,
    plan_robots,
    task_automaton,
)
from ltlfleet.planning.traps import avoid_regions

__all__ = [
    "Plan",
    "PlanTable",
    "ProductGraph",
    "RobotPlan",
    "Task",
    "avoid_regions",
    "compile_drivable",
    "compile_robot_tasks",
    "compile_task",
    "compile_text",
    "drivable_system",
    "exclusive_regions",
    "explain_infeasible",
    "optimal_plan",
    "plan_robots",
    "plan_table",
    "plan_value",
    "task_automaton",
    "with_obstacles",
]
