"""``ltlfleet sim SCENARIO --listen tcp/HOST:PORT``: the simulator and clock of a distributed run.

Runs the simulated world and people, publishes each robot's pose, region, Büchi set and
detections every tick, waits for the agents' commands (``ltlfleet agent``, one per
robot, started elsewhere) up to the tick deadline, and writes ``DIR/report.json``
(with a ``transport`` section: late and dropped messages, latencies) and
``DIR/trajectories.png``. ``ltlfleet run --distributed`` is :mod:`ltlfleet.cli._distributed`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console

from ltlfleet.cli._distributed import progress_bar, write_distributed_outputs
from ltlfleet.cli._netopts import (
    add_fault_arguments,
    add_zenoh_arguments,
    exit_on_sigterm,
    runtime_params,
    zenoh_settings,
)
from ltlfleet.cli._options import (
    add_budget_argument,
    budget_overrides,
    nonnegative_int,
    positive_seconds,
)
from ltlfleet.cli._progress import stage
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.distributed import faulty
from ltlfleet.runtime.sim_server import SimServer
from ltlfleet.transport.wire import Topics
from ltlfleet.transport.zenoh_bus import ZenohBus
from ltlfleet.world.scenario import check_sizes

__all__ = ["register"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "sim",
        help="run the simulator and clock of a distributed run (agents connect to it)",
        description="Run the simulated world and the shared clock over Zenoh; agents "
        "(ltlfleet agent) connect to it. Writes report.json and trajectories.png.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--listen", action="append", required=True, metavar="ENDPOINT",
                   help="zenoh endpoint to listen on, e.g. tcp/0.0.0.0:7447")  # fmt: skip
    p.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                   help="also connect to these endpoints")  # fmt: skip
    p.add_argument("--duration", type=positive_seconds, default=None, metavar="S",
                   help="seconds to simulate")  # fmt: skip
    p.add_argument("--seed", type=nonnegative_int, default=None, metavar="N", help="random seed")
    p.add_argument("--strategy", default=None, metavar="NAME",
                   help="strategy name recorded in the report (the agents choose theirs)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="output directory (default: ltlfleet-runs/<scenario name>)")
    p.add_argument("--wait-agents", type=positive_seconds, default=None, metavar="S",
                   help="wait this long for every agent (default: runtime.startup_timeout_s)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_budget_argument(p)
    add_zenoh_arguments(p, default_mode="router")
    add_fault_arguments(p)
    from ltlfleet.cli._live import add_watch_arguments  # live view, watch only (issue 16)

    add_watch_arguments(p)
    p.set_defaults(func=_handler)


def _handler(args: argparse.Namespace) -> int:
    exit_on_sigterm()
    with stage(f"loading {args.scenario} (building the workspace)", quiet=args.quiet):
        sc = load_scenario(args.scenario, budgets=budget_overrides(args))
    check_sizes(sc, duration_s=args.duration)
    params = runtime_params(args, sc.runtime)
    stem = sc.name or args.scenario.stem
    out = args.out if args.out is not None else Path("ltlfleet-runs") / stem
    settings = zenoh_settings(args, listen=tuple(args.listen), connect=tuple(args.connect))
    raw = ZenohBus(settings)
    topics = Topics()
    seed = sc.seed if args.seed is None else args.seed
    bus, injected = faulty(raw, params, role=0, seed=seed, topics=topics)
    console = None if args.quiet else Console(stderr=True)
    try:
        server = SimServer(sc, bus, duration_s=args.duration, seed=seed, strategy=args.strategy,
                           params=params, topics=topics, injected_drops=injected)  # fmt: skip
        if console is not None:
            console.print(f"waiting for {len(sc.robots)} agent(s) on {', '.join(args.listen)}")
        from ltlfleet.cli._live import finish_watch, start_watch_for

        watch = start_watch_for(args, sc, server.side.model, server.side.plans, server.duration_s)
        server.before_tick = None if watch is None else watch.session
        server.wait_for_agents(args.wait_agents)
        total = sc.duration_s if args.duration is None else args.duration
        bar, task = progress_bar(console, total)
        if bar is not None:
            server.on_tick = lambda t: bar.update(task, completed=t)
            bar.start()
        try:
            result = server.run()
        finally:
            if bar is not None:
                bar.stop()
        server.close()
    finally:
        bus.close()
    report, png = write_distributed_outputs(result, server.stats, sc, out)
    tr = report["transport"]
    print(f"collisions {report['totals']['collisions']}, late {tr['late']}, "
          f"dropped {tr['dropped']}, all satisfied: "
          f"{'yes' if report['totals']['all_satisfied'] else 'no'}")  # fmt: skip
    print(f"report: {out / 'report.json'}")
    print(f"figure: {png}")
    finish_watch(watch)
    return 0
