"""The live protocol: what clients may send, what the server sends."""

from __future__ import annotations

import json

import pytest

from ltlfleet.adapters.web.protocol import (
    PROTOCOL,
    ProtocolError,
    frame_message,
    parse_client,
    plan_message,
    world_message,
)
from ltlfleet.runtime.setup import prepare
from ltlfleet.sim.world import initial_world
from support.live import live_scenario

ROBOTS = ["rosie0", "rosie1"]
REGIONS = ["R1", "R15"]


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("not json", "not JSON"),
        ("[1, 2]", "JSON object"),
        ('{"type": "fly"}', "unknown message type 'fly'"),
        ('{"robot": "rosie0"}', "unknown message type None"),
        ('{"type": "takeover"}', "robot: expected a non-empty string"),
        ('{"type": "takeover", "robot": "wally"}', "no robot named 'wally'"),
        ('{"type": "drive", "robot": "rosie0", "v_mps": "fast", "w_radps": 0}', "v_mps"),
        ('{"type": "drive", "robot": "rosie0", "v_mps": 0.1}', "w_radps"),
        ('{"type": "drive", "robot": "rosie0", "v_mps": true, "w_radps": 0}', "v_mps"),
        ('{"type": "task", "robot": "rosie0", "ltl": ""}', "ltl: expected a non-empty"),
        ('{"type": "block", "region": "R99"}', "no region named 'R99'"),
        ('{"type": "speed", "speed": 100}', "speed: expected 0"),
        ('{"type": "pause", "token": 5}', "token: expected a string"),
    ],
)
def test_malformed_messages_are_refused_with_the_field_named(text: str, error: str) -> None:
    with pytest.raises(ProtocolError, match=error.replace("(", r"\(")):
        parse_client(text, ROBOTS, REGIONS)


def test_well_formed_messages_parse() -> None:
    m = parse_client('{"type": "task", "robot": "rosie1", "ltl": "<> R1", "token": "t"}',
                     ROBOTS, REGIONS)  # fmt: skip
    assert (m.type, m.robot, m.ltl, m.token) == ("task", "rosie1", "<> R1", "t")
    assert parse_client('{"type": "block", "region": "R15"}', ROBOTS, REGIONS).region == "R15"
    assert parse_client('{"type": "speed", "speed": 0}', ROBOTS, REGIONS).speed == 0.0
    assert parse_client('{"type": "pause"}', ROBOTS, REGIONS).type == "pause"


def test_server_messages_carry_what_the_page_draws() -> None:
    prep = prepare(live_scenario())
    model = prep.model
    world = world_message(model, duration_s=30, drivable=[True, False], token=False)
    assert world["type"] == "world" and world["protocol"] == PROTOCOL == 1
    assert [r["name"] for r in world["robots"]] == ["rosie0", "rosie1"]
    assert world["robots"][1]["drivable"] is False and len(world["regions"]) == 30
    assert world["regions"][0]["polygon"] == [[0, 0], [1, 0], [1, 1], [0, 1]]
    ctx = prep.contexts[0]
    plan = plan_message("rosie0", "[]<> R8 && []<> R20", ctx.task, prep.plans[0],
                        ctx.task.initial_buchi(0), model.workspace)  # fmt: skip
    assert plan["targets"] == ["R8", "R20"] and plan["prefix"][0] == "R1"
    assert len(plan["path_xy"]) == len(plan["prefix"]) + len(plan["suffix"]) - 1
    import numpy as np

    w = initial_world(model, np.random.default_rng(0))
    frame = frame_message(w, model, modes=["autonomous", "human"], cycles=[0, 1], events=[],
                          status="running")  # fmt: skip
    r0 = frame["robots"][0]
    assert (r0["x_m"], r0["y_m"], r0["region"], frame["robots"][1]["mode"]) == (
        0.5, 0.5, "R1", "human")
    assert frame["people"][0]["name"] == "walker"
    json.dumps(frame, allow_nan=False)
