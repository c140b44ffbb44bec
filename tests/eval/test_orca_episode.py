"""``orca`` in ``ltlfleet eval``: unshielded by default, ``+shield`` on, records reproducible."""

from __future__ import annotations

import json

from ltlfleet.eval import EpisodeSpec, episode, parse_strategy
from ltlfleet.eval.spec import BASELINES, STRATEGY_NAMES


def test_orca_is_a_baseline_strategy_of_eval() -> None:
    assert "orca" in STRATEGY_NAMES and "orca" in BASELINES
    assert parse_strategy("orca+shield") == ("orca", {"shield": True})


def test_an_orca_episode_runs_unshielded_and_its_record_is_reproducible() -> None:
    spec = EpisodeSpec("corridor", 0, 5, "orca", 12.0)
    rec = episode(spec)
    assert rec["error"] is None, rec["error"]
    assert rec["shield"] is False and rec["variant"] == "orca"
    assert all(r["strategy"] == "orca" for r in rec["per_robot"])
    assert rec == episode(spec)
    json.dumps(rec, allow_nan=False)


def test_orca_plus_shield_turns_the_shield_on() -> None:
    rec = episode(EpisodeSpec("grid", 0, 5, "orca", 3.0, shield=True))
    assert rec["error"] is None, rec["error"]
    assert rec["shield"] is True and rec["variant"] == "orca+shield"
