"""The safety shield: the last step before a command is applied (docs/shield.md).

:mod:`~ltlfleet.control.shield.filter` decides (pass, limit, evade or stop);
:mod:`~ltlfleet.control.shield.checks` holds the rules a rollout must keep and
:mod:`~ltlfleet.control.shield.rollout` the rollouts of candidate commands.
"""

from ltlfleet.control.shield.filter import (
    ShieldAction,
    ShieldInput,
    ShieldMap,
    ShieldResult,
    brake_command,
    required_sensing_radius_m,
    shield,
    shield_map,
)

__all__ = [
    "ShieldAction",
    "ShieldInput",
    "ShieldMap",
    "ShieldResult",
    "brake_command",
    "required_sensing_radius_m",
    "shield",
    "shield_map",
]
