"""A ``cbf`` eval episode: runs, is reproducible, and is unshielded unless asked."""

from __future__ import annotations

import json

import pytest

from ltlfleet.eval import EpisodeSpec, episode, parse_strategy
from ltlfleet.eval.spec import BASELINES, STRATEGY_NAMES

pytest.importorskip("osqp")


def test_a_cbf_episode_runs_and_its_record_is_reproducible() -> None:
    spec = EpisodeSpec("crowd", 0, 7, "cbf", 8.0)
    rec = episode(spec)
    assert rec["error"] is None
    assert rec["shield"] is False  # a baseline is measured on its own
    assert rec["variant"] == "cbf"
    assert {r["strategy"] for r in rec["per_robot"]} == {"cbf"}
    assert rec == episode(spec)
    json.dumps(rec, allow_nan=False)


def test_cbf_with_the_shield_is_a_variant_of_its_own() -> None:
    name, extra = parse_strategy("cbf+shield")
    spec = EpisodeSpec("grid", 0, 7, name, 3.0, **extra)
    rec = episode(spec)
    assert rec["error"] is None and rec["shield"] is True and rec["variant"] == "cbf+shield"
    assert "cbf" in STRATEGY_NAMES and "cbf" in BASELINES
