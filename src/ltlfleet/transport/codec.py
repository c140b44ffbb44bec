"""Typed, versioned messages as bytes: ``encode(msg) -> bytes`` and ``decode(bytes) -> msg``.

A message is a frozen dataclass registered under a **type name** and a **schema
version**. Its wire form is one UTF-8 JSON object (readable with ``jq`` or in Foxglove's
raw view)::

    {"data": {"robot": "rosie1", "t_s": 1.5, ...}, "type": "ltlfleet.pose", "v": 1}

Keys are sorted and separators compact, so equal messages give equal bytes.

Registering. Lower layers (``coordination``, ``sim``) cannot import this module, so a
message class names itself with two class variables and the runtime registers it::

    @dataclass(frozen=True, slots=True)
    class LocalTrajectory:
        MESSAGE_TYPE: ClassVar[str] = "ltlfleet.local_trajectory"
        SCHEMA_VERSION: ClassVar[int] = 1
        robot: str
        ...

    codec.register(LocalTrajectory)          # or register(cls, type_name=..., version=...)

``encode`` registers such a class on first use; ``decode`` only accepts types that are
registered in the decoding process (a receiver must know what it expects) and raises
:class:`~ltlfleet.errors.FormatError` for malformed JSON, an unknown type, an unknown
version of a known type, or data that does not fit the class's field types. Bump the
version whenever a field changes meaning or is removed; old versions may stay
registered with their own classes.

Field types understood (from the dataclass annotations): ``bool``, ``int``, ``float``
(non-finite values travel as ``"inf"``, ``"-inf"``, ``"nan"``), ``str``, ``None``,
unions and optionals, ``Literal``, ``Enum`` (by value), ``tuple[X, ...]``,
``tuple[X, Y]``, ``list[X]``, ``frozenset[X]`` (sorted on the wire), ``dict[str, X]``,
``dict[int, X]`` and nested dataclasses (which need not be registered themselves,
e.g. :class:`~ltlfleet.geometry.Pose`).

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True, slots=True)
... class Hello:
...     MESSAGE_TYPE: typing.ClassVar[str] = "doc.hello"
...     SCHEMA_VERSION: typing.ClassVar[int] = 1
...     name: str
...     tags: frozenset[str] = frozenset()
>>> wire = encode(Hello("r1", frozenset({"b", "a"})))
>>> wire
b'{"data":{"name":"r1","tags":["a","b"]},"type":"doc.hello","v":1}'
>>> decode(wire) == Hello("r1", frozenset({"a", "b"}))
True
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import threading
import types
import typing
from dataclasses import dataclass
from typing import Any, TypeVar

from ltlfleet.errors import FormatError

__all__ = [
    "MessageType",
    "decode",
    "decode_as",
    "encode",
    "is_registered",
    "register",
    "registered",
]

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class MessageType:
    """A registered message class with its wire name and schema version."""

    type_name: str
    version: int
    cls: type[Any]


_lock = threading.Lock()
_by_key: dict[tuple[str, int], MessageType] = {}
_by_cls: dict[type[Any], MessageType] = {}
_hints: dict[type[Any], tuple[tuple[str, Any, bool], ...]] = {}


def register(
    cls: type[T], *, type_name: str | None = None, version: int | None = None
) -> type[T]:
    """Register a frozen dataclass as a message; returns ``cls`` (usable as a decorator).

    ``type_name`` and ``version`` default to the class variables ``MESSAGE_TYPE`` and
    ``SCHEMA_VERSION``. Registering the same class twice is a no-op; a different class
    under an existing (name, version) is an error.
    """
    if not (isinstance(cls, type) and dataclasses.is_dataclass(cls)):
        raise TypeError(f"{cls!r} is not a dataclass")
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not params.frozen:
        raise TypeError(f"{cls.__qualname__} must be a frozen dataclass")
    name = type_name if type_name is not None else getattr(cls, "MESSAGE_TYPE", None)
    ver = version if version is not None else getattr(cls, "SCHEMA_VERSION", None)
    if not isinstance(name, str) or not name:
        raise TypeError(f"{cls.__qualname__}: no type name (set MESSAGE_TYPE or pass type_name)")
    if not isinstance(ver, int) or isinstance(ver, bool) or ver < 1:
        raise TypeError(f"{cls.__qualname__}: schema version must be an int >= 1, got {ver!r}")
    entry = MessageType(name, ver, cls)
    with _lock:
        old = _by_key.get((name, ver))
        if old is not None and old.cls is not cls:
            raise ValueError(
                f"message type {name!r} v{ver} is already registered to {old.cls.__qualname__}"
            )
        _by_key[(name, ver)] = entry
        _by_cls.setdefault(cls, entry)
    return cls


def is_registered(cls: type[Any]) -> bool:
    with _lock:
        return cls in _by_cls


def registered() -> tuple[MessageType, ...]:
    """Every registered message type, sorted by (name, version)."""
    with _lock:
        return tuple(sorted(_by_key.values(), key=lambda m: (m.type_name, m.version)))


# ---------------------------------------------------------------- encoding


def encode(msg: object) -> bytes:
    """The wire bytes of a message (registering its class on first use if it names itself)."""
    cls = type(msg)
    with _lock:
        entry = _by_cls.get(cls)
    if entry is None:
        if hasattr(cls, "MESSAGE_TYPE") and hasattr(cls, "SCHEMA_VERSION"):
            register(cls)
            with _lock:
                entry = _by_cls[cls]
        else:
            raise TypeError(f"{cls.__qualname__} is not a registered message type")
    body = {"type": entry.type_name, "v": entry.version, "data": _to_json(msg, cls)}
    return json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False).encode()


def _float_out(x: float) -> float | str:
    if math.isfinite(x):
        return x
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


def _to_json(value: object, tp: Any = Any) -> Any:
    """JSON form of ``value``; ``tp`` (the declared type, if known) makes ints in float
    fields travel as floats, so that equal messages always give equal bytes."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, enum.Enum):
        return _to_json(value.value)
    if isinstance(value, int):
        return float(value) if tp is float else int(value)
    if isinstance(value, float):
        return _float_out(float(value))
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        hints = {name: ftp for name, ftp, _ in _fields_of(type(value))}
        return {
            f.name: _to_json(getattr(value, f.name), hints.get(f.name, Any))
            for f in dataclasses.fields(value)
        }
    args = typing.get_args(tp)
    origin = typing.get_origin(tp)
    if origin is typing.Union or origin is types.UnionType:
        non_none = [a for a in args if a is not type(None)]
        tp = non_none[0] if len(non_none) == 1 else Any
        args, origin = typing.get_args(tp), typing.get_origin(tp)
    if isinstance(value, tuple | list):
        if origin is tuple and args and not (len(args) == 2 and args[1] is Ellipsis):
            item_tps: list[Any] = list(args) + [Any] * max(0, len(value) - len(args))
            return [_to_json(v, t) for v, t in zip(value, item_tps, strict=False)]
        item_tp = args[0] if args else Any
        return [_to_json(v, item_tp) for v in value]
    if isinstance(value, frozenset | set):
        item_tp = args[0] if args else Any
        items = [_to_json(v, item_tp) for v in value]
        return sorted(items, key=lambda v: json.dumps(v, sort_keys=True))
    if isinstance(value, dict):
        val_tp = args[1] if len(args) == 2 else Any
        return {str(k): _to_json(v, val_tp) for k, v in value.items()}
    item = getattr(value, "item", None)  # numpy scalars
    if callable(item):
        return _to_json(item(), tp)
    raise TypeError(f"cannot encode a value of type {type(value).__name__}")


# ---------------------------------------------------------------- decoding


def decode(payload: bytes) -> object:
    """The message in ``payload``; :class:`FormatError` if it is not a known, valid message."""
    try:
        body = json.loads(bytes(payload).decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise FormatError(f"message is not UTF-8 JSON: {exc}") from None
    if not isinstance(body, dict) or set(body) != {"type", "v", "data"}:
        raise FormatError("message must be an object with exactly the keys type, v, data")
    name, ver = body["type"], body["v"]
    if not isinstance(name, str) or not isinstance(ver, int) or isinstance(ver, bool):
        raise FormatError("message 'type' must be a string and 'v' an integer")
    with _lock:
        entry = _by_key.get((name, ver))
        known = sorted(v for (n, v) in _by_key if n == name)
    if entry is None:
        if known:
            raise FormatError(
                f"message type {name!r}: unsupported schema version {ver} "
                f"(this process knows {', '.join(map(str, known))})"
            )
        raise FormatError(f"unknown message type {name!r} (v{ver})")
    return _from_json(entry.cls, body["data"], name)


def decode_as(payload: bytes, cls: type[T]) -> T:
    """Like :func:`decode`, and check that the message is a ``cls``."""
    msg = decode(payload)
    if not isinstance(msg, cls):
        raise FormatError(f"expected a {cls.__qualname__} message, got {type(msg).__qualname__}")
    return msg


def _fields_of(cls: type[Any]) -> tuple[tuple[str, Any, bool], ...]:
    with _lock:
        cached = _hints.get(cls)
    if cached is not None:
        return cached
    hints = typing.get_type_hints(cls)
    out = tuple(
        (
            f.name,
            hints[f.name],
            f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING,
        )
        for f in dataclasses.fields(cls)
        if f.init
    )
    with _lock:
        _hints[cls] = out
    return out


def _fail(path: str, reason: str) -> FormatError:
    return FormatError(f"{path}: {reason}")


def _from_json(tp: Any, raw: Any, path: str) -> Any:
    if tp is Any or tp is object:
        return raw
    if tp is type(None) or tp is None:
        if raw is not None:
            raise _fail(path, "expected null")
        return None
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin is typing.Union or origin is types.UnionType:
        if raw is None and type(None) in args:
            return None
        for alt in args:
            if alt is type(None):
                continue
            try:
                return _from_json(alt, raw, path)
            except FormatError:
                continue
        raise _fail(path, f"value {raw!r} fits none of {tp}")
    if origin is typing.Literal:
        if raw not in args:
            raise _fail(path, f"expected one of {args}, got {raw!r}")
        return raw
    if tp is bool:
        if not isinstance(raw, bool):
            raise _fail(path, f"expected a boolean, got {raw!r}")
        return raw
    if tp is int:
        if not isinstance(raw, int) or isinstance(raw, bool):
            raise _fail(path, f"expected an integer, got {raw!r}")
        return raw
    if tp is float:
        if isinstance(raw, str) and raw in ("inf", "-inf", "nan"):
            return float(raw)
        if not isinstance(raw, int | float) or isinstance(raw, bool):
            raise _fail(path, f"expected a number, got {raw!r}")
        return float(raw)
    if tp is str:
        if not isinstance(raw, str):
            raise _fail(path, f"expected a string, got {raw!r}")
        return raw
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        try:
            return tp(raw)
        except ValueError:
            raise _fail(path, f"{raw!r} is not a {tp.__name__}") from None
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        return _dataclass_from_json(tp, raw, path)
    if origin in (tuple, list, frozenset, set):
        if not isinstance(raw, list):
            raise _fail(path, f"expected an array, got {raw!r}")
        if origin is tuple and not (len(args) == 2 and args[1] is Ellipsis):
            if len(args) != len(raw):
                raise _fail(path, f"expected {len(args)} items, got {len(raw)}")
            pairs = enumerate(zip(args, raw, strict=True))
            return tuple(_from_json(a, r, f"{path}[{i}]") for i, (a, r) in pairs)
        item_tp = args[0] if args else Any
        items = [_from_json(item_tp, r, f"{path}[{i}]") for i, r in enumerate(raw)]
        return origin(items)
    if origin is dict:
        if not isinstance(raw, dict):
            raise _fail(path, f"expected an object, got {raw!r}")
        key_tp, val_tp = args if args else (str, Any)
        out: dict[Any, Any] = {}
        for k, v in raw.items():
            key: Any = k
            if key_tp is int:
                try:
                    key = int(k)
                except ValueError:
                    raise _fail(path, f"key {k!r} is not an integer") from None
            out[key] = _from_json(val_tp, v, f"{path}.{k}")
        return out
    raise _fail(path, f"unsupported field type {tp!r}")


def _dataclass_from_json(cls: type[Any], raw: Any, path: str) -> Any:
    if not isinstance(raw, dict):
        raise _fail(path, f"expected an object for {cls.__qualname__}, got {raw!r}")
    fields = _fields_of(cls)
    names = {name for name, _, _ in fields}
    extra = sorted(set(raw) - names)
    if extra:
        raise _fail(path, f"unknown field(s) {', '.join(extra)} for {cls.__qualname__}")
    kwargs: dict[str, Any] = {}
    for name, tp, required in fields:
        if name not in raw:
            if required:
                raise _fail(path, f"missing field {name!r} of {cls.__qualname__}")
            continue
        kwargs[name] = _from_json(tp, raw[name], f"{path}.{name}")
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        raise _fail(path, f"invalid {cls.__qualname__}: {exc}") from None
