"""Robot motion models as pure step functions (layer 1)."""

from ltlfleet.dynamics.unicycle import (
    Command,
    MotionModel,
    UnicycleParams,
    limit_acceleration,
    saturate,
    speed_window,
    step_unicycle,
)

__all__ = [
    "Command",
    "MotionModel",
    "UnicycleParams",
    "limit_acceleration",
    "saturate",
    "speed_window",
    "step_unicycle",
]
