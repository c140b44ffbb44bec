"""What ``ltlfleet run`` and its distributed and ROS 2 variants print and write: the summary
table, report.json and the figures."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from ltlfleet.cli._console import table_console
from ltlfleet.errors import ScenarioError
from ltlfleet.io.report import build_report, write_report
from ltlfleet.runtime.runner import RunResult
from ltlfleet.world.scenario import Scenario


def _fmt(x: Any) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "NO"
    if isinstance(x, float):
        return f"{x:.3f}"
    return str(x)



def summary_table(report: dict[str, Any]) -> Table:
    """The per-robot summary the command prints."""
    t = Table(title=f"{report['scenario'] or 'run'}: {report['duration_s']:g} s, "
              f"seed {report['seed']}")  # fmt: skip
    cols = [
        ("robot", "name"), ("strategy", "strategy"), ("satisfied", "satisfied"),
        ("cycles", "suffix_cycles"), ("replans", "replans"), ("traps", "trap_entries"),
        ("collisions", "collisions"), ("min d robot", "min_dist_robot_m"),
        ("min d human", "min_dist_human_m"), ("max |v|", "max_abs_v"), ("max |w|", "max_abs_w"),
    ]  # fmt: skip
    for head, _ in cols:
        t.add_column(head, justify="left" if head in ("robot", "strategy") else "right")
    for r in report["robots"]:
        t.add_row(*(_fmt(r[key]) for _, key in cols))
    return t



def write_outputs(
    result: RunResult, scenario: Scenario, out: Path, *, animate: bool = False
) -> tuple[dict[str, Any], Path]:
    """report.json, trajectories.png (and trajectories.gif with ``animate``)."""
    from ltlfleet.io.plot_run import plot_run


    report = build_report(result, scenario)
    write_report(report, out / "report.json")
    png = plot_run(result, scenario, out / "trajectories.png")
    if animate:
        from ltlfleet.io.animate import animate_run


        animate_run(result, scenario, out / "trajectories.gif")
    return report, png



def report_and_print(
    args: argparse.Namespace, result: RunResult, scenario: Scenario, out: Path,
    console: Console | None,
) -> None:  # fmt: skip
    """Write the outputs of a finished run and print its summary (as ``ltlfleet run`` does)."""
    try:
        report, png = write_outputs(result, scenario, out, animate=args.animate)
    except OSError as exc:
        raise ScenarioError(f"cannot write to {out}: {exc}") from None
    print_summary(args, report, png, out, console)



def print_summary(
    args: argparse.Namespace, report: dict[str, Any], png: Path, out: Path,
    console: Console | None,
) -> None:  # fmt: skip
    """The table (unless quiet), the totals line and the paths written."""
    if console is not None:
        table_console().print(summary_table(report))
    totals = report["totals"]
    print(
        f"collisions {totals['collisions']}, replans {totals['replans_total']}, "
        f"all satisfied: {'yes' if totals['all_satisfied'] else 'no'}"
    )
    print(f"report: {out / 'report.json'}")
    print(f"figure: {png}")
    if args.animate:
        print(f"animation: {out / 'trajectories.gif'}")
