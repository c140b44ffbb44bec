"""``ltlfleet eval``: many seeded episodes per family x strategy, in parallel processes.

Writes ``DIR/episodes.jsonl`` (one JSON record per episode, in a fixed order: the
same file for any ``--workers``), ``DIR/scenarios/*.yaml`` (each episode's scenario,
runnable with ``ltlfleet run`` and replayable with ``ltlfleet eval --replay FILE``)
and ``DIR/summary.json``, and prints the summary table (columns: docs/evaluation.md).
The exit status is 1 when some episode could not run (its record says why), else 0.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from ltlfleet.cli._console import table_console
from ltlfleet.cli._eval_report import add_report_arguments, report_from_records, write_batch_report
from ltlfleet.cli._options import (
    add_budget_argument,
    budget_overrides,
    nonnegative_int,
    positive_int,
    positive_seconds,
)
from ltlfleet.errors import ScenarioError
from ltlfleet.eval import COLUMNS, FAMILIES, EpisodeSpec, parse_strategy, run_local, summarise

__all__ = ["build_specs", "register", "replay", "summary_table"]

DEFAULT_STRATEGIES = "local-comm,comm-free,nominal"


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "eval",
        help="run seeded random episodes per family x strategy and print a summary table",
        description="Generate feasible random scenarios by family, run each under every "
        "strategy in parallel processes, write one JSON line per episode and the scenario "
        "files, print a summary table. --replay FILE reruns one kept scenario file.",
    )
    p.add_argument(
        "--families",
        default=",".join(FAMILIES),
        metavar="LIST",
        help=f"comma-separated families (default: all: {','.join(FAMILIES)})",
    )
    p.add_argument(
        "--strategies",
        default=DEFAULT_STRATEGIES,
        metavar="LIST",
        help="comma-separated strategies, each optionally with +noshield, +shield "
        f"or +nopeople (default: {DEFAULT_STRATEGIES})",
    )
    p.add_argument(
        "--episodes",
        type=positive_int,
        default=3,
        metavar="N",
        help="scenarios per family (each run under every strategy; default 3)",
    )
    p.add_argument("--seed", type=nonnegative_int, default=0, metavar="N",
                   help="base seed (default 0)")  # fmt: skip
    p.add_argument(
        "--duration",
        type=positive_seconds,
        default=180.0,
        metavar="S",
        help="simulated seconds per episode (default 180)",
    )
    p.add_argument(
        "--workers",
        type=positive_int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="worker processes (default: the number of CPUs)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("ltlfleet-eval"),
        metavar="DIR",
        help="output directory (default: ltlfleet-eval)",
    )
    p.add_argument(
        "--replay",
        type=Path,
        default=None,
        metavar="FILE",
        help="rerun one kept scenario file and print its record",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar or table")
    add_report_arguments(p)
    add_budget_argument(p)
    p.set_defaults(func=_handler)  # fmt: skip


def build_specs(
    families: str, strategies: str, episodes: int, seed: int, duration_s: float
) -> list[EpisodeSpec]:
    """Every episode of a batch, family by family, scenario by scenario, strategy by strategy."""
    fams = [f.strip() for f in families.split(",") if f.strip()]
    bad = [f for f in fams if f not in FAMILIES]
    if bad or not fams:
        raise ScenarioError(f"--families: unknown family {bad[0] if bad else '(none)'!r}; "
                            f"choose from {', '.join(FAMILIES)}")  # fmt: skip
    if episodes < 1:
        raise ScenarioError(f"--episodes must be at least 1, got {episodes}")
    strats = [parse_strategy(s) for s in strategies.split(",") if s.strip()]
    if not strats:
        raise ScenarioError("--strategies: give at least one strategy")
    return [
        EpisodeSpec(fam, k, seed, name, duration_s, **extra)
        for fam in fams
        for k in range(episodes)
        for name, extra in strats
    ]


def _fmt(x: Any) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:g}"
    return str(x)


def summary_table(rows: list[dict[str, Any]], title: str) -> Table:
    t = Table(title=title)
    for head, _ in COLUMNS:
        left = head in ("family", "strategy")
        t.add_column(head, justify="left" if left else "right", no_wrap=left)
    for row in rows:
        t.add_row(*(_fmt(row.get(key)) for _, key in COLUMNS))
    return t


def _line(record: dict[str, Any]) -> str:
    return json.dumps(record, ensure_ascii=False, allow_nan=False)


def _cpu_s() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _run_batch(args: argparse.Namespace, specs: list[EpisodeSpec]) -> list[dict[str, Any]]:
    out: Path = args.out
    scen_dir = out / "scenarios"
    try:
        scen_dir.mkdir(parents=True, exist_ok=True)
        jsonl = (out / "episodes.jsonl").open("w", encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"cannot write to {out}: {exc}") from None
    records: list[dict[str, Any]] = []
    console = None if args.quiet else Console(stderr=True)
    columns = (TextColumn("episodes"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with jsonl, Progress(*columns, console=console, disable=console is None) as bar:
        task = bar.add_task("eval", total=len(specs))
        outcomes = run_local(specs, workers=args.workers,
                             on_done=lambda _k: bar.advance(task))  # fmt: skip
        for spec, (record, text) in zip(specs, outcomes, strict=True):
            if text is not None:
                name = f"{spec.family}-{spec.index:04d}-{spec.variant}.yaml"
                (scen_dir / name).write_text(text, encoding="utf-8")
                record["scenario_file"] = f"scenarios/{name}"
            jsonl.write(_line(record) + "\n")
            jsonl.flush()
            records.append(record)
    return records


def replay(path: Path, budgets: dict[str, int] | None = None) -> dict[str, Any]:
    """The record of the kept scenario file ``path`` (or of any scenario file)."""
    from ltlfleet.eval.episode import HEADER, run_episode
    from ltlfleet.io.scenario import load_scenario

    sc = load_scenario(path, budgets=budgets)
    first = path.read_text(encoding="utf-8").split("\n", 1)[0]
    if first.startswith(HEADER):
        head = json.loads(first[len(HEADER) :])
        spec, meta = EpisodeSpec.from_dict(head["spec"]), head["meta"]
    else:
        spec = EpisodeSpec("file", 0, sc.seed, sc.strategy, sc.duration_s)
        meta = {"family": "file", "file": str(path)}
    return run_episode(sc, spec, meta)


def _handler(args: argparse.Namespace) -> int:
    status = report_from_records(args)
    if status is not None:
        return status
    if args.replay is not None:
        record = replay(args.replay, budget_overrides(args))
        print(_line(record))
        if not args.quiet:
            table_console().print(summary_table(summarise([record]), f"replay of {args.replay}"))
        return 1 if record.get("error") else 0
    if args.workers < 1:
        raise ScenarioError(f"--workers must be at least 1, got {args.workers}")
    specs = build_specs(args.families, args.strategies, args.episodes, args.seed, args.duration)
    wall0, cpu0 = time.perf_counter(), _cpu_s()
    records = _run_batch(args, specs)
    wall, cpu = time.perf_counter() - wall0, _cpu_s() - cpu0
    rows = summarise(records)
    summary = {"episodes": len(records), "rows": rows}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", "utf-8")
    if not args.quiet:
        title = f"{len(records)} episodes, {args.duration:g} s each, seed {args.seed}"
        table_console().print(summary_table(rows, title))
    errors = sum(1 for r in records if r.get("error"))
    rate = len(records) / (cpu / 60.0) if cpu > 0 else float("nan")
    print(f"{len(records)} episodes ({errors} failed) in {wall:.1f} s wall, {cpu:.1f} s CPU: "
          f"{rate:.2f} episodes per CPU-minute", file=sys.stderr)  # fmt: skip
    print(f"records: {args.out / 'episodes.jsonl'}")
    if args.report is not None:
        source = str(args.out / "episodes.jsonl")
        print(f"report: {write_batch_report(args.report, records, source)}")
    return 1 if errors else 0
