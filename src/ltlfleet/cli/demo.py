"""``ltlfleet demo``: run the paper's human-in-the-loop experiment and show where the figure is.

The experiments ship inside the package (``ltlfleet/data/``, identical copies of
``examples/paper/``), so the demo works from an installed wheel. It runs exp3 (three
robots, a person who walks and drives Rosie 1); if a strategy it needs is not
available in this build, it falls back to the next-richest experiment, and finally
to the nominal controller.
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path
from typing import Any

from rich.console import Console

from ltlfleet.cli._console import table_console
from ltlfleet.cli._options import positive_seconds
from ltlfleet.cli._outputs import summary_table
from ltlfleet.cli.run import execute
from ltlfleet.errors import ScenarioError
from ltlfleet.io.scenario import parse_scenario_text

__all__ = ["EXPERIMENTS", "packaged_experiment", "register"]

EXPERIMENTS = (
    "exp3_human_in_the_loop.yaml",
    "exp2_comm_free_human.yaml",
    "exp1_local_comm.yaml",
)


def packaged_experiment(name: str) -> str:
    """The text of a packaged paper experiment (``exp3_human_in_the_loop.yaml``, ...)."""
    return (resources.files("ltlfleet") / "data" / name).read_text(encoding="utf-8")


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "demo",
        help="run the paper's human-in-the-loop experiment and draw it",
        description="Run examples/paper/exp3_human_in_the_loop.yaml (shipped with the "
        "package) into ./ltlfleet-demo/ and print where the figure is.",
    )
    p.add_argument("--out", type=Path, default=Path("ltlfleet-demo"), metavar="DIR")
    p.add_argument("--duration", type=positive_seconds, default=None, metavar="S")
    p.add_argument("--animate", action="store_true", help="also write trajectories.gif")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=_handler)


def _handler(args: argparse.Namespace) -> int:
    console = None if args.quiet else Console(stderr=True)
    attempts = [(name, None) for name in EXPERIMENTS] + [(EXPERIMENTS[0], "nominal")]
    last: ScenarioError | None = None
    for name, strategy in attempts:
        scenario = parse_scenario_text(packaged_experiment(name), source=name)
        try:
            _, report, png = execute(
                scenario, args.out, duration_s=args.duration, strategy=strategy,
                animate=args.animate, console=console,
            )  # fmt: skip
        except ScenarioError as exc:
            if "not available" not in str(exc):
                raise
            last = exc
            continue
        if console is not None:
            table_console().print(summary_table(report))
        how = f" with the {strategy} strategy" if strategy else ""
        print(f"ran {name}{how}")
        print(f"report: {args.out / 'report.json'}")
        print(f"figure: {png}")
        return 0
    assert last is not None
    raise last
