"""``ltlfleet agent SCENARIO --robot NAME --connect tcp/HOST:PORT``: one robot's agent.

Joins the Zenoh network at the given endpoint (a client of the simulator's router by
default), declares its liveliness token and serves its robot -- planning, coordination
and control -- on the simulator's clock until the simulator says the run is done.
Started by ``ltlfleet run --distributed``, or by hand on another host (docs/distributed.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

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
from ltlfleet.errors import EXIT_RUN_INCOMPLETE
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.agent_process import prepare_agent, run_agent
from ltlfleet.runtime.distributed import faulty
from ltlfleet.transport.wire import Topics
from ltlfleet.transport.zenoh_bus import ZenohBus

__all__ = ["register"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "agent",
        help="run one robot's agent against a simulator over Zenoh",
        description="Run one robot's agent (planning, coordination, control) on the "
        "simulator's clock over Zenoh.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file (the simulator's)")
    p.add_argument("--robot", required=True, metavar="NAME", help="which robot to serve")
    p.add_argument("--connect", action="append", required=True, metavar="ENDPOINT",
                   help="zenoh endpoint of the simulator, e.g. tcp/127.0.0.1:7447")  # fmt: skip
    p.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="also listen here (peer mode)")  # fmt: skip
    p.add_argument("--strategy", default=None, metavar="NAME", help="override the strategy")
    p.add_argument("--seed", type=nonnegative_int, default=None, metavar="N",
                   help="the run's seed (fault draws, sampling trees); default: the scenario's")
    p.add_argument("--sim-timeout", type=positive_seconds, default=30.0, metavar="S",
                   help="give up when the simulator is silent this long")  # fmt: skip
    add_budget_argument(p)
    add_zenoh_arguments(p, default_mode="client")
    add_fault_arguments(p)
    p.set_defaults(func=_handler)


def _handler(args: argparse.Namespace) -> int:
    exit_on_sigterm()
    sc = load_scenario(args.scenario, budgets=budget_overrides(args))
    params = runtime_params(args, sc.runtime)
    robot = sc.robot(args.robot).name
    seed = sc.seed if args.seed is None else args.seed
    parts = prepare_agent(sc, robot, strategy=args.strategy,
                          scenario_dir=args.scenario.resolve().parent, seed=seed)  # fmt: skip
    settings = zenoh_settings(args, listen=tuple(args.listen), connect=tuple(args.connect))
    raw = ZenohBus(settings)
    topics = Topics()
    bus, injected = faulty(raw, params, role=1 + sc.robot_index(robot), seed=seed, topics=topics)
    try:
        summary = run_agent(sc, robot, bus, topics=topics, sim_timeout_s=args.sim_timeout,
                            injected_drops=injected, parts=parts)  # fmt: skip
    finally:
        bus.close()
    resumed = summary.resumed_at_tick
    note = "" if resumed is None else f", resumed at tick {resumed}"
    print(f"agent {robot}: {summary.reason} after {summary.ticks} ticks{note}", file=sys.stderr)
    return 0 if summary.reason == "done" else EXIT_RUN_INCOMPLETE
