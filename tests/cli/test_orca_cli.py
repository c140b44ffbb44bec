"""``ltlfleet run --strategy orca``: a baseline runs unshielded unless the file or --shield asks."""

from __future__ import annotations

from pathlib import Path

import ltlfleet
from ltlfleet.cli.run import with_shield
from ltlfleet.io.scenario import load_scenario
from ltlfleet.world.scenario import scenario_from_dict

EXP1 = Path(ltlfleet.__file__).parent / "data" / "exp1_local_comm.yaml"


def test_strategy_override_to_a_baseline_turns_an_unset_shield_off() -> None:
    sc = load_scenario(EXP1)  # strategy local-comm, no shield key: shielded
    assert sc.shield.enabled
    assert not with_shield(sc, None, "orca").shield.enabled
    assert with_shield(sc, "on", "orca").shield.enabled
    assert with_shield(sc, None, "nominal").shield.enabled
    robot = {"name": "r", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "<> R4"}
    data = {"workspace": {"grid": {"rows": 2, "cols": 2, "cell_m": 1.0}}, "shield": True,
            "robots": [robot]}  # fmt: skip
    assert with_shield(scenario_from_dict(data), None, "orca").shield.enabled  # the file says on
    tuned = {**data, "shield": {"evade_horizon_s": 1.0}}  # tuned, not switched on
    assert not with_shield(scenario_from_dict(tuned), None, "orca").shield.enabled
    assert not scenario_from_dict({**tuned, "strategy": "orca"}).shield.enabled  # same rule
