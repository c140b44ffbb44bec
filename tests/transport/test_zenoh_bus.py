"""ZenohBus on loopback: config keys, pub/sub round trip, wildcards, liveliness."""

from __future__ import annotations

import functools
import json
import shutil
import subprocess
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import pytest

from ltlfleet.errors import LtlfleetError
from ltlfleet.transport import codec
from ltlfleet.transport.bus import Bus, LivelinessBus, Sample, Subscription
from ltlfleet.transport.zenoh_bus import ZenohBus, ZenohSettings, free_tcp_port

pytest.importorskip("zenoh")


@dataclass(frozen=True, slots=True)
class _Ping:
    MESSAGE_TYPE: ClassVar[str] = "test.ping"
    SCHEMA_VERSION: ClassVar[int] = 1
    n: int


codec.register(_Ping)


def _wait(pred: Callable[[], bool], timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(0.01)
    return pred()


def _collect(sub: Subscription, n: int, skip: bytes | None = None) -> list[Sample]:
    """The first ``n`` samples ``sub`` receives, leaving out payloads equal to ``skip``."""
    got: list[Sample] = []

    def enough() -> bool:
        got.extend(s for s in sub.drain() if skip is None or bytes(s.payload) != skip)
        return len(got) >= n

    assert _wait(enough, timeout_s=20.0)
    return got


@pytest.fixture
def pair() -> Iterator[tuple[ZenohBus, ZenohBus]]:
    port = free_tcp_port()
    server = ZenohBus(ZenohSettings(listen=(f"tcp/127.0.0.1:{port}",)))
    client = ZenohBus(ZenohSettings(connect=(f"tcp/127.0.0.1:{port}",)))
    try:
        yield server, client
    finally:
        client.close()
        server.close()


def test_settings_keys() -> None:
    s = ZenohSettings(
        mode="client",
        connect=("tls/10.0.0.1:7447",),
        tls_root_ca="/ca.pem",
        tls_cert="/c.pem",
        tls_key="/k.pem",
        tls_mtls=True,
        user="u",
        password="p",
        extra=(("transport/unicast/lowlatency", "false"),),
    )
    items = dict(s.json5_items())
    assert json.loads(items["scouting/multicast/enabled"]) is False
    assert json.loads(items["mode"]) == "client"
    assert json.loads(items["connect/endpoints"]) == ["tls/10.0.0.1:7447"]
    assert json.loads(items["transport/link/tls/root_ca_certificate"]) == "/ca.pem"
    assert json.loads(items["transport/link/tls/connect_private_key"]) == "/k.pem"
    assert json.loads(items["transport/link/tls/enable_mtls"]) is True
    assert json.loads(items["transport/auth/usrpwd/user"]) == "u"
    cfg = s.to_zenoh_config()  # zenoh accepts every key
    assert json.loads(cfg.get_json("transport/auth/usrpwd/password")) == "p"
    assert json.loads(cfg.get_json("scouting/multicast/enabled")) is False
    with pytest.raises(ValueError):
        ZenohSettings(user="u")
    with pytest.raises(ValueError):
        ZenohSettings(connect=("127.0.0.1",))


def test_roundtrip_and_wildcards(pair: tuple[ZenohBus, ZenohBus]) -> None:
    server, client = pair
    assert isinstance(server, Bus) and isinstance(server, LivelinessBus)
    poses = client.subscribe("fleet/robot/*/pose")
    deep = client.subscribe("fleet/**")
    # wait until both subscriptions have propagated to the server side, through the
    # very publishers the test uses (declared on first publish), so that a slow start
    # on a loaded machine is not mistaken for a lost sample
    heard: set[str] = set()

    def probe() -> bool:
        for r in range(3):
            server.publish(f"fleet/robot/r{r}/pose", b"p")
        heard.update(s.topic for s in poses.drain())
        return len(heard) == 3 and bool(deep.drain())

    assert _wait(probe, timeout_s=20.0)
    time.sleep(0.05)
    poses.drain()
    deep.drain()
    # Paced as an agent publishes (a few samples a tick), not as one burst: the bus's
    # publishers are express with Zenoh's default congestion control, which drops a
    # sample when the transmit queue is full, and on a loaded machine a burst of 20
    # express samples can fill it before the transmit thread runs (the distributed
    # runtime tolerates drops: docs/distributed.md). Each sample still must arrive.
    for i in range(20):
        server.publish(f"fleet/robot/r{i % 3}/pose", codec.encode(_Ping(i)))
        time.sleep(0.005)
    server.publish("fleet/robot/r1/cmd", b"c")
    got = _collect(poses, 20, skip=b"p")  # a probe may still be in flight
    assert [codec.decode_as(s.payload, _Ping).n for s in got] == list(range(20))
    assert got[1].topic == "fleet/robot/r1/pose"
    seen = _collect(deep, 21, skip=b"p")
    assert seen[-1].topic == "fleet/robot/r1/cmd"
    poses.close()
    server.publish("fleet/robot/r0/pose", b"late")
    time.sleep(0.1)
    assert poses.drain() == []


def test_liveliness_follows_session(pair: tuple[ZenohBus, ZenohBus]) -> None:
    server, client = pair
    token = client.declare_token("fleet/alive/agent/r1")
    assert _wait(lambda: server.alive("fleet/alive/agent/*") == {"fleet/alive/agent/r1"})
    token.undeclare()
    assert _wait(lambda: server.alive("fleet/alive/agent/*") == frozenset())
    client.declare_token("fleet/alive/agent/r2")
    assert _wait(lambda: server.alive("fleet/alive/agent/*") == {"fleet/alive/agent/r2"})
    client.close()  # the session goes: its tokens go with it
    assert _wait(lambda: server.alive("fleet/alive/agent/*") == frozenset())


def _roundtrip(server: ZenohBus, client: ZenohBus) -> bool:
    sub = server.subscribe("t/**")

    def probe() -> bool:
        client.publish("t/x", b"hello")
        return any(s.payload == b"hello" for s in sub.drain())

    return _wait(probe, timeout_s=5.0)


def test_user_password_authentication(tmp_path: Path) -> None:
    users = tmp_path / "users.txt"
    users.write_text("rosie0:secret\n")
    ep = f"tcp/127.0.0.1:{free_tcp_port()}"
    server = ZenohBus(ZenohSettings(mode="router", listen=(ep,), auth_dictionary=str(users)))
    short = (("connect/timeout_ms", "1500"),)
    try:
        good = ZenohBus(ZenohSettings(mode="client", connect=(ep,), user="rosie0",
                                      password="secret", extra=short))  # fmt: skip
        try:
            assert _roundtrip(server, good)
        finally:
            good.close()
        with pytest.raises(LtlfleetError, match="cannot open a zenoh session"):
            ZenohBus(ZenohSettings(mode="client", connect=(ep,), user="rosie0",
                                   password="wrong", extra=short))  # fmt: skip
    finally:
        server.close()


def _make_certs(d: Path) -> bool:
    if shutil.which("openssl") is None:
        return False
    run = functools.partial(subprocess.run, check=True, capture_output=True, cwd=d)
    run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key",
         "-out", "ca.pem", "-days", "2", "-subj", "/CN=ltlfleet-test-ca"])
    run(["openssl", "req", "-newkey", "rsa:2048", "-nodes", "-keyout", "srv.key",
         "-out", "srv.csr", "-subj", "/CN=localhost"])
    (d / "ext.cnf").write_text("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
    run(["openssl", "x509", "-req", "-in", "srv.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
         "-CAcreateserial", "-out", "srv.pem", "-days", "2", "-extfile", "ext.cnf"])
    return True


def test_tls_on_loopback(tmp_path: Path) -> None:
    if not _make_certs(tmp_path):
        pytest.skip("openssl not available to make test certificates")
    ep = f"tls/localhost:{free_tcp_port()}"
    server = ZenohBus(ZenohSettings(
        mode="router", listen=(ep,), tls_root_ca=str(tmp_path / "ca.pem"),
        tls_cert=str(tmp_path / "srv.pem"), tls_key=str(tmp_path / "srv.key"),
    ))  # fmt: skip
    try:
        client = ZenohBus(ZenohSettings(mode="client", connect=(ep,),
                                        tls_root_ca=str(tmp_path / "ca.pem")))  # fmt: skip
        try:
            assert _roundtrip(server, client)
        finally:
            client.close()
        with pytest.raises(LtlfleetError):  # a client that does not trust the CA
            ZenohBus(ZenohSettings(mode="client", connect=(ep,),
                                   extra=(("connect/timeout_ms", "1500"),)))  # fmt: skip
    finally:
        server.close()
