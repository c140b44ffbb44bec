"""The live-view options of ``ltlfleet run``: ``--live [--host H] [--port P] [--token [T]]``,
``--speed X`` (docs/live.md).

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
from ltlfleet.world.scenario import Scenario

__all__ = ["add_live_arguments", "run_live_command", "wants_live"]


def add_live_arguments(p: argparse.ArgumentParser) -> None:
    """Add the live-view options to a sub-command's parser."""
    g = p.add_argument_group("live view (docs/live.md)")
    g.add_argument("--live", action="store_true",
                   help="serve the run to a browser page, with takeover and task changes")
    g.add_argument("--host", default="127.0.0.1",
                   help="address the page is served on (default 127.0.0.1; any other "
                   "address requires a token)")  # fmt: skip
    g.add_argument("--port", type=int, default=8765, help="port of the page (default 8765)")
    g.add_argument("--token", nargs="?", const="", default=None, metavar="TOKEN",
                   help="require TOKEN (made up when omitted, printed) on control messages")
    g.add_argument("--speed", type=float, default=None, metavar="X",
                   help="with --live: x real time, 0.25..8, or 0 for as fast as possible "
                   "(default 1)")  # fmt: skip
    g.add_argument("--replay-inputs", type=Path, default=None, metavar="FILE",
                   help="apply a human_inputs.json written by a live run")


def wants_live(args: argparse.Namespace) -> bool:
    return bool(args.live or args.replay_inputs is not None)


def _speed(args: argparse.Namespace) -> float:
    speed = 1.0 if args.speed is None else float(args.speed)
    if speed != 0.0 and not 0.25 <= speed <= 8.0:
        raise ScenarioError(f"--speed {speed:g}: expected 0 (as fast as possible) or 0.25..8")
    return speed


def run_live_command(
    args: argparse.Namespace, sc: Scenario, out: Path, console: Console | None
) -> int:
    """The body of ``ltlfleet run --live`` (or ``--replay-inputs``)."""
    from ltlfleet.cli.run import report_and_print
    from ltlfleet.runtime.setup import prepare, run_scenario

    if args.distributed:
        raise ScenarioError("--live and --replay-inputs work in-process only (drop --distributed)")
    prep = prepare(sc, strategy=args.strategy, scenario_dir=args.scenario.parent, seed=args.seed)
    duration = sc.duration_s if args.duration is None else args.duration
    hook: Any
    live = None
    if args.replay_inputs is not None:
        from ltlfleet.adapters.web.changes import changes_for, read_records, replay_hook
        from ltlfleet.runtime.remote_input import with_remote_inputs

        prep, remote = with_remote_inputs(prep)
        hook = replay_hook(changes_for(prep, remote), read_records(args.replay_inputs))
    else:
        live = _start(args, prep, duration)
        prep, hook = live.prepared, live.session
        print(f"live view: {live.url}", flush=True)
    result = run_scenario(sc, duration_s=args.duration, seed=args.seed, prepared=prep,
                          scenario_dir=args.scenario.parent, before_tick=hook)  # fmt: skip
    report_and_print(args, result, sc, out, console)
    if live is not None:
        print(f"human inputs: {live.write_inputs(out)}")
        print(f"run finished; the page stays up at {live.url} (Ctrl-C to stop)", flush=True)
        live.serve_forever()
    return 0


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
