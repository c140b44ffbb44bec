"""The live-view options of ``ltlfleet run``: ``--live [--host H] [--port P] [--token [T]]``,
``--speed X``, ``--mcap FILE``, ``--foxglove [PORT]``, ``--replay-inputs FILE`` (docs/live.md).

With ``--live`` the run is served to the page at ``http://H:P/`` (127.0.0.1:8765 by
default), paced at real time unless ``--speed`` says otherwise (0: as fast as
possible), and the page stays up after the run, showing its final state, until the
command is interrupted (Ctrl-C). The page's inputs are written to
``DIR/human_inputs.json``; ``--replay-inputs FILE`` applies such a file to a run.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.console import Console

from ltlfleet.errors import MissingExtraError, ScenarioError
from ltlfleet.runtime.tick_hook import chain
from ltlfleet.world.scenario import Scenario

__all__ = [
    "add_live_arguments", "add_watch_arguments", "finish_watch", "run_live_command",
    "start_watch_for", "wants_live",
]  # fmt: skip


def add_watch_arguments(p: argparse.ArgumentParser) -> Any:
    """The live-view options that ``ltlfleet sim`` has too; returns their group."""
    g = p.add_argument_group("live view (docs/live.md)")
    g.add_argument("--live", action="store_true",
                   help="serve the run to a browser page (in-process: with takeover, task "
                   "changes and blocks; distributed: to watch it)")  # fmt: skip
    g.add_argument("--host", default="127.0.0.1",
                   help="address the page is served on (default 127.0.0.1; any other "
                   "address requires a token)")  # fmt: skip
    g.add_argument("--port", type=int, default=8765, help="port of the page (default 8765)")
    g.add_argument("--token", nargs="?", const="", default=None, metavar="TOKEN",
                   help="require TOKEN (made up when omitted, printed) on control messages")
    g.add_argument("--speed", type=float, default=None, metavar="X",
                   help="with --live: x real time, 0.25..8, or 0 for as fast as possible "
                   "(default 1)")  # fmt: skip
    return g


def add_live_arguments(p: argparse.ArgumentParser) -> None:
    """Add the live-view, recording and replay options to ``ltlfleet run``'s parser."""
    g = add_watch_arguments(p)
    g.add_argument("--replay-inputs", type=Path, default=None, metavar="FILE",
                   help="apply a human_inputs.json written by a live run")
    g.add_argument("--mcap", type=Path, default=None, metavar="FILE",
                   help="record the run as MCAP with Foxglove schemas (extra: foxglove)")
    g.add_argument("--foxglove", type=int, nargs="?", const=8766, default=None, metavar="PORT",
                   help="serve the run live to Foxglove on --host:PORT (default 8766)")


def wants_live(args: argparse.Namespace) -> bool:
    """Whether ``ltlfleet run`` must take the live path (a hook on the runner)."""
    return bool(args.live or args.replay_inputs is not None or args.mcap is not None
                or args.foxglove is not None)  # fmt: skip


def _speed(args: argparse.Namespace) -> float:
    speed = 1.0 if args.speed is None else float(args.speed)
    if speed != 0.0 and not 0.25 <= speed <= 8.0:
        raise ScenarioError(f"--speed {speed:g}: expected 0 (as fast as possible) or 0.25..8")
    return speed


def run_live_command(
    args: argparse.Namespace, sc: Scenario, out: Path, console: Console | None
) -> int:
    """The body of ``ltlfleet run --live`` (or ``--replay-inputs``)."""
    from ltlfleet.cli._outputs import report_and_print
    from ltlfleet.runtime.setup import prepare, run_scenario

    if args.distributed:
        return _distributed(args, sc, out, console)
    prep = prepare(sc, strategy=args.strategy, scenario_dir=args.scenario.parent, seed=args.seed)
    duration = sc.duration_s if args.duration is None else args.duration
    hooks: list[Any] = []
    live = None
    if args.replay_inputs is not None:
        from ltlfleet.adapters.web.changes import changes_for, read_records, replay_hook
        from ltlfleet.runtime.remote_input import with_remote_inputs

        prep, remote = with_remote_inputs(prep)
        hooks.append(replay_hook(changes_for(prep, remote), read_records(args.replay_inputs)))
    elif args.live:
        live = _start(args, prep, duration)
        prep = live.prepared
        hooks.append(live.session)
        print(f"live view: {live.url}", flush=True)
    sinks = _foxglove(args, hooks)
    try:
        result = run_scenario(sc, duration_s=args.duration, seed=args.seed, prepared=prep,
                              scenario_dir=args.scenario.parent,
                              before_tick=chain(*hooks))  # fmt: skip
    finally:
        if sinks:
            from ltlfleet.adapters.foxglove import close_sinks

            close_sinks(sinks)
    report_and_print(args, result, sc, out, console)
    if args.mcap is not None:
        print(f"mcap: {args.mcap}")
    if live is not None:
        print(f"human inputs: {live.write_inputs(out)}")
        print(f"run finished; the page stays up at {live.url} (Ctrl-C to stop)", flush=True)
        live.serve_forever()
    return 0


def _distributed(
    args: argparse.Namespace, sc: Scenario, out: Path, console: Console | None
) -> int:
    """``ltlfleet run --distributed --live``: the page watches and paces the run."""
    from ltlfleet.cli._distributed import run_distributed_command
    from ltlfleet.runtime.sim_server import world_model

    if args.mcap is not None or args.foxglove is not None or args.replay_inputs is not None:
        raise ScenarioError("--mcap, --foxglove and --replay-inputs work in-process only "
                            "(drop --distributed)")  # fmt: skip
    side = world_model(sc, strategy=args.strategy)
    duration = sc.duration_s if args.duration is None else args.duration
    watch = start_watch_for(args, sc, side.model, side.plans, duration)
    status = run_distributed_command(args, sc, out, console, before_tick=watch.session
                                     if watch is not None else None)  # fmt: skip
    finish_watch(watch)
    return status


def start_watch_for(
    args: argparse.Namespace, sc: Scenario, model: Any, plans: Any, duration_s: float
) -> Any:
    """With ``--live``: serve a run whose agents are elsewhere (watch and pace it only)."""
    if not args.live:
        return None
    from ltlfleet.adapters.web.live import LiveOptions, start_watch

    opts = LiveOptions(args.host, args.port, args.token or None, args.token is not None,
                       _speed(args))  # fmt: skip
    try:
        watch = start_watch(model, plans, [r.task for r in sc.robots], opts,
                            duration_s=duration_s)  # fmt: skip
    except OSError as exc:
        raise ScenarioError(f"--live: cannot serve on {args.host}:{args.port}: "
                            f"{exc.strerror or exc} (choose another --port)") from None
    print(f"live view (watch only: the agents run in other processes): {watch.url}", flush=True)
    return watch


def finish_watch(watch: Any) -> None:
    """Keep the page of a watched run up until interrupted (nothing without ``--live``)."""
    if watch is not None:
        print(f"run finished; the page stays up at {watch.url} (Ctrl-C to stop)", flush=True)
        watch.serve_forever()


def _foxglove(args: argparse.Namespace, hooks: list[Any]) -> list[Any]:
    if args.mcap is None and args.foxglove is None:
        return []
    from ltlfleet.adapters.foxglove import open_log

    try:
        log, sinks = open_log(mcap=args.mcap, foxglove_port=args.foxglove, host=args.host)
    except OSError as exc:
        raise ScenarioError(f"--mcap {args.mcap}: cannot write: {exc}") from None
    if args.foxglove is not None:
        print(f"foxglove: ws://{args.host}:{args.foxglove} (subprotocol foxglove.sdk.v1)",
              flush=True)  # fmt: skip
    hooks.append(log)
    return sinks


def _start(args: argparse.Namespace, prep: Any, duration: float) -> Any:
    try:
        from ltlfleet.adapters.web.live import LiveOptions, start_live
    except ModuleNotFoundError as exc:  # pragma: no cover - depends on the install
        raise MissingExtraError(str(exc.name), "live") from None
    token = args.token or None
    opts = LiveOptions(args.host, args.port, token, args.token is not None, _speed(args))
    try:
        return start_live(prep, opts, duration_s=duration)
    except OSError as exc:
        why = exc.strerror or exc
        raise ScenarioError(
            f"--live: cannot serve on {args.host}:{args.port}: {why} (choose another --port)"
        ) from None
