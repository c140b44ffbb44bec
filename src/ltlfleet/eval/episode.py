"""One evaluation episode as a pure function: :func:`episode` (spec in, record out).

:func:`episode_scenario` generates the spec's scenario and applies the spec to it
(strategy, seed, duration, shield, people); :func:`run_episode` simulates a scenario
in-process and condenses its report (schema: docs/report.md) into the episode record
(schema: docs/evaluation.md). Nothing here reads the clock or touches files, so the
record depends on the spec alone: a worker process, a remote engine or a replay of
the kept scenario file all produce the same record.
"""

from __future__ import annotations

import copy
import json
from typing import Any

from ltlfleet.eval.generators import generate
from ltlfleet.eval.spec import RECORD_SCHEMA, EpisodeSpec
from ltlfleet.io.report import build_report
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.scenario import Scenario, scenario_from_dict

__all__ = [
    "HEADER",
    "apply_spec",
    "episode",
    "episode_scenario",
    "error_record",
    "run_episode",
    "scenario_text",
]

HEADER = "# ltlfleet-eval: "
# report keys left out of a record's robots: long lists, kept in report.json only
_HEAVY = frozenset({"task", "visits", "visit_word", "initial_plan", "event_counts"})


def apply_spec(data: dict[str, Any], spec: EpisodeSpec) -> dict[str, Any]:
    """A copy of scenario ``data`` set up for ``spec``.

    ``spec.shield`` None leaves the scenario's default, which the scenario model decides:
    on, but off for a baseline (:data:`~ltlfleet.world.config.BASELINES`) unless the spec
    asks for it (``cbf+shield``).
    """
    out = copy.deepcopy(data)
    out["strategy"] = spec.strategy
    out["seed"] = spec.scenario_seed
    out["duration_s"] = spec.duration_s
    if not spec.people:
        out["people"] = []
    if spec.shield is not None:
        out["shield"] = spec.shield
    return out


def episode_scenario(spec: EpisodeSpec) -> tuple[Scenario, dict[str, Any], dict[str, Any]]:
    """The scenario of ``spec`` (validated, feasible), its YAML data and its family facts."""
    gen = generate(spec.family, spec.scenario_seed, name=f"{spec.family}-{spec.index:04d}")
    data = apply_spec(gen.data, spec)
    return scenario_from_dict(data, source=f"<{gen.data['name']}>"), data, gen.meta


def run_episode(sc: Scenario, spec: EpisodeSpec, meta: dict[str, Any]) -> dict[str, Any]:
    """Simulate ``sc`` and condense its report into the episode record."""
    base: dict[str, Any] = {
        "schema": RECORD_SCHEMA,
        "id": spec.id,
        "spec": spec.to_dict(),
        "variant": spec.variant,
        "scenario": sc.name,
        "meta": meta,
        "robots": len(sc.robots),
        "people": len(sc.people),
        "shield": sc.shield.enabled,
        "robot_hours": round(len(sc.robots) * sc.duration_s / 3600.0, 6),
    }
    try:
        result = run_scenario(sc)
        report = build_report(result, sc)
    except Exception as exc:  # one broken episode must not end a batch
        return {**base, "error": f"{type(exc).__name__}: {exc}", "totals": {}, "per_robot": []}
    per_robot = [{k: v for k, v in r.items() if k not in _HEAVY} for r in report["robots"]]
    return {**base, "error": None, "totals": report["totals"], "per_robot": per_robot}


def error_record(spec: EpisodeSpec, exc: Exception) -> dict[str, Any]:
    """The record of an episode whose scenario could not be made (``error`` says why)."""
    return {"schema": RECORD_SCHEMA, "id": spec.id, "spec": spec.to_dict(),
            "variant": spec.variant, "error": f"{type(exc).__name__}: {exc}", "totals": {},
            "per_robot": []}  # fmt: skip


def episode(spec: EpisodeSpec) -> dict[str, Any]:
    """The record of one episode (JSON-able; a function of ``spec`` alone)."""
    try:
        sc, _, meta = episode_scenario(spec)
    except Exception as exc:  # recorded, not raised (see run_episode)
        return error_record(spec, exc)
    return run_episode(sc, spec, meta)


def scenario_text(data: dict[str, Any], spec: EpisodeSpec, meta: dict[str, Any]) -> str:
    """The kept scenario file: a header line with spec and facts, then the scenario YAML."""
    import yaml

    head = HEADER + json.dumps({"spec": spec.to_dict(), "meta": meta}, sort_keys=True)
    return head + "\n" + yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
