"""ROS 2 test helpers: an isolated domain per test, agent nodes in threads, a probe node.

Every test that touches ROS 2 takes the ``ros_env`` fixture: loopback discovery only
(``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``) and a ``ROS_DOMAIN_ID`` in 1..100 that no
other test of this session uses (pytest-xdist workers get disjoint ranges).
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from ltlfleet.adapters.ros2.agent_node import RosAgentNode, settings_from_node
from ltlfleet.adapters.ros2.process import node_name
from ltlfleet.adapters.ros2.seam import ros
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.agent_process import prepare_agent
from ltlfleet.world.scenario import Scenario

_counter = itertools.count()


def _next_domain() -> int:
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    w = int(worker[2:]) if worker[2:].isdigit() else 0
    return 1 + (w * 20 + (os.getpid() % 7) * 3 + next(_counter)) % 100


@pytest.fixture
def ros_env(monkeypatch: pytest.MonkeyPatch) -> int:
    """Loopback discovery and a fresh domain id for this test; returns the id."""
    domain = _next_domain()
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return domain


class Spinner:
    """A context and executor spun in a daemon thread; ``close()`` stops and shuts down."""

    def __init__(self) -> None:
        api = ros()
        self.api = api
        self.context = api.rclpy.Context()
        api.rclpy.init(context=self.context)
        self.executor = api.Executor(context=self.context)
        self.lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self.nodes: list[Any] = []

    def node(self, name: str, **kw: Any) -> Any:
        n = self.api.Node(name, context=self.context, **kw)
        self.nodes.append(n)
        self.executor.add_node(n)
        return n

    def start(self) -> Spinner:
        self._thread.start()
        return self

    def _spin(self) -> None:
        while not self._stop.is_set() and self.context.ok():
            with self.lock:
                self.executor.spin_once(timeout_sec=0.01)
            time.sleep(0.0005)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)
        for n in self.nodes:
            n.destroy_node()
        self.api.rclpy.try_shutdown(context=self.context)


@dataclass
class Probe:
    """A test node that records what it hears, each message with its steady time."""

    spinner: Spinner
    node: Any
    heard: dict[str, list[tuple[float, Any]]] = field(default_factory=dict)
    pubs: dict[str, Any] = field(default_factory=dict)

    def listen(self, topic: str, msg_type: Any) -> None:
        from ltlfleet.adapters.ros2.names import QosSpec
        from ltlfleet.adapters.ros2.seam import qos

        self.heard[topic] = []
        box = self.heard[topic]
        self.node.create_subscription(msg_type, topic, lambda m: box.append((time.monotonic(), m)),
                                      qos(QosSpec(100)))  # fmt: skip

    def publisher(self, topic: str, msg_type: Any) -> Any:
        from ltlfleet.adapters.ros2.names import QosSpec
        from ltlfleet.adapters.ros2.seam import qos

        pub = self.node.create_publisher(msg_type, topic, qos(QosSpec(10)))
        self.pubs[topic] = pub
        return pub

    def wait_for(self, pred: Callable[[], bool], timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while not pred():
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out waiting for {what}")
            time.sleep(0.01)


@pytest.fixture
def probe(ros_env: int) -> Iterator[Probe]:
    spinner = Spinner()
    p = Probe(spinner, spinner.node("ltlfleet_test_probe"))
    spinner.start()
    yield p
    spinner.close()


@dataclass
class AgentThread:
    """One robot's agent node (the real :class:`RosAgentNode`) spun in a thread."""

    spinner: Spinner
    agent: RosAgentNode


def start_agent(sc: Scenario, robot: str, scenario_dir: Path, *, joy: bool = False,
                params: list[Any] | None = None) -> AgentThread:  # fmt: skip
    if joy:
        from ltlfleet.world.config import HumanInputSpec

        extra = HumanInputSpec(robot=robot, source="scripted")
        sc = sc.model_copy(update={"human_inputs": (*sc.human_inputs, extra)})
    parts = prepare_agent(sc, robot, scenario_dir=scenario_dir)
    spinner = Spinner()
    node = spinner.node(node_name(robot), parameter_overrides=params or [])
    agent = RosAgentNode(node, sc, parts, settings_from_node(node, robot))
    spinner.start()
    return AgentThread(spinner, agent)


def scenario(path: Path) -> Scenario:
    return load_scenario(path)
