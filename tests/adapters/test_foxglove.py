"""MCAP recordings with Foxglove schemas, read back with the ``mcap`` package."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ltlfleet.adapters.foxglove import close_sinks, open_log
from ltlfleet.runtime.setup import prepare, run_scenario
from support.live import live_scenario

pytest.importorskip("foxglove")
reader_mod = pytest.importorskip("mcap.reader")
decoder_mod = pytest.importorskip("mcap_protobuf.decoder")


def test_every_robots_pose_at_every_tick_is_in_the_mcap(tmp_path: Path) -> None:
    sc = live_scenario(duration_s=8)
    prep = prepare(sc)
    log, sinks = open_log(mcap=tmp_path / "run.mcap")
    result = run_scenario(sc, prepared=prep, before_tick=log)
    close_sinks(sinks)
    poses: dict[str, list[tuple[int, float, float, float]]] = {"rosie0": [], "rosie1": []}
    scene_robots: dict[int, set[str]] = {}
    status = 0
    with open(tmp_path / "run.mcap", "rb") as f:
        reader = reader_mod.make_reader(f, decoder_factories=[decoder_mod.DecoderFactory()])
        summary = reader.get_summary()
        schemas = {s.name for s in summary.schemas.values()}
        assert {"foxglove.SceneUpdate", "foxglove.PoseInFrame"} <= schemas
        for _, channel, message in reader.iter_messages(topics=["/status"]):
            assert channel.message_encoding == "json"
            doc = json.loads(message.data)
            assert [r["name"] for r in doc["robots"]] == ["rosie0", "rosie1"]
            status += 1
        topics = ["/scene", "/robots/rosie0/pose", "/robots/rosie1/pose"]
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=topics):
            if channel.topic.startswith("/robots/"):
                name = channel.topic.split("/")[2]
                p = decoded.pose
                theta = 2 * np.arctan2(p.orientation.z, p.orientation.w)
                poses[name].append((message.log_time, p.position.x, p.position.y, theta))
                assert decoded.frame_id == "world"
            else:
                ids = {e.id for e in decoded.entities if e.id.startswith("robot/")}
                scene_robots[message.log_time] = ids
    ticks = result.trace.times_s.shape[0]
    assert status == ticks and len(scene_robots) == ticks
    assert all(ids == {"robot/rosie0", "robot/rosie1"} for ids in scene_robots.values())
    for i, name in enumerate(("rosie0", "rosie1")):
        got = np.array(sorted(poses[name]))
        assert got.shape[0] == ticks  # one pose per tick, the final one included
        np.testing.assert_allclose(got[:, 0], np.round(result.trace.times_s * 1e9))
        np.testing.assert_allclose(got[:, 1:3], result.trace.robots[:, i, 0:2], atol=1e-12)
        np.testing.assert_allclose(np.cos(got[:, 3] - result.trace.robots[:, i, 2]), 1.0,
                                   atol=1e-9)  # fmt: skip


def test_the_sdk_server_speaks_foxglove_sdk_v1_and_advertises_the_channels() -> None:
    import socket

    from websockets.sync.client import connect

    with socket.socket() as s:  # a free loopback port for the SDK's server
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log, sinks = open_log(foxglove_port=port)
    try:
        sc = live_scenario(duration_s=0.5)
        run_scenario(sc, prepared=prepare(sc), before_tick=log)  # the channels exist now
        with connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"],
                     open_timeout=10) as ws:  # fmt: skip
            assert ws.subprotocol == "foxglove.sdk.v1"
            topics: set[str] = set()
            for _ in range(20):
                m = ws.recv(timeout=10)
                if isinstance(m, str):
                    doc = json.loads(m)
                    if doc.get("op") == "advertise":
                        topics |= {c["topic"] for c in doc["channels"]}
                if {"/scene", "/status", "/events", "/robots/rosie0/pose"} <= topics:
                    break
        assert {"/scene", "/status", "/events", "/robots/rosie0/pose"} <= topics
    finally:
        close_sinks(sinks)
