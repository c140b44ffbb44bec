"""codec: round trips, determinism, versioning and clear errors."""

from __future__ import annotations

import enum
import json
import math
from dataclasses import dataclass
from typing import ClassVar, Literal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlfleet.errors import FormatError
from ltlfleet.geometry import Pose
from ltlfleet.transport import codec


class Mode(enum.Enum):
    AUTO = "auto"
    HUMAN = "human"


@dataclass(frozen=True, slots=True)
class Status:
    MESSAGE_TYPE: ClassVar[str] = "test.status"
    SCHEMA_VERSION: ClassVar[int] = 2
    robot: str
    t_s: float
    pose: Pose
    buchi: frozenset[int]
    path: tuple[Pose, ...] = ()
    mode: Mode = Mode.AUTO
    region: str | None = None
    kind: Literal["a", "b"] = "a"
    counts: dict[str, int] | None = None


@dataclass(frozen=True, slots=True)
class StatusV1:
    robot: str


@dataclass(frozen=True, slots=True)
class Mutable:
    x: int


def _status(**kw: object) -> Status:
    base: dict[str, object] = {
        "robot": "r1",
        "t_s": 1.25,
        "pose": Pose(1.0, 2.0, 0.5),
        "buchi": frozenset({3, 1, 2}),
    }
    base.update(kw)
    return Status(**base)  # type: ignore[arg-type]


def test_roundtrip_and_wire_form() -> None:
    msg = _status(path=(Pose(0, 0), Pose(1, 1, -1.0)), mode=Mode.HUMAN, region="R3",
                  counts={"R1": 2})
    wire = codec.encode(msg)
    body = json.loads(wire)
    assert body["type"] == "test.status" and body["v"] == 2
    assert body["data"]["buchi"] == [1, 2, 3]
    assert codec.decode(wire) == msg
    assert codec.decode_as(wire, Status) == msg
    assert codec.encode(codec.decode(wire)) == wire  # deterministic bytes


def test_non_finite_floats() -> None:
    msg = _status(t_s=math.inf)
    back = codec.decode_as(codec.encode(msg), Status)
    assert back.t_s == math.inf
    nan = codec.decode_as(codec.encode(_status(t_s=math.nan)), Status)
    assert math.isnan(nan.t_s)


def test_versions_are_distinct_types() -> None:
    codec.register(StatusV1, type_name="test.status", version=1)
    old = codec.encode(StatusV1("r9"))
    assert codec.decode(old) == StatusV1("r9")
    wire = codec.encode(_status()).replace(b'"v":2', b'"v":7')
    with pytest.raises(FormatError, match="unsupported schema version 7"):
        codec.decode(wire)


def test_unknown_type_and_malformed() -> None:
    with pytest.raises(FormatError, match="unknown message type 'nope'"):
        codec.decode(b'{"type":"nope","v":1,"data":{}}')
    with pytest.raises(FormatError, match="not UTF-8 JSON"):
        codec.decode(b"\xff\xfe")
    with pytest.raises(FormatError, match="exactly the keys"):
        codec.decode(b'{"type":"test.status"}')


def test_bad_data_names_the_path() -> None:
    good = json.loads(codec.encode(_status()))
    good["data"]["pose"]["x_m"] = "one"
    with pytest.raises(FormatError, match=r"test.status.pose.x_m: expected a number"):
        codec.decode(json.dumps(good).encode())
    good = json.loads(codec.encode(_status()))
    good["data"]["extra"] = 1
    with pytest.raises(FormatError, match="unknown field"):
        codec.decode(json.dumps(good).encode())
    del good["data"]["extra"]
    del good["data"]["robot"]
    with pytest.raises(FormatError, match="missing field 'robot'"):
        codec.decode(json.dumps(good).encode())
    good = json.loads(codec.encode(_status()))
    good["data"]["kind"] = "z"
    with pytest.raises(FormatError, match="expected one of"):
        codec.decode(json.dumps(good).encode())


def test_register_rejects_non_messages() -> None:
    @dataclass
    class Loose:
        x: int

    with pytest.raises(TypeError, match="frozen"):
        codec.register(Loose, type_name="test.loose", version=1)
    with pytest.raises(TypeError, match="not a registered"):
        codec.encode(Mutable(1))
    with pytest.raises(ValueError, match="already registered"):
        codec.register(Mutable, type_name="test.status", version=2)


@given(
    st.text(min_size=1, max_size=8),
    st.floats(allow_nan=False),
    st.frozensets(st.integers(0, 50), max_size=6),
    st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), max_size=4),
)
def test_roundtrip_property(
    robot: str, t: float, buchi: frozenset[int], pts: list[tuple[float, float]]
) -> None:
    msg = _status(robot=robot, t_s=t, buchi=buchi, path=tuple(Pose(x, y) for x, y in pts))
    assert codec.decode(codec.encode(msg)) == msg
