"""Scenario tasks read declared regions and labels as atoms, even when named like Spot operators."""

from __future__ import annotations

from typing import Any

import pytest

from ltlfleet.errors import ScenarioError
from ltlfleet.logic import And, F, G, ap
from ltlfleet.world.scenario import scenario_from_dict


def _scenario(task: str, regions: tuple[str, ...] = ("Goal", "Fridge", "hall")) -> dict[str, Any]:
    boxes = [{"name": n, "box": [2.0 * i, 0.0, 2.0 * i + 2.0, 2.0]} for i, n in enumerate(regions)]
    return {
        "workspace": {"regions": boxes, "labels": {"Xray": [regions[-1]]}},
        "robots": [{"name": "r0", "start": {"x_m": 1.0, "y_m": 1.0}, "task": task}],
    }


def test_declared_names_starting_with_f_g_x_are_atoms() -> None:
    sc = scenario_from_dict(_scenario("[]<> Goal && []<> Fridge && F Xray"))
    assert sc.task_formula(0) == And(G(F(ap("Goal"))), G(F(ap("Fridge"))), F(ap("Xray")))


def test_ambiguous_word_is_an_error_naming_it() -> None:
    data = _scenario("[]<> GFa", regions=("a", "GFa"))
    with pytest.raises(ScenarioError, match=r"robots\[0\]\.task: .*'GFa' is ambiguous"):
        scenario_from_dict(data)


def test_region_named_like_an_operator_must_be_quoted() -> None:
    with pytest.raises(ScenarioError, match=r"'U' is a declared region or label.*quotes"):
        scenario_from_dict(_scenario("[]<> U", regions=("U", "hall")))
    sc = scenario_from_dict(_scenario('[]<> "U" && a U hall', regions=("U", "a", "hall")))
    assert ap("U") in sc.task_formula(0).subformulas()
