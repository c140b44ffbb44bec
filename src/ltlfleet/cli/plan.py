"""``ltlfleet plan``: the optimal prefix-suffix plan of every robot of a scenario.

Usage::

    ltlfleet plan examples/patrol_r8_r20.yaml              # a table
    ltlfleet plan examples/paper_four_tasks.yaml --robot rosie1 --json
    ltlfleet plan examples/patrol_avoid_r15.yaml --plot plan.png

JSON (``--json``) is an object ``{"scenario": path, "gamma": g, "robots": [...]}`` with,
per robot: ``robot``, ``start`` (region name), ``prefix`` and ``suffix`` (region names;
the prefix ends where the suffix starts, and the suffix is a cycle that returns from its
last region to its first), ``prefix_cost``, ``suffix_cost``, ``cost`` (= prefix_cost +
gamma * suffix_cost, metres), ``trap_regions`` (names, for the start Büchi set),
``buchi_states`` and ``product_states``. An infeasible task exits with status 3 and a
one-line reason.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ltlfleet.cli._options import add_budget_argument, budget_overrides
from ltlfleet.cli._progress import stage

__all__ = ["plan_json", "register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``plan`` command to the ``ltlfleet`` dispatcher."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "plan",
        help="optimal prefix-suffix plans of a scenario's robots",
        description="Compute each robot's optimal plan (prefix + gamma * suffix) and traps.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--robot", action="append", metavar="NAME", help="only this robot (repeatable)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--plot", type=Path, metavar="FILE.png", help="draw the plans to a PNG file")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    add_budget_argument(p)
    p.set_defaults(func=run)


def plan_json(scenario_path: str, scenario: Any, plans: Any) -> dict[str, Any]:
    """The JSON document for ``plans`` (a sequence of RobotPlan)."""
    ts = scenario.transition_system()
    robots = []
    for rp in plans:
        prefix, suffix = rp.plan.names(ts.names)
        robots.append(
            {
                "robot": rp.robot,
                "start": ts.names[rp.start_region],
                "prefix": list(prefix),
                "suffix": list(suffix),
                "prefix_cost": rp.plan.prefix_cost,
                "suffix_cost": rp.plan.suffix_cost,
                "cost": rp.plan.cost,
                "trap_regions": sorted((ts.names[r] for r in rp.trap_regions), key=_natural),
                "buchi_states": rp.task.num_buchi,
                "product_states": rp.task.num_states,
            }
        )
    return {"scenario": scenario_path, "gamma": scenario.gamma, "robots": robots}


def _natural(name: str) -> tuple[str, int]:
    head = name.rstrip("0123456789")
    tail = name[len(head) :]
    return (head, int(tail) if tail else -1)


def _short(names: list[str], keep: int = 12, sep: str = " ") -> str:
    """A path for the table: long ones keep their ends (the JSON has them in full)."""
    if len(names) <= keep:
        return sep.join(names)
    head, tail = names[: keep - 4], names[-3:]
    return sep.join(head) + f"{sep}… ({len(names)} regions) …{sep}" + sep.join(tail)


def _table(doc: dict[str, Any]) -> None:
    from rich.table import Table

    from ltlfleet.cli._console import table_console

    table = Table(title=f"plans for {doc['scenario']} (gamma = {doc['gamma']:g})")
    for col in (
        "robot",
        "start",
        "prefix",
        "suffix (cycle)",
        "prefix m",
        "suffix m",
        "cost",
        "traps",
    ):
        table.add_column(col, overflow="fold")
    for r in doc["robots"]:
        table.add_row(
            r["robot"],
            r["start"],
            _short(r["prefix"]),
            _short(r["suffix"]) + " ↺",
            f"{r['prefix_cost']:.2f}",
            f"{r['suffix_cost']:.2f}",
            f"{r['cost']:.2f}",
            _short(r["trap_regions"], sep=", ") or "-",
        )
    table_console().print(table)


def run(args: argparse.Namespace) -> int:
    from ltlfleet.io.scenario import load_scenario
    from ltlfleet.planning import plan_robots

    quiet = getattr(args, "quiet", False)
    with stage(f"loading {args.scenario} (building the workspace)", quiet=quiet):
        scenario = load_scenario(args.scenario, budgets=budget_overrides(args))
    with stage("compiling the product automata and planning", quiet=quiet):
        plans = plan_robots(scenario, args.robot)
    doc = plan_json(str(args.scenario), scenario, plans)
    if args.json:
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        _table(doc)
    if args.plot:
        from ltlfleet.io.plot_plan import plot_plans

        plot_plans(args.plot, scenario, plans)
        if not args.json:
            print(f"wrote {args.plot}")
    return 0
