"""The public API is pinned: removing or renaming a name is a breaking change."""

import subprocess
import sys

import ltlfleet

PINNED = {
    "Buchi", "Bus", "Formula", "FormatError", "InProcessBus", "InfeasibleTaskError",
    "LtlSyntaxError", "LtlfleetError", "Plan", "Scenario", "ScenarioError", "Task",
    "TransitionSystem", "Workspace", "ZenohBus", "ZenohSettings", "build_report",
    "compile_task", "grid_workspace", "load_scenario", "nnf", "optimal_plan", "parse",
    "parse_hoa", "plan_robots", "run_distributed", "run_scenario", "scenario_from_dict",
    "simplify", "to_dot", "to_hoa", "to_spot", "transition_system", "translate",
    "with_obstacles",
}


def test_every_pinned_name_resolves() -> None:
    assert set(ltlfleet.__all__) == PINNED | {"__version__"}
    for name in PINNED:
        assert getattr(ltlfleet, name) is not None, name


def test_import_is_lazy_and_quiet() -> None:
    code = (
        "import sys, ltlfleet; "
        "heavy = [m for m in ('casadi', 'zenoh', 'matplotlib', 'scipy', 'osqp', 'pyrvo') "
        "if m in sys.modules]; "
        "print(heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert out.stderr == ""


def test_end_to_end_from_text() -> None:
    nba = ltlfleet.translate(ltlfleet.parse("[]<> R8 && []<> R20"))
    assert nba.num_states == 3
    assert "acc-name: Buchi" in ltlfleet.to_hoa(nba)
