"""TickedBus: broadcasts of tick k heard at tick k + 1 by their frame, not their arrival.

Driven by hand on an in-process bus: "a" is the agent under test; "b" and "c" are
neighbours whose framed broadcasts are published directly, early, late or never.
"""

from __future__ import annotations

import time

from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point, Pose
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.transport.ticked import TickedBus
from ltlfleet.transport.wire import (
    BroadcastHeader,
    SentCount,
    WorldView,
    unwrap_broadcast,
    wrap_broadcast,
)

KEY = "fleet/robot/*/traj"


def _view(tick: int, near: tuple[str, ...], counts: tuple[SentCount, ...] = ()) -> WorldView:
    robots = tuple(SensedDisc("robot", n, Point(1.0, 1.0), 0.0, 0.0, 0.2) for n in near)
    return WorldView("a", tick, tick * 0.1, Pose(0.5, 0.5), Command(), 0, frozenset({0}),
                     robots, broadcasts=counts)  # fmt: skip


def _send(bus: InProcessBus, robot: str, tick: int, body: bytes) -> None:
    bus.publish(f"fleet/robot/{robot}/traj", wrap_broadcast(BroadcastHeader(robot, tick), body))


def _answer(tb: TickedBus, view: WorldView, wait_s: float = 0.0) -> list[bytes]:
    """What the agent hears when it answers ``view`` (as run_agent does, in order)."""
    tb.begin(view)
    if view.tick > 0:
        tb.await_announced(view, time.monotonic() + wait_s)
    heard = [s.payload for s in tb.subscribe(KEY).drain()]
    tb.counting = True
    return heard


def test_frames_ticks_and_counts_what_it_sends() -> None:
    bus = InProcessBus()
    tb = TickedBus(bus, "a", (KEY,))
    watch = bus.subscribe(KEY)
    tb.begin(_view(4, ()))
    tb.publish("fleet/robot/a/traj", b"x")
    tb.publish("fleet/robot/a/traj", b"y")
    assert tb.take_sent() == (SentCount("a", 4, "traj", 2),)
    assert tb.take_sent() == ()
    assert [unwrap_broadcast(s.payload) for s in watch.drain()] == [
        (BroadcastHeader("a", 4), b"x"), (BroadcastHeader("a", 4), b"y")]  # fmt: skip


def test_an_early_broadcast_waits_for_its_tick() -> None:
    """b answered view 1 before a did: b's tick-1 broadcast is not heard at tick 1."""
    bus = InProcessBus()
    tb = TickedBus(bus, "a", (KEY,))
    assert _answer(tb, _view(0, ("b",))) == []
    _send(bus, "b", 0, b"b0")
    _send(bus, "b", 1, b"b1")  # already here when a answers tick 1
    assert _answer(tb, _view(1, ("b",), (SentCount("b", 0, "traj", 1),))) == [b"b0"]
    assert _answer(tb, _view(2, ("b",), (SentCount("b", 1, "traj", 1),))) == [b"b1"]
    assert tb.late == 0


def test_a_missing_broadcast_is_late_once_and_heard_when_it_comes() -> None:
    bus = InProcessBus()
    tb = TickedBus(bus, "a", (KEY,))
    _answer(tb, _view(0, ("b",)))
    t0 = time.monotonic()
    heard = _answer(tb, _view(1, ("b",), (SentCount("b", 0, "traj", 1),)), wait_s=0.05)
    assert heard == [] and tb.late == 1
    assert time.monotonic() - t0 >= 0.05  # it did wait for the announced broadcast
    _send(bus, "b", 0, b"b0")  # turns up after a decided tick 1
    _send(bus, "b", 1, b"b1")
    assert _answer(tb, _view(2, ("b",), (SentCount("b", 1, "traj", 1),))) == [b"b0", b"b1"]
    assert tb.late == 1  # counted when it was missing, not again when heard


def test_a_late_broadcast_from_out_of_range_is_dropped_and_unannounced_counted() -> None:
    bus = InProcessBus()
    tb = TickedBus(bus, "a", (KEY,))
    _answer(tb, _view(0, ()))
    _answer(tb, _view(1, ("c",)))  # b out of range at tick 1, c in range; nothing announced
    _send(bus, "b", 0, b"b0")  # arrives after a decided tick 1
    _send(bus, "c", 0, b"c0")
    heard = _answer(tb, _view(2, ("b", "c")))
    assert heard == [b"c0"]  # in-process, b0 would have been dropped at tick 1 (out of range)
    assert tb.late == 1  # c0 was heard a tick late


def test_a_frame_it_cannot_read_is_skipped() -> None:
    bus = InProcessBus()
    tb = TickedBus(bus, "a", (KEY,))
    bus.publish("fleet/robot/b/traj", b"no frame")
    assert _answer(tb, _view(1, ("b",))) == [] and tb.malformed == 1
