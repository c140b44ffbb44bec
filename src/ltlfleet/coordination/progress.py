"""The priority quantity of ``local-comm``: the remaining cost of the robot's own plan.

The priority rule needs a number that a robot keeping its plan drives *down* with every
region it enters, so that the robot on top of a conflict can only climb further up
until it makes task progress. The potential V_P (metres from the robot's product state
to the nearest self-reachable accepting state) is not such a number: the optimal plan
minimises ``prefix + gamma * suffix`` and may head for a farther accepting state with a
shorter cycle, and V_P then rises on the way (1x14 grid, ``GF a && GF b``, a on
R3/R13, b on R1/R14, start R6: V_P along the optimal prefix is 5, 6, 6, 5, ...;
``tests/coordination/test_progress.py`` keeps this counterexample).

:func:`remaining_plan_cost_m` is the cost, along the plan the robot follows, from the
route region it last reached to the plan's next visit of its accepting region
``suffix[0]`` (the end of the prefix, then the end of every lap of the cycle, which
``start_progress`` rotates to end there). Every move has a positive cost, so
entering the next region of the route lowers it by exactly that move's cost; it rises
only when the robot reaches the accepting visit (progress on its task: it jumps to the
length of the next lap) or installs a new plan (which a robot keeping its plan does not).
"""

from __future__ import annotations

from ltlfleet.control.nominal import PlanProgress
from ltlfleet.world import TransitionSystem

__all__ = ["remaining_plan_cost_m", "route_to_acceptance"]


def route_to_acceptance(progress: PlanProgress) -> tuple[int, ...]:
    """The route regions from the current target up to the next accepting visit."""
    if progress.stays:
        return ()
    if not progress.in_suffix:
        return progress.prefix[progress.index :]
    return progress.cycle[progress.index :]


def remaining_plan_cost_m(progress: PlanProgress, ts: TransitionSystem) -> float:
    """Metres along the plan from ``progress.last`` to its next accepting visit.

    0 when the plan asks the robot to stay where it is (a one-region cycle it stands in).
    """
    route = route_to_acceptance(progress)
    return ts.path_cost((progress.last, *route)) if route else 0.0
