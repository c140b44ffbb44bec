"""Broadcasts of tick k heard at tick k + 1, exactly, between processes on a network.

In-process, every agent drains its inbox before any agent steps, so a message published
at tick k is heard at tick k + 1 (:mod:`ltlfleet.runtime.agent`). In a distributed run
each agent steps as soon as its view arrives, and a neighbour's broadcast travels
agent -> router -> agent while the view travels simulator -> agent: on a loaded machine
the broadcast of tick k can arrive after the view of tick k + 1. Gating on arrival order
would then hear it a tick late, silently. :class:`TickedBus` keeps the rule with
bookkeeping instead of timing:

* every broadcast the agent publishes is framed with the tick it answers
  (:func:`~ltlfleet.transport.wire.wrap_broadcast`) and counted per channel;
  :meth:`TickedBus.take_sent` gives the counts for the agent's command;
* the simulator copies the counts of tick k of the robots a robot senses into its view
  of tick k + 1; :meth:`TickedBus.await_announced` waits (bounded, sleeping on the
  subscription) until each announced broadcast is here;
* a broadcast is handed to the agent only once its tick is past, so one a neighbour
  sent at tick k + 1 is never heard at tick k + 1;
* a broadcast still missing when the wait ends, or heard later than the tick after its
  own, is counted in ``late`` (reported to the simulator): late, never lost silently.
"""

from __future__ import annotations

import time

from ltlfleet.errors import LtlfleetError
from ltlfleet.transport.bus import (
    LivelinessBus,
    Sample,
    Subscription,
    key_matches,
    wait_for_sample,
)
from ltlfleet.transport.topics import TOPIC_PREFIX, topic_for
from ltlfleet.transport.wire import (
    BroadcastHeader,
    SentCount,
    WorldView,
    unwrap_broadcast,
    wrap_broadcast,
)

__all__ = ["TickedBus"]


class _TickedSubscription:
    """One channel's inbox: framed broadcasts unwrapped, each held until its tick is due."""

    def __init__(self, inner: Subscription, owner: TickedBus) -> None:
        self.inner = inner
        self._owner = owner
        self.held: list[tuple[BroadcastHeader, Sample]] = []

    @property
    def key_expr(self) -> str:
        return self.inner.key_expr

    def pull(self) -> None:
        """Move what arrived into ``held`` (unframed; a sample without a header is skipped)."""
        for s in self.inner.drain():
            try:
                header, payload = unwrap_broadcast(s.payload)
            except LtlfleetError:
                self._owner.malformed += 1
                continue
            self.held.append((header, Sample(s.topic, payload, s.seq)))

    def count(self, topic: str, tick: int) -> int:
        return sum(1 for h, s in self.held if h.tick == tick and s.topic == topic)

    def wait(self, timeout_s: float) -> bool:
        return wait_for_sample(self.inner, timeout_s)

    def drain(self) -> list[Sample]:
        """The broadcasts of the ticks before the one being answered, in arrival order."""
        self.pull()
        due = self._owner.tick
        out = [s for h, s in self.held if h.tick < due and self._owner.admit(h, s.topic)]
        self.held = [(h, s) for h, s in self.held if h.tick >= due]
        return out

    def close(self) -> None:
        self.held = []
        self.inner.close()


class TickedBus:
    """The agent's view of the bus: broadcasts of tick k are heard at tick k + 1 (module doc).

    ``tick`` is the tick being answered; ``late`` the running count of late broadcasts;
    ``malformed`` the samples without a valid frame (skipped); ``counting`` is off until
    the agent has decided once (what a rejoining agent missed is not late).
    """

    def __init__(self, inner: LivelinessBus, robot: str, key_exprs: tuple[str, ...]) -> None:
        self.inner = inner
        self.robot = robot
        self.tick = 0  # the tick being answered: broadcasts of earlier ticks are due
        self._audible: dict[int, frozenset[str]] = {}  # tick -> the robots sensed then
        self.late = 0
        self.malformed = 0
        self.counting = False
        self._sent: dict[str, int] = {}
        self._owed: dict[tuple[str, int], int] = {}  # counted late, may still arrive
        # subscribed up front, before the liveliness token: nothing of tick 0 is missed
        self._subs = {kx: _TickedSubscription(inner.subscribe(kx), self) for kx in key_exprs}

    def publish(self, topic: str, payload: bytes) -> None:
        prefix = f"{TOPIC_PREFIX}/{self.robot}/"
        channel = topic[len(prefix) :] if topic.startswith(prefix) else topic
        self._sent[channel] = self._sent.get(channel, 0) + 1
        self.inner.publish(topic, wrap_broadcast(BroadcastHeader(self.robot, self.tick), payload))

    def subscribe(self, key_expr: str) -> Subscription:
        sub = self._subs.get(key_expr)
        if sub is None:
            sub = self._subs[key_expr] = _TickedSubscription(self.inner.subscribe(key_expr), self)
        return sub

    def take_sent(self) -> tuple[SentCount, ...]:
        """What was broadcast while answering ``tick``, per channel; resets the counts."""
        out = tuple(SentCount(self.robot, self.tick, ch, n) for ch, n in sorted(self._sent.items()))
        self._sent = {}
        return out

    def await_announced(self, view: WorldView, until: float) -> None:
        """Wait (until monotonic ``until``) for the broadcasts ``view`` says were sent."""
        tick = view.tick - 1
        want: list[tuple[_TickedSubscription, str, int]] = []
        for c in view.broadcasts:
            if c.tick != tick or c.robot not in _neighbours(view) or c.robot == self.robot:
                continue
            topic = topic_for(c.robot, c.channel)
            sub = next((s for s in self._subs.values() if key_matches(s.key_expr, topic)), None)
            if sub is not None:
                want.append((sub, topic, c.count))
        while True:
            for sub in {id(w[0]): w[0] for w in want}.values():
                sub.pull()
            missing = [(sub, topic, n - sub.count(topic, tick)) for sub, topic, n in want
                       if sub.count(topic, tick) < n]  # fmt: skip
            left = until - time.monotonic()
            if not missing or left <= 0:
                break
            missing[0][0].wait(left)  # wakes when a sample arrives there: no busy loop
        self._owed = {k: v for k, v in self._owed.items() if v > 0 and k[1] > tick - 100}
        for _, topic, short in missing:
            self.late += short
            self._owed[(topic, tick)] = self._owed.get((topic, tick), 0) + short

    def begin(self, view: WorldView) -> None:
        """Start answering ``view``: broadcasts of earlier ticks become due."""
        self.tick = view.tick
        self._audible[view.tick] = _neighbours(view)
        for t in [t for t in self._audible if t < view.tick - 100]:
            del self._audible[t]

    def admit(self, header: BroadcastHeader, topic: str) -> bool:
        """Whether a due broadcast reaches the agent; counts it if it is late.

        One of tick t arriving after the agent decided tick t + 1 is *late*: counted
        (unless already counted as missing then) and heard now; unless its sender was
        out of range at t + 1, when the in-process rule drops it unheard.
        """
        t = header.tick
        if header.robot == self.robot or t >= self.tick - 1 or not self.counting:
            return True
        heard_then = self._audible.get(t + 1)
        if heard_then is not None and header.robot not in heard_then:
            return False
        key = (topic, t)
        if self._owed.get(key, 0) > 0:
            self._owed[key] -= 1
        else:
            self.late += 1
        return True

    def close(self) -> None:
        """The owner closes the inner bus."""

    def close_subscriptions(self) -> None:
        for sub in self._subs.values():
            sub.close()


def _neighbours(view: WorldView) -> frozenset[str]:
    """The robots an agent hears at a view's tick: those it senses (the neighbour set)."""
    return frozenset(d.name for d in view.robots)
