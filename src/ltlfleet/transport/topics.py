"""Topic names of the robots' channels: ``fleet/robot/<robot>/<channel>``."""

from __future__ import annotations

__all__ = ["TOPIC_PREFIX", "topic_for"]

TOPIC_PREFIX = "fleet/robot"


def topic_for(robot: str, channel: str) -> str:
    """The topic a robot publishes a channel on: ``fleet/robot/<robot>/<channel>``."""
    return f"{TOPIC_PREFIX}/{robot}/{channel}"
