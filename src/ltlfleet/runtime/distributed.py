"""One process per robot on this machine: ``ltlfleet run SCENARIO --distributed``.

:func:`run_distributed` runs the simulator (:class:`~ltlfleet.runtime.sim_server.SimServer`)
in the calling process as a Zenoh *router* listening on ``tcp/127.0.0.1:<free port>``,
starts one ``ltlfleet agent`` process per robot (the same Python executable) as Zenoh
*clients* of that router, waits until every agent's liveliness token is up, runs the
clock, and returns the run's result and transport figures. Agents' broadcasts go
through the router, so the agents need no ports of their own.

Processes: started, watched and stopped by PID through
:class:`~ltlfleet.runtime.procs.ProcessGroup`; whatever happens (error, Ctrl-C), every
child is terminated before this function returns. Each child logs to
``LOG_DIR/<robot>.log`` (a temporary directory unless ``log_dir`` is given).

Faults: the scenario's (or the given) :class:`~ltlfleet.world.config.RuntimeParams`
reach every process. ``restarts`` schedules agent crashes for tests and demos: the
agent of ``robot`` is killed (SIGKILL) at simulated time ``kill_at_s`` and a fresh one
is started at ``restart_at_s``; the simulator halts the robot meanwhile and the new
agent resumes from the robot's current region and Büchi set.
"""

from __future__ import annotations

import contextlib
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ltlfleet.errors import LtlfleetError
from ltlfleet.runtime.procs import ProcessGroup, ltlfleet_argv
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.sim_server import SimServer, TransportStats
from ltlfleet.runtime.tick_hook import TickHook
from ltlfleet.transport.bus import Bus, LivelinessBus
from ltlfleet.transport.faults import FaultyBus
from ltlfleet.transport.wire import Topics
from ltlfleet.transport.zenoh_bus import ZenohBus, ZenohSettings, free_tcp_port
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario

__all__ = [
    "LOCKSTEP_ZENOH_CONFIG",
    "AgentRestart",
    "DistributedRun",
    "faulty",
    "run_distributed",
]


LOCKSTEP_ZENOH_CONFIG: tuple[tuple[str, str], ...] = (
    ("transport/link/tx/queue/congestion_control/drop/wait_before_drop", "1000000"),
    ("transport/link/tx/queue/size/data", "16"),
)
"""Zenoh settings of every process of a local run: do not drop a message under load.

Zenoh puts samples with *drop* congestion control: when a link's transmit queue (two
batches by default; an express message fills a batch) is still full after
``wait_before_drop`` (1 ms by default), the message is discarded. On a loaded machine
the transmit task easily misses 1 ms, and a lost view or command costs the lockstep
clock a whole tick deadline (and a fault-free run its determinism). A deeper queue and
a 1 s wait make a fault-free run lossless in practice; faults are injected on purpose
by :class:`~ltlfleet.transport.faults.FaultyBus` instead.
"""


@dataclass(frozen=True, slots=True)
class AgentRestart:
    """Kill ``robot``'s agent at ``kill_at_s`` (sim time); start a new one at ``restart_at_s``.

    The clock pauses (up to ``wait_rejoin_s`` of wall time) until the new agent's
    liveliness token is up: a lockstep clock runs far faster than a process starts, and
    the test of a rejoin should not depend on how fast this machine imports numpy.
    """

    robot: str
    kill_at_s: float
    restart_at_s: float | None = None
    wait_rejoin_s: float = 60.0


@dataclass(frozen=True, slots=True, eq=False)
class DistributedRun:
    """The result of a distributed run, its transport figures and where the logs are."""

    result: RunResult
    transport: TransportStats
    log_dir: Path
    agent_exit_codes: dict[str, int] = field(default_factory=dict)


def faulty(
    inner: LivelinessBus, params: RuntimeParams, *, role: int, seed: int, topics: Topics
) -> tuple[LivelinessBus, Callable[[], int]]:
    """Wrap ``inner`` in the faults ``params`` asks for (none: ``inner`` itself).

    ``role`` is 0 for the simulator and 1 + robot index for an agent; the generator is
    seeded with ``(fault_seed or seed, role)``, so each process draws its own faults.
    """
    if params.drop_fraction == 0 and params.delay_s == 0:
        return inner, lambda: 0
    prefixes = {
        "view": f"{topics.ns}/sim/view/",
        "command": f"{topics.ns}/agent/",
        "broadcast": f"{topics.ns}/robot/",
    }
    chosen = tuple(prefixes[c] for c in params.fault_channels)
    base = params.fault_seed if params.fault_seed is not None else seed
    bus = FaultyBus(
        inner,
        rng=np.random.default_rng([base, role]),
        drop_fraction=params.drop_fraction,
        delay_fraction=params.delay_fraction,
        delay_s=params.delay_s,
        applies_to=lambda t: t.startswith(chosen),
    )
    return bus, lambda: bus.stats.dropped


def _agent_argv(
    scenario_path: Path, robot: str, endpoint: str, *, strategy: str | None,
    params: RuntimeParams, seed: int,
) -> list[str]:  # fmt: skip
    argv = ltlfleet_argv(
        "agent", str(scenario_path), "--robot", robot, "--connect", endpoint,
        "--mode", "client", "--seed", str(seed), "--runtime-json", params.model_dump_json(),
    )  # fmt: skip
    for key, value in LOCKSTEP_ZENOH_CONFIG:
        argv += ["--zenoh-config", f"{key}={value}"]
    if strategy is not None:
        argv += ["--strategy", strategy]
    return argv


def _check_children(group: ProcessGroup, expected_dead: set[str]) -> None:
    for name, code in group.exited().items():
        if name not in expected_dead and code != 0:
            tail = group.get(name).log_tail(1500)
            raise LtlfleetError(f"agent {name} exited with status {code}:\n{tail}")


def run_distributed(
    sc: Scenario,
    scenario_path: Path,
    *,
    duration_s: float | None = None,
    seed: int | None = None,
    strategy: str | None = None,
    params: RuntimeParams | None = None,
    log_dir: Path | None = None,
    restarts: Sequence[AgentRestart] = (),
    on_tick: Callable[[float], None] | None = None,
    host: str = "127.0.0.1",
    before_tick: TickHook | None = None,
) -> DistributedRun:
    """Run ``sc`` with one agent process per robot on loopback (module docstring)."""
    rp = params if params is not None else sc.runtime
    the_seed = sc.seed if seed is None else seed
    topics = Topics()
    logs = log_dir if log_dir is not None else Path(tempfile.mkdtemp(prefix="ltlfleet-dist-"))
    endpoint = f"tcp/{host}:{free_tcp_port(host)}"
    raw = ZenohBus(ZenohSettings(mode="router", listen=(endpoint,), extra=LOCKSTEP_ZENOH_CONFIG))
    bus, injected = faulty(raw, rp, role=0, seed=the_seed, topics=topics)
    names = [r.name for r in sc.robots]
    for r in restarts:
        if r.robot not in names:
            raise LtlfleetError(f"restart of unknown robot {r.robot!r}")
    killed: set[str] = set()
    pending = sorted(restarts, key=lambda r: r.kill_at_s)
    codes: dict[str, int] = {}
    try:
        with ProcessGroup(logs) as group:

            def start(robot: str) -> None:
                group.start(robot, _agent_argv(scenario_path.resolve(), robot, endpoint,
                                               strategy=strategy, params=rp, seed=the_seed))

            server = SimServer(sc, bus, duration_s=duration_s, seed=the_seed,
                               strategy=strategy, params=rp, topics=topics,
                               injected_drops=injected)  # fmt: skip
            for robot in names:
                start(robot)
            deadline = time.monotonic() + rp.startup_timeout_s
            while server.alive_robots() != set(names):
                _check_children(group, killed)
                if time.monotonic() > deadline:
                    server.wait_for_agents(0.0)  # raises, naming the missing agents
                time.sleep(0.05)
            restarts_due: list[tuple[float, str, float]] = []

            def tick(t: float) -> None:
                while pending and pending[0].kill_at_s <= t:
                    r = pending.pop(0)
                    group.kill(r.robot)
                    killed.add(r.robot)
                    if r.restart_at_s is not None:
                        restarts_due.append((r.restart_at_s, r.robot, r.wait_rejoin_s))
                        restarts_due.sort()
                while restarts_due and restarts_due[0][0] <= t:
                    _, robot, wait_s = restarts_due.pop(0)
                    start(robot)
                    killed.discard(robot)
                    until = time.monotonic() + wait_s
                    while robot not in server.alive_robots() and time.monotonic() < until:
                        _check_children(group, killed)
                        time.sleep(0.02)
                _check_children(group, killed)
                if on_tick is not None:
                    on_tick(t)

            server.on_tick = tick
            server.before_tick = before_tick  # a watcher only: see SimServer.before_tick
            result = server.run()
            group.wait_all(timeout_s=10.0)
            codes = group.exited()
            server.close()
    finally:
        _close(bus)
    return DistributedRun(result, server.stats, logs, codes)


def _close(bus: Bus) -> None:
    with contextlib.suppress(Exception):  # best effort: the run's outcome is known
        bus.close()
