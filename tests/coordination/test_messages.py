"""The local-trajectory message: codec round trip, dict round trip, validation."""

from __future__ import annotations

import math

import pytest

from ltlfleet.coordination import LocalTrajectory
from ltlfleet.transport import codec


def _msg(**kw: object) -> LocalTrajectory:
    base: dict[str, object] = dict(
        robot="rosie0", time_s=1.5, seq=15, points=((0.5, 0.5), (0.6, 0.5)),
        regions=("R1", "R2"), potential_m=3.0, mode="plan",
    )
    base.update(kw)
    return LocalTrajectory(**base)  # type: ignore[arg-type]


def test_codec_round_trip_is_exact_and_versioned() -> None:
    m = _msg()
    wire = codec.encode(m)
    assert b'"type":"ltlfleet.local_trajectory"' in wire and b'"v":1' in wire
    assert codec.decode(wire) == m
    inf = _msg(potential_m=math.inf, mode="hold")
    assert codec.decode(codec.encode(inf)) == inf


def test_dict_round_trip() -> None:
    m = _msg(potential_m=math.inf, mode="local")
    d = m.to_dict()
    assert d["potential_m"] == "inf"
    assert LocalTrajectory.from_dict(d) == m
    with pytest.raises(ValueError):
        LocalTrajectory.from_dict({**d, "v": 2})
    with pytest.raises(ValueError):
        LocalTrajectory.from_dict({**d, "mode": "fly"})


def test_empty_trajectory_rejected() -> None:
    with pytest.raises(ValueError):
        _msg(points=())
    with pytest.raises(ValueError):
        _msg(regions=())
