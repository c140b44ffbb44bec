"""The live server over real loopback sockets: page, protocol errors, tokens, one driver per
robot, and a viewer that never reads does not hold the run back."""

from __future__ import annotations

import itertools
import json
import threading
import urllib.request
from collections.abc import Iterator
from typing import Any

import pytest
from websockets.sync.client import connect

from ltlfleet.adapters.web.live import LiveOptions, LiveRun, start_live
from ltlfleet.adapters.web.protocol import ClientMessage
from ltlfleet.runtime.setup import prepare, run_scenario
from support.live import live_scenario


@pytest.fixture
def live() -> Iterator[LiveRun]:
    sc = live_scenario(duration_s=5)
    run = start_live(prepare(sc), LiveOptions(port=0, speed=0.0), duration_s=5)
    run.session.paused = True  # held at tick 0 until a test resumes it
    yield run
    run.server.stop()


def _run_in_thread(run: LiveRun) -> tuple[threading.Thread, list[Any]]:
    out: list[Any] = []
    sc = run.prepared.scenario
    t = threading.Thread(target=lambda: out.append(
        run_scenario(sc, prepared=run.prepared, before_tick=run.session)), daemon=True)
    t.start()
    return t, out


def _ws(run: LiveRun) -> Any:
    return connect(f"ws://127.0.0.1:{run.server.port}/ws", open_timeout=5)


def _until(ws: Any, kind: str, **match: Any) -> dict[str, Any]:
    for _ in range(500):
        m = json.loads(ws.recv(timeout=10))
        if m["type"] == kind and all(m.get(k) == v for k, v in match.items()):
            return m
    raise AssertionError(f"no {kind} message")


def test_the_page_is_served_from_the_package_and_needs_nothing_else(live: LiveRun) -> None:
    base = f"http://127.0.0.1:{live.server.port}"
    html = urllib.request.urlopen(base + "/").read().decode()
    assert "live.js" in html and "live.css" in html and "http" not in html.replace(
        'xmlns="http://www.w3.org/2000/svg"', "")
    js = urllib.request.urlopen(base + "/live.js").read().decode()
    assert "http://" not in js.replace('"http://www.w3.org/2000/svg"', "")
    with pytest.raises(urllib.error.HTTPError):
        urllib.request.urlopen(base + "/secret")


def test_errors_change_nothing_and_one_driver_per_robot(live: LiveRun) -> None:
    thread, _ = _run_in_thread(live)
    with _ws(live) as a, _ws(live) as b:
        assert _until(a, "world")["protocol"] == 1
        a.send("{not json")
        assert "not JSON" in _until(a, "error")["message"]
        a.send(json.dumps({"type": "warp"}))
        assert "unknown message type" in _until(a, "error")["message"]
        a.send(json.dumps({"type": "takeover", "robot": "rosie0"}))
        assert _until(a, "ack", of="takeover")["robot"] == "rosie0"
        b.send(json.dumps({"type": "takeover", "robot": "rosie0"}))
        assert "driven by another viewer" in _until(b, "error")["message"]
        b.send(json.dumps({"type": "drive", "robot": "rosie0", "v_mps": 0.1, "w_radps": 0}))
        assert "take rosie0 over first" in _until(b, "error")["message"]
        a.send(json.dumps({"type": "handback", "robot": "rosie0"}))
        _until(a, "ack", of="handback")
        b.send(json.dumps({"type": "takeover", "robot": "rosie0"}))
        assert _until(b, "ack", of="takeover")["robot"] == "rosie0"
        a.send(json.dumps({"type": "task", "robot": "rosie1", "ltl": "[]<> (R1 &&"}))
        err = _until(a, "error", of="task")
        assert err["column"] >= 1 and err["robot"] == "rosie1"
        a.send(json.dumps({"type": "resume"}))
        thread.join(timeout=60)
    kinds = [r["type"] for r in live.session.records]
    assert kinds == ["takeover", "handback", "takeover"]
    for _ in range(100):  # b's disconnect hands rosie0 back
        if not live.server.drivers:
            break
        threading.Event().wait(0.05)
    assert live.server.drivers == {}


def test_control_needs_the_token_viewing_does_not() -> None:
    sc = live_scenario(duration_s=1)
    run = start_live(prepare(sc), LiveOptions(port=0, require_token=True, speed=0.0),
                     duration_s=1)  # fmt: skip
    run.session.paused = True
    thread, _ = _run_in_thread(run)
    try:
        token = run.server.token
        assert token and f"?token={token}" in run.url
        assert run.url.startswith("http://127.0.0.1:")  # loopback unless --host says otherwise
        with _ws(run) as ws:
            assert _until(ws, "world")["token_required"] is True
            ws.send(json.dumps({"type": "pause"}))
            assert "valid token is required" in _until(ws, "error")["message"]
            ws.send(json.dumps({"type": "pause", "token": "wrong"}))
            assert "valid token is required" in _until(ws, "error")["message"]
            ws.send(json.dumps({"type": "resume", "token": token}))
            assert _until(ws, "ack", of="resume")
            thread.join(timeout=60)
    finally:
        run.server.stop()


def test_a_non_loopback_host_implies_a_token() -> None:
    from ltlfleet.adapters.web.live import _token
    from ltlfleet.adapters.web.server import is_loopback

    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.0.2.1")
    assert _token(LiveOptions()) is None  # loopback: no token unless asked
    assert _token(LiveOptions(require_token=True))  # --token without a value: made up
    assert _token(LiveOptions(token="abc")) == "abc"
    made = _token(LiveOptions(host="0.0.0.0"))  # not bound here: only the rule is checked
    assert made is not None and len(made) >= 16


def test_a_viewer_that_never_reads_gets_frames_dropped_not_queued(live: LiveRun) -> None:
    thread, out = _run_in_thread(live)
    with _ws(live) as reader, connect(
        f"ws://127.0.0.1:{live.server.port}/ws", max_queue=1, close_timeout=1
    ) as idle:
        _until(reader, "world")
        live.session.paused = False
        live.server.inbox.put((0, ClientMessage("resume")))
        thread.join(timeout=60)
        assert out and out[0].trace.times_s.shape[0] == 51  # the run went to its end
        for v in list(live.server._viewers.values()):
            kinds = [json.loads(t)["type"] for t in v.outbox]
            # never two frames in a row: frames are replaced, not queued
            assert all(not (a == b == "frame") for a, b in itertools.pairwise(kinds))
        _until(reader, "status", state="finished")
        del idle
