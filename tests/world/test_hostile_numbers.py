"""Every number validated (finite, in range, key path named) and sizes refused by budget
before anything is built."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import yaml

from ltlfleet.errors import BudgetExceededError, ScenarioError
from ltlfleet.io.scenario import load_scenario, parse_scenario_text
from ltlfleet.world import scenario as scenario_module
from ltlfleet.world.scenario import scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
EXP3 = yaml.safe_load((ROOT / "examples" / "paper" / "exp3_human_in_the_loop.yaml").read_text())


def _float_paths(node: Any, prefix: str = "") -> list[tuple[str, tuple[Any, ...]]]:
    """Every float in a parsed scenario, as (key path, access path)."""
    out: list[tuple[str, tuple[Any, ...]]] = []
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        path = f"{prefix}[{k}]" if isinstance(k, int) else f"{prefix}.{k}".lstrip(".")
        if isinstance(v, float):
            out.append((path, (k,)))
        elif isinstance(v, dict | list):
            out += [(p, (k, *a)) for p, a in _float_paths(v, path)]
    return out


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 1e300])
def test_every_float_of_exp3_rejects_non_finite_and_huge_values(bad: float) -> None:
    paths = _float_paths(EXP3)
    assert len(paths) > 30
    for key_path, access in paths:
        data = yaml.safe_load(yaml.safe_dump(EXP3))
        node = data
        for a in access[:-1]:
            node = node[a]
        node[access[-1]] = bad
        with pytest.raises(ScenarioError) as exc:
            scenario_from_dict(data, source="exp3")
        assert f"exp3: {key_path}" in str(exc.value), key_path


def test_sizes_beyond_a_budget_are_refused_before_the_workspace_is_built(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("the workspace was built")

    monkeypatch.setattr(scenario_module, "grid_workspace", never)
    text = ("workspace: {grid: {rows: 100000, cols: 100000, cell_m: 1.0}}\n"
            "robots: [{name: r, start: {x_m: 0.5, y_m: 0.5}, task: '<> R2'}]\n")  # fmt: skip
    with pytest.raises(BudgetExceededError) as exc:
        parse_scenario_text(text, source="big")
    assert exc.value.exit_status == 4
    assert "grid_cells" in str(exc.value) and "--budget grid_cells=N" in str(exc.value)


@pytest.mark.parametrize(
    ("extra", "budget"),
    [("duration_s: 1.0e+6\n", "ticks"),
     ("local_comm: {max_samples: 100000000}\n", "tree_samples")],
)
def test_ticks_and_tree_samples_have_budgets(extra: str, budget: str) -> None:
    text = ("workspace: {grid: {rows: 2, cols: 2, cell_m: 1.0}}\n"
            "robots: [{name: r, start: {x_m: 0.5, y_m: 0.5}, task: '<> R2'}]\n" + extra)
    with pytest.raises(BudgetExceededError, match=budget):
        parse_scenario_text(text)
    sc = parse_scenario_text(text, budgets={budget: 10**9})  # raised on the command line
    assert getattr(sc.limits(), budget) == 10**9


def test_the_scenario_budgets_section_raises_a_limit_and_unknown_names_are_bad_input() -> None:
    base = ("workspace: {grid: {rows: 600, cols: 600, cell_m: 1.0}}\n"
            "robots: [{name: r, start: {x_m: 0.5, y_m: 0.5}, task: '<> R2'}]\n")  # fmt: skip
    with pytest.raises(BudgetExceededError):
        parse_scenario_text(base + "budgets: {grid_cells: 1000}\n")
    with pytest.raises(ScenarioError, match="budgets: unknown budget 'cells'"):
        parse_scenario_text(base + "budgets: {cells: 1000}\n")


def test_alias_bombs_and_deep_nesting_are_refused(tmp_path: Path) -> None:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 8)]
    with pytest.raises(ScenarioError, match="more than 1000000 values"):
        parse_scenario_text("\n".join(lines) + "\n")
    with pytest.raises(ScenarioError, match="nested"):
        parse_scenario_text("x: " + "[" * 5000 + "]" * 5000 + "\n")
    big = tmp_path / "big.yaml"
    big.write_bytes(b"# " + b"x" * (17 * 2**20) + b"\n")
    with pytest.raises(ScenarioError, match="larger than 16 MiB"):
        load_scenario(big)


def test_a_colour_matplotlib_cannot_draw_is_refused_at_load(tmp_path: Path) -> None:
    text = (ROOT / "examples" / "patrol_r8_r20.yaml").read_text().replace("green", "grene")
    with pytest.raises(ScenarioError, match=r"robots\[0\]\.color: 'grene' is not a colour"):
        parse_scenario_text(text)
