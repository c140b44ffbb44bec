"""The base of every scenario and configuration model: frozen, no unknown keys, sane numbers.

Numbers a user writes must be finite (``.nan`` and ``.inf`` are refused by pydantic's
``allow_inf_nan=False``) and within +-``MAX_MAGNITUDE`` (floats) or +-``MAX_INT``
(integers), anywhere in a model, nested tuples and lists included. Past those, geometry
overflows or loses every digit that matters; the limits are documented in
docs/scenarios.md ("Numbers"). A field's own range (``gt=0``, ``le=...``) comes on top.

>>> class Pose(StrictModel):
...     x_m: float
>>> Pose.model_validate({"x_m": float("nan")})  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
pydantic_core._pydantic_core.ValidationError: 1 validation error for Pose
x_m
  Input should be a finite number ...
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, field_validator

__all__ = ["MAX_INT", "MAX_MAGNITUDE", "StrictModel"]

MAX_MAGNITUDE = 1e9  # metres, seconds, gains: nothing in a scenario is meaningfully larger
MAX_INT = 2**53  # integers beyond this do not survive a round trip through a float


def _out_of_range(value: Any, where: str = "") -> str | None:
    """Why ``value`` (or a number nested in it) is out of range, or None.

    For a nested number the reason starts with its indices, ``[0][1] 1e+300 is ...``;
    the scenario's error formatter moves them into the key path.
    """
    lead = f"{where} " if where else ""
    if isinstance(value, bool):
        return None
    if isinstance(value, float) and abs(value) > MAX_MAGNITUDE:
        return f"{lead}{value:g} is out of range (numbers lie within +-{MAX_MAGNITUDE:g})"
    if isinstance(value, int) and abs(value) > MAX_INT:
        return f"{lead}{value} is out of range (integers lie within +-2**53)"
    if isinstance(value, tuple | list):
        for i, item in enumerate(value):
            why = _out_of_range(item, f"{where}[{i}]")
            if why:
                return why
    return None


class StrictModel(BaseModel):
    """Frozen, unknown keys refused, every number finite and within range."""

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    @field_validator("*", mode="after")
    @classmethod
    def _numbers_in_range(cls, value: Any) -> Any:
        why = _out_of_range(value)
        if why:
            raise ValueError(why)
        return value
