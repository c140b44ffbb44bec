"""The message bus seam: a ``Bus`` protocol and the default, deterministic ``InProcessBus``.

Everything a robot's agent says or hears goes over a bus, so the agent loop is the same
code whether the team shares one Python process (``InProcessBus``) or runs one process
per robot over Zenoh (:class:`ltlfleet.transport.zenoh_bus.ZenohBus`).

Model
-----
* A **topic** is a Zenoh-style key: non-empty chunks separated by ``/``, no wildcards,
  no leading or trailing ``/`` (``fleet/robot/rosie1/pose``).
* A **key expression** (what a subscriber asks for) may use Zenoh's wildcards:
  ``*`` matches exactly one chunk, ``**`` matches any number of chunks, zero included
  (``fleet/robot/*/pose``, ``fleet/**``). A wildcard must be a whole chunk.
* ``publish(topic, payload)`` carries opaque bytes; typed, versioned messages are turned
  into bytes by :mod:`ltlfleet.transport.codec`.
* ``subscribe(key_expr)`` returns a :class:`Subscription`; ``drain()`` returns the samples
  that arrived since the previous drain, oldest first. Subscriptions never call back into
  user code, so an agent reads its inbox at a point of its own choosing in its loop.

``InProcessBus`` delivers synchronously: ``publish`` appends the sample to the queue of
every open subscription whose key expression matches, in subscription order. Nothing is
lost, reordered or delayed, so a seeded in-process run is reproducible byte for byte.
A sample published to a topic is seen by subscriptions made *before* the publish only
(no history), as with Zenoh.

>>> bus = InProcessBus()
>>> sub = bus.subscribe("fleet/robot/*/pose")
>>> bus.publish("fleet/robot/r1/pose", b"a")
>>> bus.publish("fleet/robot/r1/cmd", b"b")
>>> [(s.topic, s.payload, s.seq) for s in sub.drain()]
[('fleet/robot/r1/pose', b'a', 1)]
>>> sub.drain()
[]

Liveliness (which agents are alive) is the optional :class:`LivelinessBus` extension:
``declare_token(key)`` announces "I am alive" until the token is undeclared or its
process dies; ``alive(key_expr)`` lists the live tokens matching a key expression.
Both buses implement it; on Zenoh a crashed process loses its tokens automatically.
"""

from __future__ import annotations

import threading
from collections import deque
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol, runtime_checkable

__all__ = [
    "Bus",
    "InProcessBus",
    "LivelinessBus",
    "LivelinessToken",
    "Sample",
    "Subscription",
    "key_matches",
    "validate_key_expr",
    "validate_topic",
    "wait_for_sample",
]


@dataclass(frozen=True, slots=True)
class Sample:
    """One received message: the concrete topic it was published on and its bytes.

    ``seq`` orders arrivals across all subscriptions of one bus (1, 2, ...): a sample
    with a smaller ``seq`` arrived earlier. An agent uses it to hear exactly the
    messages that arrived before a given clock tick.
    """

    topic: str
    payload: bytes
    seq: int = 0


@runtime_checkable
class Subscription(Protocol):
    """An inbox for one key expression."""

    @property
    def key_expr(self) -> str: ...

    def drain(self) -> list[Sample]:
        """Samples that arrived since the last drain, oldest first."""
        ...

    def close(self) -> None:
        """Stop receiving; later publishes are not queued. Idempotent."""
        ...


@runtime_checkable
class Bus(Protocol):
    """Publish bytes on topics; subscribe to key expressions."""

    def publish(self, topic: str, payload: bytes) -> None: ...

    def subscribe(self, key_expr: str) -> Subscription: ...

    def close(self) -> None:
        """Release every subscription and transport resource. Idempotent."""
        ...


class LivelinessToken(Protocol):
    """Held while alive; ``undeclare()`` withdraws it."""

    def undeclare(self) -> None: ...


@runtime_checkable
class LivelinessBus(Bus, Protocol):
    """A bus that can tell which participants are alive."""

    def declare_token(self, key: str) -> LivelinessToken: ...

    def alive(self, key_expr: str) -> frozenset[str]:
        """Keys of the live tokens that match ``key_expr``."""
        ...


def wait_for_sample(sub: Subscription, timeout_s: float) -> bool:
    """Block until ``sub`` has a sample queued or ``timeout_s`` passes; True if one is.

    Uses the subscription's own ``wait(timeout_s)`` when it has one (both buses here
    do); otherwise it returns False at once and the caller polls.
    """
    wait = getattr(sub, "wait", None)
    if callable(wait):
        return bool(wait(timeout_s))
    return False


# ---------------------------------------------------------------- key expressions


def _chunks(text: str, *, what: str, wildcards: bool) -> tuple[str, ...]:
    if not isinstance(text, str) or not text:
        raise ValueError(f"{what} must be a non-empty string, got {text!r}")
    parts = tuple(text.split("/"))
    for part in parts:
        if not part:
            raise ValueError(f"{what} {text!r} has an empty chunk (leading, trailing or '//')")
        if any(c in part for c in "?#$ \t\n"):
            raise ValueError(f"{what} {text!r}: chunk {part!r} contains a forbidden character")
        if "*" in part and (not wildcards or part not in ("*", "**")):
            if not wildcards:
                raise ValueError(f"{what} {text!r} may not contain wildcards")
            raise ValueError(f"{what} {text!r}: a wildcard must be a whole chunk ('*' or '**')")
    return parts


def validate_topic(topic: str) -> str:
    """Return ``topic`` if it is a valid concrete key, else raise ``ValueError``."""
    _chunks(topic, what="topic", wildcards=False)
    return topic


def validate_key_expr(key_expr: str) -> str:
    """Return ``key_expr`` if it is a valid key expression, else raise ``ValueError``."""
    _chunks(key_expr, what="key expression", wildcards=True)
    return key_expr


@lru_cache(maxsize=4096)
def _pattern(key_expr: str) -> tuple[str, ...]:
    return _chunks(key_expr, what="key expression", wildcards=True)


def _match(pattern: tuple[str, ...], chunks: tuple[str, ...]) -> bool:
    # Dynamic programming over (pattern index, chunk index); '**' absorbs 0..n chunks.
    reach = [False] * (len(chunks) + 1)  # reach[j]: pattern[:i] matches chunks[:j]
    reach[0] = True
    for part in pattern:
        nxt = [False] * (len(chunks) + 1)
        if part == "**":
            seen = False
            for j in range(len(chunks) + 1):
                seen = seen or reach[j]
                nxt[j] = seen
        else:
            for j in range(len(chunks)):
                if reach[j] and (part == "*" or part == chunks[j]):
                    nxt[j + 1] = True
        reach = nxt
    return reach[len(chunks)]


def key_matches(key_expr: str, topic: str) -> bool:
    """Whether the concrete ``topic`` is in the set denoted by ``key_expr``.

    >>> key_matches("a/*/c", "a/b/c"), key_matches("a/*/c", "a/c"), key_matches("a/**/c", "a/c")
    (True, False, True)
    >>> key_matches("a/**", "a"), key_matches("**", "x/y/z"), key_matches("a/*", "a/b/c")
    (True, True, False)
    """
    return _match(_pattern(key_expr), tuple(topic.split("/")))


# ---------------------------------------------------------------- in-process bus


class _InProcessSubscription:
    __slots__ = ("_bus", "_closed", "_key_expr", "_pattern", "_queue")

    def __init__(self, bus: InProcessBus, key_expr: str) -> None:
        self._bus = bus
        self._key_expr = key_expr
        self._pattern = _pattern(key_expr)
        self._queue: deque[Sample] = deque()
        self._closed = False

    @property
    def key_expr(self) -> str:
        return self._key_expr

    @property
    def closed(self) -> bool:
        return self._closed

    def _offer(self, sample: Sample, chunks: tuple[str, ...]) -> None:
        if not self._closed and _match(self._pattern, chunks):
            self._queue.append(sample)

    def drain(self) -> list[Sample]:
        with self._bus._lock:
            out = list(self._queue)
            self._queue.clear()
        return out

    def wait(self, timeout_s: float) -> bool:
        """Whether a sample is queued (in-process delivery is synchronous: no blocking)."""
        del timeout_s
        return bool(self._queue)

    def close(self) -> None:
        self._bus._remove(self)


class _InProcessToken:
    __slots__ = ("_bus", "_key", "_live")

    def __init__(self, bus: InProcessBus, key: str) -> None:
        self._bus = bus
        self._key = key
        self._live = True

    def undeclare(self) -> None:
        if self._live:
            self._live = False
            self._bus._drop_token(self._key)


class InProcessBus:
    """Synchronous, lossless, ordered delivery inside one process (the default bus).

    Thread-safe (one lock), although the in-process runner uses it from one thread.
    ``published`` counts every publish, for reports and tests.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._subs: list[_InProcessSubscription] = []
        self._tokens: dict[str, int] = {}
        self._closed = False
        self.published = 0

    def publish(self, topic: str, payload: bytes) -> None:
        chunks = _chunks(topic, what="topic", wildcards=False)
        if not isinstance(payload, bytes | bytearray | memoryview):
            raise TypeError(f"payload must be bytes, got {type(payload).__name__}")
        with self._lock:
            if self._closed:
                raise RuntimeError("publish on a closed bus")
            self.published += 1
            sample = Sample(topic, bytes(payload), self.published)
            for sub in self._subs:
                sub._offer(sample, chunks)

    def subscribe(self, key_expr: str) -> Subscription:
        validate_key_expr(key_expr)
        sub = _InProcessSubscription(self, key_expr)
        with self._lock:
            if self._closed:
                raise RuntimeError("subscribe on a closed bus")
            self._subs.append(sub)
        return sub

    def declare_token(self, key: str) -> LivelinessToken:
        validate_topic(key)
        with self._lock:
            self._tokens[key] = self._tokens.get(key, 0) + 1
        return _InProcessToken(self, key)

    def alive(self, key_expr: str) -> frozenset[str]:
        pattern = _pattern(key_expr)
        with self._lock:
            return frozenset(k for k in self._tokens if _match(pattern, tuple(k.split("/"))))

    def close(self) -> None:
        with self._lock:
            self._closed = True
            for sub in self._subs:
                sub._closed = True
                sub._queue.clear()
            self._subs.clear()
            self._tokens.clear()

    def _remove(self, sub: _InProcessSubscription) -> None:
        with self._lock:
            sub._closed = True
            sub._queue.clear()
            if sub in self._subs:
                self._subs.remove(sub)

    def _drop_token(self, key: str) -> None:
        with self._lock:
            count = self._tokens.get(key, 0) - 1
            if count > 0:
                self._tokens[key] = count
            else:
                self._tokens.pop(key, None)
