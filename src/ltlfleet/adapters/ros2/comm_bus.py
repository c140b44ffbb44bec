"""The agents' bus over ROS 2: every robot's broadcasts on one shared topic.

:class:`RosCommBus` is a :class:`~ltlfleet.transport.bus.Bus` for the runtime
:class:`~ltlfleet.runtime.agent.Agent`: ``publish(topic, payload)`` sends one
``std_msgs/String`` on :data:`~ltlfleet.adapters.ros2.names.COMM_TOPIC` holding the
bus topic, a newline and the payload -- the local trajectories of ``local-comm``,
encoded by :mod:`ltlfleet.transport.codec` exactly as on Zenoh. What arrives is handed to
an :class:`~ltlfleet.transport.bus.InProcessBus`, whose subscriptions the agent drains
at its tick, so the agent's code is the same as in-process and over Zenoh.
"""

from __future__ import annotations

from typing import Any

from ltlfleet.adapters.ros2.names import QOS
from ltlfleet.adapters.ros2.seam import qos, ros
from ltlfleet.transport.bus import InProcessBus, Subscription

__all__ = ["RosCommBus", "pack", "unpack"]


def pack(topic: str, payload: bytes) -> str:
    """The ``String.data`` of one broadcast (codec payloads are UTF-8 JSON)."""
    return topic + "\n" + payload.decode("utf-8")


def unpack(data: str) -> tuple[str, bytes] | None:
    """(topic, payload) of a packed broadcast; None when it is not one."""
    topic, sep, body = data.partition("\n")
    if not sep or not topic:
        return None
    return topic, body.encode("utf-8")


class RosCommBus:
    """A bus whose messages travel on one ROS 2 topic (see the module docstring)."""

    def __init__(self, node: Any, ros_topic: str) -> None:
        api = ros()
        self._local = InProcessBus()
        self._pub = node.create_publisher(api.String, ros_topic, qos(QOS["comm"]))
        self._sub = node.create_subscription(api.String, ros_topic, self._on_msg,
                                             qos(QOS["comm"]))  # fmt: skip
        self._string = api.String
        self.malformed = 0

    def _on_msg(self, msg: Any) -> None:
        got = unpack(msg.data)
        if got is None:
            self.malformed += 1
            return
        try:
            self._local.publish(*got)
        except ValueError:  # not a valid bus topic
            self.malformed += 1

    def publish(self, topic: str, payload: bytes) -> None:
        self._pub.publish(self._string(data=pack(topic, payload)))

    def subscribe(self, key_expr: str) -> Subscription:
        return self._local.subscribe(key_expr)

    def close(self) -> None:
        self._local.close()
