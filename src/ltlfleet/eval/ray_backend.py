"""The Ray backend of ``ltlfleet eval --ray``: the one module that imports Ray.

Ray is the optional extra ``ray`` and is imported only when this backend runs, so
``ltlfleet --help`` never loads it. Each episode is one Ray task running
:func:`~ltlfleet.eval.local.run_timed` (the pure episode, timed in the worker), so a
record is the same as the local backend's, timing aside.

Where it runs (:func:`ray_session`): a Ray instance this process has already started
or joined; else the cluster at ``RAY_ADDRESS`` when that is set (``ray start --head``
on one machine, ``ray start --address=HEAD:6379`` on the others); else a new local
instance that stays on this machine: usage statistics off
(``RAY_USAGE_STATS_ENABLED=0``), no dashboard, every service on 127.0.0.1, ``num_cpus``
= ``--workers``, worker output not forwarded to the console. A local instance is shut
down when the batch ends.
"""

from __future__ import annotations

import logging
import os
import re
import socket
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from itertools import islice
from typing import Any

from ltlfleet.errors import LtlfleetError, ScenarioError
from ltlfleet.eval.local import Outcome, run_timed
from ltlfleet.eval.spec import EpisodeSpec

__all__ = ["LOOPBACK", "check_reachable", "iter_ray", "ray_session", "start_local"]

LOOPBACK = "127.0.0.1"
# read by Ray when it is imported, so set before the first import of a local instance:
# no usage statistics; the node address resolves to the loopback address, not the
# machine's network address
_LOCAL_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
_QUIET: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.ERROR}
_OBJECT_STORE_BYTES = 128 * 1024 * 1024  # records are small; keep shared memory modest


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ScenarioError(
            "--ray: ray is not installed; install it with: pip install 'ltlfleet[ray]'"
        ) from None
    return ray


_HOST_PORT = re.compile(r"^(?P<host>[\w.\-]+|\[[0-9A-Fa-f:.]+\]):(?P<port>\d{1,5})$")


def check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fail at once, naming ``RAY_ADDRESS``, when a ``host:port`` address does not accept
    a connection (Ray itself would retry for ever, logging every few seconds). Other
    forms (``auto``, ``ray://...``) are left to Ray."""
    m = _HOST_PORT.match(address.strip())
    if m is None:
        return
    host = m["host"].strip("[]")
    try:
        socket.create_connection((host, int(m["port"])), timeout=timeout_s).close()
    except OSError as exc:
        raise LtlfleetError(
            f"--ray: cannot reach the Ray cluster at RAY_ADDRESS={address} "
            f"({exc.strerror or exc}); start it with `ray start --head`, or unset RAY_ADDRESS "
            "for a local instance"
        ) from None


def _set_local_env() -> None:
    for key, value in _LOCAL_ENV.items():
        os.environ.setdefault(key, value)


def _is_loopback(address: str) -> bool:
    m = _HOST_PORT.match(address.strip())
    host = m["host"].strip("[]") if m else ""
    return host == "localhost" or host == "::1" or host.startswith("127.")


def start_local(num_cpus: int) -> Any:
    """Start a local Ray instance on this machine only (see the module docstring)."""
    if "ray" not in sys.modules:
        _set_local_env()
    ray = _import_ray()
    ctx = ray.init(address="local", num_cpus=num_cpus, include_dashboard=False,
                   _node_ip_address=LOOPBACK, object_store_memory=_OBJECT_STORE_BYTES,
                   **_QUIET)  # fmt: skip
    node = ctx.address_info.get("node_ip_address")
    if node != LOOPBACK:
        ray.shutdown()
        raise LtlfleetError(
            f"--ray: the local Ray instance came up on {node}, not {LOOPBACK}; import ltlfleet "
            "before ray, or set RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0 before starting Python"
        )
    return ray


@contextmanager
def ray_session(workers: int) -> Iterator[Any]:
    """The ``ray`` module, connected (this process's instance, ``RAY_ADDRESS``, or a new
    local one with ``workers`` CPUs); an instance connected here is shut down after."""
    ray = _import_ray() if "ray" in sys.modules else None
    if ray is not None and ray.is_initialized():
        yield ray
        return
    address = os.environ.get("RAY_ADDRESS")
    if address:
        if _is_loopback(address) and "ray" not in sys.modules:
            _set_local_env()  # else Ray turns 127.0.0.1 into the machine's network address
        ray = _import_ray()
        check_reachable(address)
        try:
            ray.init(address=address, **_QUIET)
        except ConnectionError as exc:
            raise LtlfleetError(f"--ray: cannot reach the Ray cluster at RAY_ADDRESS={address}: "
                                f"{exc}") from None  # fmt: skip
    else:
        ray = start_local(workers)
    try:
        yield ray
    finally:
        ray.shutdown()


def iter_ray(specs: Sequence[EpisodeSpec], *, workers: int = 1) -> Iterator[Outcome]:
    """Timed outcomes (backend ``ray``) in the order they finish, at most twice the
    cluster's CPUs in flight."""
    if not specs:
        return
    with ray_session(workers) as ray:
        task = ray.remote(num_cpus=1)(run_timed)
        cpus = int(ray.cluster_resources().get("CPU", workers))
        queue = iter(specs)
        pending = {task.remote(s, "ray"): s for s in islice(queue, 2 * max(cpus, 1))}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                spec = pending.pop(ref)
                try:
                    out: Outcome = ray.get(ref)
                except Exception as exc:  # a lost worker or node, not an episode's error
                    raise LtlfleetError(
                        f"--ray: the task of episode {spec.id} failed ({type(exc).__name__}); "
                        "the episodes finished so far are kept: run again to resume"
                    ) from None
                nxt = next(queue, None)
                if nxt is not None:
                    pending[task.remote(nxt, "ray")] = nxt
                yield out
