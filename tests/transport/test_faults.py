"""FaultyBus: seeded drop and delay fractions; wire messages round-trip through the codec."""

from __future__ import annotations

import time

import numpy as np
import pytest

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.runtime.strategies import Event
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.transport import codec
from ltlfleet.transport.bus import InProcessBus, Sample
from ltlfleet.transport.faults import FaultyBus
from ltlfleet.transport.wire import CommandMsg, Topics, WorldView


def test_drop_fraction_is_seeded_and_close_to_target() -> None:
    counts = []
    for _ in range(2):
        inner = InProcessBus()
        sub = inner.subscribe("t/**")
        bus = FaultyBus(inner, rng=np.random.default_rng(7), drop_fraction=0.3)
        for i in range(2000):
            bus.publish("t/x", i.to_bytes(2, "big"))
        got = [int.from_bytes(s.payload, "big") for s in sub.drain()]
        counts.append(got)
        assert bus.stats.dropped + bus.stats.passed == 2000
        assert bus.stats.dropped == 2000 - len(got)
        bus.close()
    assert counts[0] == counts[1]  # same seed, same losses
    assert 0.25 < 1 - len(counts[0]) / 2000 < 0.35
    assert counts[0] == sorted(counts[0])


def test_applies_to_filters_topics() -> None:
    inner = InProcessBus()
    sub = inner.subscribe("**")
    bus = FaultyBus(
        inner, rng=np.random.default_rng(0), drop_fraction=0.99,
        applies_to=lambda t: t.startswith("lossy/"),
    )
    for _ in range(50):
        bus.publish("lossy/a", b"x")
        bus.publish("safe/a", b"y")
    got = [s.topic for s in sub.drain()]
    assert got.count("safe/a") == 50 and got.count("lossy/a") < 5
    bus.close()


def test_delay_holds_messages_then_delivers() -> None:
    inner = InProcessBus()
    sub = inner.subscribe("t")
    bus = FaultyBus(inner, rng=np.random.default_rng(1), delay_fraction=1.0, delay_s=0.2)
    bus.publish("t", b"1")
    assert sub.drain() == []
    deadline = time.monotonic() + 5
    got: list[Sample] = []
    while not got and time.monotonic() < deadline:
        time.sleep(0.02)
        got = sub.drain()
    assert [s.payload for s in got] == [b"1"]
    assert bus.stats.delayed == 1
    bus.close()


def test_bad_fractions() -> None:
    with pytest.raises(ValueError):
        FaultyBus(InProcessBus(), rng=np.random.default_rng(), drop_fraction=1.0)


def test_wire_messages_roundtrip() -> None:
    view = WorldView(
        robot="rosie1", tick=3, time_s=0.3, pose=Pose(1.0, 2.0, 0.1),
        last_command=Command(0.2, -0.1), region=4, buchi=frozenset({0, 2}),
        robots=(SensedDisc("robot", "rosie2", Point(1.5, 2.0), 0.1, 0.0, 0.2),),
        halted=False, reply_within_s=0.25,
    )
    assert codec.decode_as(codec.encode(view), WorldView) == view
    cmd = CommandMsg("rosie1", 3, Command(0.1, 0.0), events=(Event("replan", "x"),))
    assert codec.decode_as(codec.encode(cmd), CommandMsg) == cmd


def test_topics() -> None:
    t = Topics("fleet")
    assert t.view("r1") == "fleet/sim/view/r1"
    assert t.robot_of(t.command("r1")) == "r1"
    assert t.robot_of(t.broadcast("r2", "traj")) == "r2"
    assert t.robot_of(t.agent_alive("r3")) == "r3"
    assert t.robot_of("other/agent/r1/cmd") is None
