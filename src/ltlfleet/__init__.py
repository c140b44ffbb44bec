"""ltlfleet: planning and reactive control of multi-robot teams under LTL tasks.

The public API, from LTL text to a simulated run::

    >>> import ltlfleet
    >>> nba = ltlfleet.translate(ltlfleet.parse("[]<> R8 && []<> R20"))
    >>> nba.num_states
    3

and, for a scenario file, ``ltlfleet.load_scenario(path)``, ``ltlfleet.plan_robots(sc)``
and ``ltlfleet.run_scenario(sc)``. Names are imported lazily, so ``import ltlfleet``
stays cheap and optional dependencies (CasADi, Zenoh) load only when used.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# public name -> module that defines it
_EXPORTS: dict[str, str] = {
    # errors
    "LtlfleetError": "ltlfleet.errors",
    "LtlSyntaxError": "ltlfleet.errors",
    "ScenarioError": "ltlfleet.errors",
    "InfeasibleTaskError": "ltlfleet.errors",
    "FormatError": "ltlfleet.errors",
    # LTL syntax
    "Formula": "ltlfleet.logic",
    "parse": "ltlfleet.logic",
    "to_spot": "ltlfleet.logic",
    "nnf": "ltlfleet.logic",
    "simplify": "ltlfleet.logic",
    # automata
    "Buchi": "ltlfleet.automata",
    "translate": "ltlfleet.automata",
    "to_hoa": "ltlfleet.automata",
    "parse_hoa": "ltlfleet.automata",
    "to_dot": "ltlfleet.automata",
    # world and scenarios
    "Scenario": "ltlfleet.world",
    "scenario_from_dict": "ltlfleet.world",
    "Workspace": "ltlfleet.world",
    "grid_workspace": "ltlfleet.world",
    "TransitionSystem": "ltlfleet.world",
    "transition_system": "ltlfleet.world",
    "load_scenario": "ltlfleet.io.scenario",
    # planning
    "Task": "ltlfleet.planning",
    "Plan": "ltlfleet.planning",
    "compile_task": "ltlfleet.planning",
    "optimal_plan": "ltlfleet.planning",
    "with_obstacles": "ltlfleet.planning",
    "plan_robots": "ltlfleet.planning",
    # running
    "run_scenario": "ltlfleet.runtime.setup",
    "build_report": "ltlfleet.io.report",
    "run_distributed": "ltlfleet.runtime.distributed",
    "Bus": "ltlfleet.transport.bus",
    "InProcessBus": "ltlfleet.transport.bus",
    "ZenohBus": "ltlfleet.transport.zenoh_bus",
    "ZenohSettings": "ltlfleet.transport.zenoh_bus",
}

__all__ = ["__version__", *sorted(_EXPORTS)]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'ltlfleet' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__

