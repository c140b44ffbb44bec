"""``ltlfleet run --distributed``: one agent process per robot over Zenoh on loopback, and the
options and outputs it shares with ``ltlfleet sim``."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ltlfleet.cli._console import table_console
from ltlfleet.cli._netopts import (
    add_fault_arguments,
    runtime_params,
)
from ltlfleet.errors import ScenarioError
from ltlfleet.io.report import build_report, write_report
from ltlfleet.runtime.distributed import AgentRestart, run_distributed
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.sim_server import TransportStats
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario


def parse_restart(text: str) -> AgentRestart:
    """``ROBOT@KILL[:RESTART]`` (simulated seconds) -> :class:`AgentRestart`."""
    robot, sep, times = text.partition("@")
    kill, _, again = times.partition(":")
    try:
        if not sep or not robot:
            raise ValueError
        return AgentRestart(robot, float(kill), float(again) if again else None)
    except ValueError:
        raise ScenarioError(f"--kill-agent {text!r}: expected ROBOT@KILL_S[:RESTART_S]") from None



def write_distributed_outputs(
    result: RunResult, transport: TransportStats, sc: Scenario, out: Path, *,
    animate: bool = False,
) -> tuple[dict[str, Any], Path]:  # fmt: skip
    """report.json (with its ``transport`` section), trajectories.png (and .gif)."""
    from ltlfleet.io.plot_run import plot_run


    report = build_report(result, sc)
    report["transport"] = transport.to_json()
    try:
        write_report(report, out / "report.json")
        png = plot_run(result, sc, out / "trajectories.png")
        if animate:
            from ltlfleet.io.animate import animate_run


            animate_run(result, sc, out / "trajectories.gif")
    except OSError as exc:
        raise ScenarioError(f"cannot write to {out}: {exc}") from None
    return report, png



def progress_bar(console: Console | None, total: float) -> tuple[Any, Any]:
    if console is None:
        return None, None
    columns = (TextColumn("simulating (distributed)"), BarColumn(),
               TextColumn("{task.completed:.0f}/{task.total:.0f} s"), TimeElapsedColumn())
    bar = Progress(*columns, console=console, transient=True)
    return bar, bar.add_task("run", total=total)



def execute_distributed(
    sc: Scenario,
    scenario_path: Path,
    out: Path,
    *,
    duration_s: float | None = None,
    seed: int | None = None,
    strategy: str | None = None,
    params: RuntimeParams | None = None,
    restarts: tuple[AgentRestart, ...] = (),
    console: Console | None = None,
    animate: bool = False,
    before_tick: Any = None,
) -> tuple[dict[str, Any], Path]:
    """``ltlfleet run --distributed``: one agent process per robot on loopback."""
    total = sc.duration_s if duration_s is None else duration_s
    bar, task = progress_bar(console, total)


    def tick(t: float) -> None:
        if bar is not None:
            bar.update(task, completed=t)


    if bar is not None:
        bar.start()
    try:
        run = run_distributed(
            sc, scenario_path, duration_s=duration_s, seed=seed, strategy=strategy,
            params=params, log_dir=out / "logs", restarts=restarts, on_tick=tick,
            before_tick=before_tick,
        )  # fmt: skip
    finally:
        if bar is not None:
            bar.stop()
    return write_distributed_outputs(run.result, run.transport, sc, out, animate=animate)



def add_distributed_arguments(p: argparse.ArgumentParser) -> None:
    """The ``--distributed`` options of ``ltlfleet run``."""
    p.add_argument("--distributed", action="store_true",
                   help="one process per robot over Zenoh on loopback (docs/distributed.md)")
    p.add_argument("--kill-agent", action="append", default=[], metavar="ROBOT@T[:T2]",
                   help="with --distributed: kill ROBOT's agent at sim time T, restart at T2")
    add_fault_arguments(p)



def run_distributed_command(
    args: argparse.Namespace, sc: Scenario, out: Path, console: Console | None,
    before_tick: Any = None,
) -> int:  # fmt: skip
    """The body of ``ltlfleet run --distributed``: run, write, print the summary."""
    from ltlfleet.cli._outputs import summary_table


    params = runtime_params(args, sc.runtime)
    restarts = tuple(parse_restart(t) for t in args.kill_agent)
    report, png = execute_distributed(
        sc, args.scenario, out, duration_s=args.duration, seed=args.seed,
        strategy=args.strategy, params=params, restarts=restarts, console=console,
        animate=args.animate, before_tick=before_tick,
    )  # fmt: skip
    if console is not None:
        table_console().print(summary_table(report))
    totals, tr = report["totals"], report["transport"]
    print(f"collisions {totals['collisions']}, replans {totals['replans_total']}, "
          f"all satisfied: {'yes' if totals['all_satisfied'] else 'no'}")  # fmt: skip
    print(f"messages: late {tr['late']}, dropped {tr['dropped']}, "
          f"latency median {_ms(tr['latency_s']['median'])}, p99 {_ms(tr['latency_s']['p99'])}")
    print(f"report: {out / 'report.json'}")
    print(f"figure: {png}")
    if args.animate:
        print(f"animation: {out / 'trajectories.gif'}")
    print(f"agent logs: {out / 'logs'}")
    return 0



def _ms(x: float | None) -> str:
    return "-" if x is None else f"{1000 * x:.2f} ms"
