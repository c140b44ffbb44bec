"""``ZenohBus``: the :class:`~ltlfleet.transport.bus.Bus` protocol over Eclipse Zenoh.

This is the one module that imports ``zenoh`` (PyPI ``eclipse-zenoh``, extra ``zenoh``);
the import is lazy and a missing package raises
:class:`~ltlfleet.errors.MissingExtraError`. Topics and key expressions are the same
strings as on the in-process bus; Zenoh's own ``*`` and ``**`` do the matching.

Configuration (:class:`ZenohSettings`) is explicit by design:

* multicast scouting is **off** unless asked for (``scouting/multicast/enabled``), so a
  process only talks to the endpoints it is given;
* ``listen`` and ``connect`` endpoints (``connect/endpoints``, ``listen/endpoints``),
  e.g. ``tcp/127.0.0.1:7447`` or ``tls/robot1.lan:7447``;
* ``mode``: ``peer`` (default), ``client`` or ``router``;
* TLS: ``tls_root_ca`` -> ``transport/link/tls/root_ca_certificate``; ``tls_cert`` and
  ``tls_key`` -> ``listen_certificate`` / ``listen_private_key`` and (for mutual TLS)
  ``connect_certificate`` / ``connect_private_key``; ``tls_mtls`` ->
  ``transport/link/tls/enable_mtls``. Use ``tls/`` endpoints with these.
* user/password: ``user`` / ``password`` -> ``transport/auth/usrpwd/user`` and
  ``.../password``; a listener checks peers against ``auth_dictionary`` ->
  ``transport/auth/usrpwd/dictionary_file`` (lines ``user:password``).
* anything else: ``extra`` pairs of (key path, JSON5 value) inserted last.

Delivery: Zenoh callbacks run on Zenoh's threads and only append to a locked queue;
``drain()`` hands them to the agent loop in arrival order (per publisher, publish order).
Liveliness: ``declare_token(key)`` is a Zenoh liveliness token, withdrawn by Zenoh when
the process dies or loses its link; ``alive(key_expr)`` is kept current by a liveliness
subscriber (with history) declared on first use, seeded by a synchronous query.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import socket
import threading
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any, Literal

from ltlfleet.errors import LtlfleetError, MissingExtraError
from ltlfleet.transport.bus import (
    LivelinessToken,
    Sample,
    Subscription,
    validate_key_expr,
    validate_topic,
)

__all__ = ["ZenohBus", "ZenohSettings", "free_tcp_port", "import_zenoh"]

Mode = Literal["peer", "client", "router"]


def import_zenoh() -> Any:
    """The ``zenoh`` module, or :class:`MissingExtraError` naming the extra to install."""
    try:
        import zenoh
    except ImportError:
        raise MissingExtraError("eclipse-zenoh", "zenoh") from None
    return zenoh


def free_tcp_port(host: str = "127.0.0.1") -> int:
    """A TCP port that was free on ``host`` a moment ago (for loopback tests and runs)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((host, 0))
        port: int = sock.getsockname()[1]
    return port


@dataclass(frozen=True, slots=True)
class ZenohSettings:
    """How a process joins the Zenoh network (see the module docstring for the keys)."""

    mode: Mode = "peer"
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    multicast_scouting: bool = False
    tls_root_ca: str | None = None
    tls_cert: str | None = None
    tls_key: str | None = None
    tls_mtls: bool = False
    user: str | None = None
    password: str | None = None
    auth_dictionary: str | None = None
    express: bool = True
    extra: tuple[tuple[str, str], ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if self.mode not in ("peer", "client", "router"):
            raise ValueError(f"mode must be peer, client or router, got {self.mode!r}")
        for ep in (*self.listen, *self.connect):
            if "/" not in ep:
                raise ValueError(f"endpoint {ep!r} must look like tcp/HOST:PORT")
        if (self.user is None) != (self.password is None):
            raise ValueError("user and password must be given together")

    def json5_items(self) -> tuple[tuple[str, str], ...]:
        """The (key path, JSON value) pairs this configuration inserts, in order."""
        items: list[tuple[str, Any]] = [
            ("mode", self.mode),
            ("scouting/multicast/enabled", self.multicast_scouting),
            ("connect/endpoints", list(self.connect)),
            ("listen/endpoints", list(self.listen)),
        ]
        tls = "transport/link/tls/"
        if self.tls_root_ca is not None:
            items.append((tls + "root_ca_certificate", self.tls_root_ca))
        if self.tls_cert is not None:
            items += [(tls + "listen_certificate", self.tls_cert),
                      (tls + "connect_certificate", self.tls_cert)]
        if self.tls_key is not None:
            items += [(tls + "listen_private_key", self.tls_key),
                      (tls + "connect_private_key", self.tls_key)]
        if self.tls_mtls:
            items.append((tls + "enable_mtls", True))
        if self.user is not None:
            items += [("transport/auth/usrpwd/user", self.user),
                      ("transport/auth/usrpwd/password", self.password)]
        if self.auth_dictionary is not None:
            items.append(("transport/auth/usrpwd/dictionary_file", self.auth_dictionary))
        out = [(k, json.dumps(v)) for k, v in items]
        out.extend(self.extra)
        return tuple(out)

    def to_zenoh_config(self) -> Any:
        """A ``zenoh.Config`` with these settings inserted."""
        zenoh = import_zenoh()
        config = zenoh.Config()
        for key, value in self.json5_items():
            try:
                config.insert_json5(key, value)
            except Exception as exc:  # zenoh raises its own ZError
                raise LtlfleetError(f"zenoh configuration {key} = {value}: {exc}") from None
        return config


class _ZenohSubscription:
    __slots__ = ("_arrivals", "_closed", "_key_expr", "_lock", "_queue", "_sub")

    def __init__(self, key_expr: str, arrivals: Iterator[int]) -> None:
        self._key_expr = key_expr
        self._arrivals = arrivals
        self._lock = threading.Condition()
        self._queue: deque[Sample] = deque()
        self._closed = False
        self._sub: Any = None

    @property
    def key_expr(self) -> str:
        return self._key_expr

    def _on_sample(self, sample: Any) -> None:
        with self._lock:
            # numbered under the lock, so each queue is in arrival order
            item = Sample(str(sample.key_expr), sample.payload.to_bytes(), next(self._arrivals))
            if not self._closed:
                self._queue.append(item)
                self._lock.notify_all()

    def wait(self, timeout_s: float) -> bool:
        """Block until a sample is queued (True) or ``timeout_s`` passes (False)."""
        with self._lock:
            if not self._queue and not self._closed:
                self._lock.wait(max(0.0, timeout_s))
            return bool(self._queue)

    def drain(self) -> list[Sample]:
        with self._lock:
            out = list(self._queue)
            self._queue.clear()
        return out

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._queue.clear()
            self._lock.notify_all()
        if self._sub is not None:
            with contextlib.suppress(Exception):  # session closed: nothing to undeclare
                self._sub.undeclare()


class _LivelinessWatch:
    """The set of live tokens matching one key expression, kept current by callbacks."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.keys: set[str] = set()
        self.sub: Any = None

    def on_sample(self, sample: Any, put_kind: Any) -> None:
        key = str(sample.key_expr)
        with self.lock:
            if sample.kind == put_kind:
                self.keys.add(key)
            else:
                self.keys.discard(key)


class _ZenohToken:
    __slots__ = ("_token",)

    def __init__(self, token: Any) -> None:
        self._token = token

    def undeclare(self) -> None:
        if self._token is not None:
            token, self._token = self._token, None
            with contextlib.suppress(Exception):  # session already closed
                token.undeclare()


class ZenohBus:
    """A Zenoh session seen through the ``Bus`` protocol (and ``LivelinessBus``)."""

    def __init__(self, settings: ZenohSettings | None = None) -> None:
        self._zenoh = import_zenoh()
        self.settings = settings if settings is not None else ZenohSettings()
        try:
            self._session = self._zenoh.open(self.settings.to_zenoh_config())
        except LtlfleetError:
            raise
        except Exception as exc:
            raise LtlfleetError(f"cannot open a zenoh session: {exc}") from None
        self._lock = threading.Lock()
        self._publishers: dict[str, Any] = {}
        self._subs: list[_ZenohSubscription] = []
        self._tokens: list[_ZenohToken] = []
        self._watches: dict[str, _LivelinessWatch] = {}
        self._arrivals = itertools.count(1)  # shared by all subscriptions: one arrival order
        self._closed = False
        self.published = 0

    def publish(self, topic: str, payload: bytes) -> None:
        validate_topic(topic)
        with self._lock:
            if self._closed:
                raise RuntimeError("publish on a closed bus")
            pub = self._publishers.get(topic)
            if pub is None:
                pub = self._session.declare_publisher(topic, express=self.settings.express)
                self._publishers[topic] = pub
            self.published += 1
        pub.put(bytes(payload))

    def subscribe(self, key_expr: str) -> Subscription:
        validate_key_expr(key_expr)
        sub = _ZenohSubscription(key_expr, self._arrivals)
        with self._lock:
            if self._closed:
                raise RuntimeError("subscribe on a closed bus")
            sub._sub = self._session.declare_subscriber(key_expr, sub._on_sample)
            self._subs.append(sub)
        return sub

    def declare_token(self, key: str) -> LivelinessToken:
        validate_topic(key)
        token = _ZenohToken(self._session.liveliness().declare_token(key))
        with self._lock:
            self._tokens.append(token)
        return token

    def alive(self, key_expr: str) -> frozenset[str]:
        validate_key_expr(key_expr)
        with self._lock:
            watch = self._watches.get(key_expr)
            if watch is None:
                watch = _LivelinessWatch()
                put = self._zenoh.SampleKind.PUT

                def _cb(sample: Any, w: _LivelinessWatch = watch) -> None:
                    w.on_sample(sample, put)

                watch.sub = self._session.liveliness().declare_subscriber(
                    key_expr, _cb, history=True
                )
                self._watches[key_expr] = watch
                seed = True
            else:
                seed = False
        if seed:  # history arrives asynchronously; a query gives a first answer now
            for reply in self._session.liveliness().get(key_expr, timeout=1.0):
                ok = getattr(reply, "ok", None)
                if ok is not None:
                    with watch.lock:
                        watch.keys.add(str(ok.key_expr))
        with watch.lock:
            return frozenset(watch.keys)

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            subs, self._subs = self._subs, []
            tokens, self._tokens = self._tokens, []
            pubs, self._publishers = list(self._publishers.values()), {}
            watches, self._watches = list(self._watches.values()), {}
        for sub in subs:
            sub.close()
        for token in tokens:
            token.undeclare()
        for entity in [*pubs, *(w.sub for w in watches)]:
            with contextlib.suppress(Exception):  # already gone with the session
                entity.undeclare()
        self._session.close()

    def __enter__(self) -> ZenohBus:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()
