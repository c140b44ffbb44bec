"""Zenoh and fault options shared by ``ltlfleet sim`` and ``ltlfleet agent``.

Every option maps onto one Zenoh configuration key (see docs/distributed.md and
:class:`~ltlfleet.transport.zenoh_bus.ZenohSettings`); multicast scouting stays off
unless ``--multicast-scouting`` is given.
"""

from __future__ import annotations

import argparse
import signal
from types import FrameType
from typing import Any

from pydantic import ValidationError

from ltlfleet.cli._options import (
    nonnegative_int,
    nonnegative_seconds,
    positive_seconds,
    unit_fraction,
)
from ltlfleet.errors import ScenarioError
from ltlfleet.runtime.distributed import LOCKSTEP_ZENOH_CONFIG
from ltlfleet.transport.zenoh_bus import ZenohSettings
from ltlfleet.world.config import RuntimeParams

__all__ = ["add_fault_arguments", "add_zenoh_arguments", "runtime_params", "zenoh_settings"]


def add_zenoh_arguments(p: argparse.ArgumentParser, *, default_mode: str) -> None:
    g = p.add_argument_group("zenoh network")
    g.add_argument("--mode", choices=("peer", "client", "router"), default=default_mode,
                   help=f"zenoh mode (default: {default_mode})")  # fmt: skip
    g.add_argument("--tls-root-ca", metavar="PEM", help="CA certificate that signs the peers")
    g.add_argument("--tls-cert", metavar="PEM", help="this process's certificate")
    g.add_argument("--tls-key", metavar="PEM", help="this process's private key")
    g.add_argument("--tls-mtls", action="store_true", help="require client certificates")
    g.add_argument("--user", help="user name for zenoh user/password authentication")
    g.add_argument("--password", help="password for zenoh user/password authentication")
    g.add_argument("--auth-dictionary", metavar="FILE",
                   help="file of user:password lines a listener accepts")  # fmt: skip
    g.add_argument("--multicast-scouting", action="store_true",
                   help="let zenoh discover peers by UDP multicast (off by default)")  # fmt: skip
    g.add_argument("--zenoh-config", action="append", default=[], metavar="KEY=JSON5",
                   help="any other zenoh configuration key, e.g. "
                   "transport/unicast/lowlatency=true (repeatable)")  # fmt: skip


def add_fault_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("faults and clock (override the scenario's runtime: section)")
    g.add_argument("--drop-fraction", type=unit_fraction, metavar="F",
                   help="drop this share of messages")  # fmt: skip
    g.add_argument("--delay", type=nonnegative_seconds, metavar="S",
                   help="delay messages by S seconds")  # fmt: skip
    g.add_argument("--delay-fraction", type=unit_fraction, metavar="F",
                   help="share of messages delayed")  # fmt: skip
    g.add_argument("--fault-seed", type=nonnegative_int, metavar="N",
                   help="seed of the fault draws")  # fmt: skip
    g.add_argument("--tick-timeout", type=positive_seconds, metavar="S",
                   help="wall-clock wait for the agents' commands of one tick")  # fmt: skip
    g.add_argument("--real-time", action="store_true", help="pace the clock at wall time")
    g.add_argument("--runtime-json", metavar="JSON", help=argparse.SUPPRESS)


def runtime_params(args: argparse.Namespace, base: RuntimeParams) -> RuntimeParams:
    """The scenario's runtime parameters with the command-line overrides applied."""
    try:
        if args.runtime_json:
            base = RuntimeParams.model_validate_json(args.runtime_json)
        updates: dict[str, Any] = {}
        for attr, key in (("drop_fraction", "drop_fraction"), ("delay", "delay_s"),
                          ("delay_fraction", "delay_fraction"), ("fault_seed", "fault_seed"),
                          ("tick_timeout", "tick_timeout_s")):  # fmt: skip
            value = getattr(args, attr, None)
            if value is not None:
                updates[key] = value
        if getattr(args, "real_time", False):
            updates["real_time"] = True
        if not updates:
            return base
        return RuntimeParams.model_validate({**base.model_dump(), **updates})
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(x) for x in first["loc"])
        raise ScenarioError(f"runtime.{where}: {first['msg']}") from None


def zenoh_settings(
    args: argparse.Namespace, *, listen: tuple[str, ...] = (), connect: tuple[str, ...] = ()
) -> ZenohSettings:
    # the no-drop queue settings of a local run, then the user's keys, which win
    extra = list(LOCKSTEP_ZENOH_CONFIG)
    for item in args.zenoh_config:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ScenarioError(f"--zenoh-config {item!r}: expected KEY=JSON5")
        extra.append((key, value))
    try:
        return ZenohSettings(
            mode=args.mode, listen=listen, connect=connect,
            multicast_scouting=args.multicast_scouting, tls_root_ca=args.tls_root_ca,
            tls_cert=args.tls_cert, tls_key=args.tls_key, tls_mtls=args.tls_mtls,
            user=args.user, password=args.password, auth_dictionary=args.auth_dictionary,
            extra=tuple(extra),
        )  # fmt: skip
    except ValueError as exc:
        raise ScenarioError(str(exc)) from None


def _terminate(signum: int, frame: FrameType | None) -> None:
    del frame
    raise SystemExit(128 + signum)


def exit_on_sigterm() -> None:
    """Turn SIGTERM into SystemExit, so a stopped process closes its Zenoh session cleanly."""
    signal.signal(signal.SIGTERM, _terminate)
