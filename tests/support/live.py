"""A small team for the live-view tests: two nominal robots and a walking person."""

from __future__ import annotations

from typing import Any

from ltlfleet.world.scenario import Scenario, scenario_from_dict


def live_scenario(duration_s: float = 30.0, **extra: Any) -> Scenario:
    data: dict[str, Any] = {
        "name": "live",
        "workspace": {"grid": {"rows": 5, "cols": 6, "cell_m": 1.0}},
        "robots": [
            {"name": "rosie0", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R8 && []<> R20",
             "footprint_radius_m": 0.2},
            {"name": "rosie1", "start": {"x_m": 5.5, "y_m": 4.5, "theta_rad": 3.1},
             "task": "[]<> R17 && []<> R27", "footprint_radius_m": 0.2},
        ],
        "people": [{"name": "walker", "radius_m": 0.25, "motion": {
            "kind": "scripted", "waypoints": [[5.5, 0.5], [3.5, 0.5]], "speed_mps": 0.2,
            "loop": True}}],
        "strategy": "nominal",
        "duration_s": duration_s,
        "dt_s": 0.1,
        "seed": 1,
    }  # fmt: skip
    data.update(extra)
    return scenario_from_dict(data)
