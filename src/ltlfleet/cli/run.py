"""``ltlfleet run SCENARIO``: simulate a scenario, print a summary, write report and figures.

Writes ``DIR/report.json`` (schema: docs/report.md), ``DIR/trajectories.png`` and, with
``--animate``, ``DIR/trajectories.gif``. ``--strategy`` overrides the scenario's
strategy, ``--duration`` and ``--seed`` its duration and seed, ``--shield on|off``
its ``shield.enabled`` (off: the unshielded baseline). The exit status is 0
when the run completed, whatever it measured (read the report for that).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ltlfleet.cli._options import (
    add_budget_argument,
    budget_overrides,
    nonnegative_int,
    positive_seconds,
)
from ltlfleet.cli._outputs import print_summary, write_outputs
from ltlfleet.cli._progress import stage
from ltlfleet.errors import ScenarioError
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import STRATEGIES
from ltlfleet.world.config import BASELINES
from ltlfleet.world.scenario import Scenario, check_sizes

__all__ = ["execute", "register"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "run",
        help="simulate a scenario and write report.json and trajectories.png",
        description="Simulate a scenario in-process; write report.json, trajectories.png "
        "(and an animated GIF with --animate) to the output directory.",
    )
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    p.add_argument("--duration", type=positive_seconds, default=None, metavar="S",
                   help="seconds to simulate")  # fmt: skip
    p.add_argument("--seed", type=nonnegative_int, default=None, metavar="N", help="random seed")
    p.add_argument(
        "--out", type=Path, default=None, metavar="DIR",
        help="output directory (default: ltlfleet-runs/<scenario name>)",
    )  # fmt: skip
    p.add_argument(
        "--strategy", default=None, metavar="NAME",
        help="override the scenario's strategy: " + ", ".join(sorted(STRATEGIES)),
    )  # fmt: skip
    p.add_argument(
        "--shield", choices=("on", "off"), default=None,
        help="safety shield on every robot (default: the scenario's shield.enabled, on)",
    )  # fmt: skip
    p.add_argument("--animate", action="store_true", help="also write trajectories.gif")
    p.add_argument("--quiet", action="store_true", help="no progress bar or table")
    add_budget_argument(p)
    from ltlfleet.cli._distributed import add_distributed_arguments  # distributed runtime

    add_distributed_arguments(p)
    p.add_argument("--ros", action="store_true",
                   help="over ROS 2: the simulator node here, one ros-agent process per robot "
                   "(docs/ros2.md; needs the ros extra)")
    from ltlfleet.cli._live import add_live_arguments  # live view, MCAP (issue 16)

    add_live_arguments(p)
    p.set_defaults(func=_handler)


def execute(
    scenario: Scenario,
    out: Path,
    *,
    duration_s: float | None = None,
    seed: int | None = None,
    strategy: str | None = None,
    animate: bool = False,
    scenario_dir: Path = Path("."),
    console: Console | None = None,
) -> tuple[RunResult, dict[str, Any], Path]:
    """Run, write the outputs to ``out``; return the result, the report and the PNG path."""
    check_sizes(scenario, duration_s=duration_s)
    with stage("compiling the product automata and planning", quiet=console is None):
        prep = prepare(scenario, strategy=strategy, scenario_dir=scenario_dir, seed=seed)
    total = scenario.duration_s if duration_s is None else duration_s
    if console is None:
        result = run_scenario(
            scenario, duration_s=duration_s, seed=seed, prepared=prep, scenario_dir=scenario_dir
        )
    else:
        columns = (TextColumn("simulating"), BarColumn(), TextColumn("{task.completed:.0f}/"
                   "{task.total:.0f} s"), TimeElapsedColumn())  # fmt: skip
        with Progress(*columns, console=console, transient=True) as bar:
            task = bar.add_task("run", total=total)
            every = max(1, round(1.0 / scenario.dt_s))
            ticks = [0]

            def tick(t: float) -> None:
                ticks[0] += 1
                if ticks[0] % every == 0:
                    bar.update(task, completed=t)

            result = run_scenario(
                scenario, duration_s=duration_s, seed=seed, prepared=prep,
                scenario_dir=scenario_dir, on_tick=tick,
            )  # fmt: skip
    report, png = write_outputs(result, scenario, out, animate=animate)
    return result, report, png


def with_shield(scenario: Scenario, choice: str | None, strategy: str | None = None) -> Scenario:
    """The scenario with ``shield.enabled`` set from ``--shield on|off`` (None: unchanged,
    except that ``--strategy`` naming a baseline turns it off unless the file sets
    ``shield.enabled``, the rule a baseline named by ``strategy:`` in the file follows:
    docs/baselines.md)."""
    if choice is None:
        if strategy not in BASELINES or "enabled" in scenario.shield.model_fields_set:
            return scenario
        choice = "off"
    shield = scenario.shield.model_copy(update={"enabled": choice == "on"})
    return scenario.model_copy(update={"shield": shield})


def _handler(args: argparse.Namespace) -> int:
    with stage(f"loading {args.scenario} (building the workspace)", quiet=args.quiet):
        scenario = load_scenario(args.scenario, budgets=budget_overrides(args))
    scenario = with_shield(scenario, args.shield, args.strategy)
    check_sizes(scenario, duration_s=args.duration)
    stem = scenario.name or args.scenario.stem
    out = args.out if args.out is not None else Path("ltlfleet-runs") / stem
    console = None if args.quiet else Console(stderr=True)
    from ltlfleet.cli._live import run_live_command, wants_live

    if wants_live(args):
        return run_live_command(args, scenario, out, console)
    if args.distributed:  # one process per robot over Zenoh (H8)
        from ltlfleet.cli._distributed import run_distributed_command

        return run_distributed_command(args, scenario, out, console)
    if args.ros:  # the simulator node here, one ros-agent process per robot (I15)
        from ltlfleet.cli.ros_sim import run_ros_command

        return run_ros_command(args, scenario, out, console)
    try:
        _, report, png = execute(
            scenario, out, duration_s=args.duration, seed=args.seed, strategy=args.strategy,
            animate=args.animate, scenario_dir=args.scenario.parent, console=console,
        )  # fmt: skip
    except OSError as exc:
        raise ScenarioError(f"cannot write to {out}: {exc}") from None
    print_summary(args, report, png, out, console)
    return 0
