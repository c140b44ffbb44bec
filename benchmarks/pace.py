"""Pace against nominal: per family, the median ratio of a robot's first-cycle time to
its first-cycle time under ``nominal+noshield+nopeople`` on the same scenario.

Reads ``ltlfleet eval`` records (``episodes.jsonl``; several files may be given, later
records of the same episode id replace earlier ones) and prints, per family and
strategy, the median ratio over robots that complete a first cycle under both, the
number of such robots, the share of robots with a cycle where nominal without people
has one, and the mean *delay*: a robot's first-cycle time minus nominal's, a robot
without a cycle counted at :data:`MISS_S` (every robot where nominal has a cycle; in
the corridor family also over the swap episodes alone). The delay moves by seconds
where the share of cycles moves by whole robots, so it shows a change on fewer
scenarios. ``--like FILE`` keeps only the scenarios that FILE's records ran (to put a
rerun of some scenarios beside the first run of the same ones)::

    python benchmarks/pace.py s9/episodes.jsonl s9lc/episodes.jsonl
    python benchmarks/pace.py s17/episodes.jsonl s17cf/episodes.jsonl --like c17a/episodes.jsonl
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import defaultdict
from pathlib import Path

BASE = "nominal+noshield+nopeople"
MISS_S = 200.0
"""The first-cycle time counted for a robot without one (the episodes last 180 s)."""


def _records(paths: list[Path]) -> dict[str, dict]:  # type: ignore[type-arg]
    out: dict[str, dict] = {}  # type: ignore[type-arg]
    for path in paths:
        for line in path.read_text().splitlines():
            if line.strip():
                rec = json.loads(line)
                out[rec["id"]] = rec
    return out


Row = tuple[str, str, float, int, int, int, float, float]


def table(paths: list[Path], like: Path | None = None) -> list[Row]:
    """Rows (family, strategy, median ratio, robots with a ratio, cycles, base robots,
    mean delay s, mean delay s in swap episodes (nan: none))."""
    recs = _records(paths)
    if like is not None:
        keep = {rec["scenario"] for rec in _records([like]).values()}
        recs = {k: rec for k, rec in recs.items() if rec["scenario"] in keep}
    base: dict[tuple[str, str], float | None] = {}
    for rec in recs.values():
        if rec["variant"] == BASE:
            for r in rec["per_robot"]:
                base[rec["scenario"], r["name"]] = r.get("first_cycle_s")
    ratios: dict[tuple[str, str], list[float]] = defaultdict(list)
    counts: dict[tuple[str, str], list[int]] = defaultdict(lambda: [0, 0])
    delays: dict[tuple[str, str, bool], list[float]] = defaultdict(list)
    for rec in recs.values():
        if rec["variant"] == BASE or rec.get("error"):
            continue
        key = (rec["meta"]["family"], rec["variant"])
        for r in rec["per_robot"]:
            b = base.get((rec["scenario"], r["name"]))
            if b is None:
                continue
            counts[key][1] += 1
            mine = r.get("first_cycle_s")
            delays[(*key, bool(rec["meta"].get("swap")))].append((mine or MISS_S) - b)
            if mine is not None:
                counts[key][0] += 1
                ratios[key].append(mine / b)
    rows = []
    for key in sorted(counts):
        rs = ratios[key]
        med = statistics.median(rs) if rs else float("nan")
        swap = delays[(*key, True)]
        every = delays[(*key, False)] + swap
        rows.append((key[0], key[1], med, len(rs), counts[key][0], counts[key][1],
                     statistics.mean(every), statistics.mean(swap) if swap else float("nan")))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("episodes", nargs="+", type=Path, help="episodes.jsonl files")
    ap.add_argument("--like", type=Path, help="only the scenarios this file's records ran")
    args = ap.parse_args(argv)
    missing = [p for p in [*args.episodes, args.like] if p is not None and not p.is_file()]
    if missing:
        print(f"pace: no such file: {missing[0]} (give ltlfleet eval episodes.jsonl files)",
              file=sys.stderr)
        return 2
    print(f"{'family':<10} {'strategy':<18} {'median ratio':>12} {'n':>4} {'cycles':>9} "
          f"{'delay s':>8} {'swaps':>6}")
    for fam, strat, med, n, cyc, tot, delay, swap in table(args.episodes, args.like):
        print(f"{fam:<10} {strat:<18} {med:>12.2f} {n:>4} {cyc:>4}/{tot:<4} "
              f"{delay:>8.1f} {swap:>6.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
