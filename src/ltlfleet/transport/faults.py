"""Message faults for testing the runtime: drop or delay a seeded fraction of publishes.

:class:`FaultyBus` wraps any :class:`~ltlfleet.transport.bus.Bus`. For each publish on a
topic it applies to, it draws from its own ``numpy.random.Generator``: with probability
``drop_fraction`` the message is never sent; otherwise, with probability
``delay_fraction``, it is sent ``delay_s`` seconds (wall clock) later by a background
thread; otherwise it is sent at once. Subscriptions and liveliness pass through.

Faults act at the sender, so a dropped message is lost for every receiver, as a
lost datagram would be. :attr:`FaultyBus.stats` counts what was done; the simulator
reports them next to the late and missing messages it observed.
"""

from __future__ import annotations

import heapq
import itertools
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ltlfleet.transport.bus import Bus, LivelinessToken, Subscription

__all__ = ["FaultStats", "FaultyBus"]


@dataclass(frozen=True, slots=True)
class FaultStats:
    """Publishes seen by the fault layer: sent as is, dropped, delayed."""

    passed: int = 0
    dropped: int = 0
    delayed: int = 0


class FaultyBus:
    """A bus that drops and delays a seeded fraction of the messages it publishes."""

    def __init__(
        self,
        inner: Bus,
        *,
        rng: np.random.Generator,
        drop_fraction: float = 0.0,
        delay_fraction: float = 0.0,
        delay_s: float = 0.0,
        applies_to: Callable[[str], bool] | None = None,
    ) -> None:
        if not (0.0 <= drop_fraction < 1.0 and 0.0 <= delay_fraction <= 1.0 and delay_s >= 0):
            raise ValueError("fractions must be in [0, 1) / [0, 1] and delay_s >= 0")
        self.inner = inner
        self._rng = rng
        self._drop = drop_fraction
        self._delay_fraction = delay_fraction if delay_s > 0 else 0.0
        self._delay_s = delay_s
        self._applies = applies_to if applies_to is not None else (lambda _t: True)
        self._lock = threading.Condition()
        self._heap: list[tuple[float, int, str, bytes]] = []
        self._order = itertools.count()
        self._thread: threading.Thread | None = None
        self._closed = False
        self._passed = self._dropped = self._delayed = 0

    @property
    def stats(self) -> FaultStats:
        with self._lock:
            return FaultStats(self._passed, self._dropped, self._delayed)

    def publish(self, topic: str, payload: bytes) -> None:
        if self._applies(topic):
            with self._lock:
                if self._rng.random() < self._drop:
                    self._dropped += 1
                    return
                if self._delay_fraction > 0 and self._rng.random() < self._delay_fraction:
                    self._delayed += 1
                    due = time.monotonic() + self._delay_s
                    heapq.heappush(self._heap, (due, next(self._order), topic, bytes(payload)))
                    self._ensure_thread()
                    self._lock.notify()
                    return
                self._passed += 1
        self.inner.publish(topic, payload)

    def subscribe(self, key_expr: str) -> Subscription:
        return self.inner.subscribe(key_expr)

    def declare_token(self, key: str) -> LivelinessToken:
        token: LivelinessToken = self.inner.declare_token(key)  # type: ignore[attr-defined]
        return token

    def alive(self, key_expr: str) -> frozenset[str]:
        keys: frozenset[str] = self.inner.alive(key_expr)  # type: ignore[attr-defined]
        return keys

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._heap.clear()
            self._lock.notify_all()
            thread = self._thread
        if thread is not None:
            thread.join(timeout=2.0)
        self.inner.close()

    def _ensure_thread(self) -> None:
        if self._thread is None:
            self._thread = threading.Thread(target=self._pump, name="faulty-bus", daemon=True)
            self._thread.start()

    def _pump(self) -> None:
        while True:
            with self._lock:
                while not self._closed and (
                    not self._heap or self._heap[0][0] > time.monotonic()
                ):
                    timeout = self._heap[0][0] - time.monotonic() if self._heap else None
                    self._lock.wait(timeout)
                if self._closed:
                    return
                _, _, topic, payload = heapq.heappop(self._heap)
            try:
                self.inner.publish(topic, payload)
            except RuntimeError:  # inner bus closed under us
                return
