"""``ltlfleet sim SCENARIO --listen tcp/HOST:PORT``: the simulator and clock of a distributed run.

Runs the simulated world and people, publishes each robot's pose, region, Büchi set and
detections every tick, waits for the agents' commands (``ltlfleet agent``, one per
robot, started elsewhere) up to the tick deadline, and writes ``DIR/report.json``
(with a ``transport`` section: late and dropped messages, latencies) and
``DIR/trajectories.png``. :func:`execute_distributed` is ``ltlfleet run --distributed``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ltlfleet.cli._console import table_console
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
from ltlfleet.errors import ScenarioError
from ltlfleet.io.report import build_report, write_report
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.distributed import AgentRestart, faulty, run_distributed
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.sim_server import SimServer, TransportStats
from ltlfleet.transport.wire import Topics
from ltlfleet.transport.zenoh_bus import ZenohBus
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario, check_sizes

__all__ = ["execute_distributed", "parse_restart", "register", "write_outputs"]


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


def write_outputs(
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


def _progress(console: Console | None, total: float) -> tuple[Any, Any]:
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
    bar, task = _progress(console, total)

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
    return write_outputs(run.result, run.transport, sc, out, animate=animate)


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
        bar, task = _progress(console, total)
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
    report, png = write_outputs(result, server.stats, sc, out)
    tr = report["transport"]
    print(f"collisions {report['totals']['collisions']}, late {tr['late']}, "
          f"dropped {tr['dropped']}, all satisfied: "
          f"{'yes' if report['totals']['all_satisfied'] else 'no'}")  # fmt: skip
    print(f"report: {out / 'report.json'}")
    print(f"figure: {png}")
    finish_watch(watch)
    return 0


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
    from ltlfleet.cli.run import summary_table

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
