"""InProcessBus: wildcard matching, ordering, drain semantics, close, liveliness."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlfleet.transport.bus import (
    Bus,
    InProcessBus,
    LivelinessBus,
    key_matches,
    validate_key_expr,
    validate_topic,
)


@pytest.mark.parametrize(
    ("expr", "topic", "expected"),
    [
        ("a/b/c", "a/b/c", True),
        ("a/b/c", "a/b", False),
        ("a/*/c", "a/x/c", True),
        ("a/*/c", "a/c", False),
        ("a/*/c", "a/x/y/c", False),
        ("a/**/c", "a/c", True),
        ("a/**/c", "a/x/y/c", True),
        ("a/**/c", "a/x/y/d", False),
        ("a/**", "a", True),
        ("a/**", "a/b/c", True),
        ("**", "z", True),
        ("**/pose", "fleet/robot/r1/pose", True),
        ("*/robot/*/pose", "fleet/robot/r1/pose", True),
        ("*/robot/*/pose", "fleet/robot/r1/cmd", False),
        ("a/**/b/**/c", "a/b/c", True),
        ("a/**/b/**/c", "a/c", False),
    ],
)
def test_key_matches(expr: str, topic: str, expected: bool) -> None:
    assert key_matches(expr, topic) is expected


@pytest.mark.parametrize("bad", ["", "/a", "a/", "a//b", "a/b*", "a/$*", "a b"])
def test_bad_key_exprs_rejected(bad: str) -> None:
    with pytest.raises(ValueError):
        validate_key_expr(bad)


def test_topics_may_not_hold_wildcards() -> None:
    with pytest.raises(ValueError, match="wildcard"):
        validate_topic("a/*")
    bus = InProcessBus()
    with pytest.raises(ValueError):
        bus.publish("a/**", b"x")


chunk = st.text(alphabet="abc", min_size=1, max_size=2)


@given(st.lists(chunk, min_size=1, max_size=5))
def test_double_star_matches_everything_and_self_matches(chunks: list[str]) -> None:
    topic = "/".join(chunks)
    assert key_matches("**", topic)
    assert key_matches(topic, topic)
    assert key_matches("/".join(["*"] * len(chunks)), topic)
    assert not key_matches("/".join(["*"] * (len(chunks) + 1)), topic)


def test_publish_order_and_drain() -> None:
    bus = InProcessBus()
    assert isinstance(bus, Bus) and isinstance(bus, LivelinessBus)
    poses = bus.subscribe("fleet/robot/*/pose")
    everything = bus.subscribe("fleet/**")
    for i in range(5):
        bus.publish(f"fleet/robot/r{i % 2}/pose", bytes([i]))
        bus.publish("fleet/clock", bytes([100 + i]))
    got = poses.drain()
    assert [s.payload[0] for s in got] == [0, 1, 2, 3, 4]
    assert [s.topic for s in got][:2] == ["fleet/robot/r0/pose", "fleet/robot/r1/pose"]
    assert poses.drain() == []
    assert len(everything.drain()) == 10
    assert bus.published == 10


def test_no_history_and_close() -> None:
    bus = InProcessBus()
    bus.publish("t/x", b"early")
    sub = bus.subscribe("t/*")
    assert sub.drain() == []
    bus.publish("t/x", b"1")
    sub.close()
    sub.close()  # idempotent
    bus.publish("t/x", b"2")
    assert sub.drain() == []
    bus.close()
    with pytest.raises(RuntimeError):
        bus.publish("t/x", b"3")


def test_payload_must_be_bytes() -> None:
    bus = InProcessBus()
    with pytest.raises(TypeError):
        bus.publish("t", "text")  # type: ignore[arg-type]


def test_liveliness_tokens() -> None:
    bus = InProcessBus()
    t1 = bus.declare_token("fleet/alive/agent/r1")
    t2 = bus.declare_token("fleet/alive/agent/r2")
    bus.declare_token("fleet/alive/sim")
    assert bus.alive("fleet/alive/agent/*") == {"fleet/alive/agent/r1", "fleet/alive/agent/r2"}
    t1.undeclare()
    t1.undeclare()
    assert bus.alive("fleet/alive/agent/*") == {"fleet/alive/agent/r2"}
    t2.undeclare()
    assert bus.alive("fleet/alive/**") == {"fleet/alive/sim"}
