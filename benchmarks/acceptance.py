"""Issue 11's acceptance figures from an ``ltlfleet eval`` batch, as a Markdown table.

Per family and strategy (and an ``all`` row per strategy):

* robots, and the share of the robots whose run under ``nominal+noshield+nopeople``
  completes a suffix cycle that complete one under the strategy (the 95% bar);
* contacts with people of any kind per robot-hour, with the strategy's share of
  ``nominal+noshield``'s in the same family (the 20% bar);
* at-fault onsets, obstacle onsets, trap entries (the hard zeros);
* the longest ``stalled_s``, and in the ``corridor`` rows also the longest in the
  episodes that force a swap (``meta.swap``; the 60 s bar).

Then the robots that miss a cycle nominal without people completes, one line each::

    python benchmarks/acceptance.py eval-acceptance/episodes.jsonl
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

BASE = "nominal+noshield+nopeople"
UNSHIELDED = "nominal+noshield"
Record = dict[str, Any]


def records(path: Path) -> dict[tuple[str, str], Record]:
    """(scenario, variant) -> record; a later record of the same episode replaces one."""
    out: dict[tuple[str, str], Record] = {}
    for line in path.read_text().splitlines():
        if line.strip():
            rec = json.loads(line)
            out[rec["scenario"], rec["variant"]] = rec
    return out


def _person_contacts(rec: Record) -> int:
    return int(rec["totals"]["collisions_by_kind"]["person"])


class _Row:
    """The running sums of one table row."""

    def __init__(self) -> None:
        self.robots = self.base = self.hit = self.people = self.fault = 0
        self.obstacle = self.traps = 0
        self.hours = self.stall_s = 0.0
        self.swap_stall_s: float | None = None

    def add(self, rec: Record, base: Record | None) -> None:
        t = rec["totals"]
        self.robots += rec["robots"]
        self.hours += rec["robot_hours"]
        self.people += _person_contacts(rec)
        self.fault += t["collisions_at_fault"]
        self.obstacle += t["collisions_by_kind"]["obstacle"]
        self.traps += t["trap_entries"]
        self.stall_s = max(self.stall_s, t["stalled_s_max"])
        if rec["meta"].get("swap"):
            self.swap_stall_s = max(self.swap_stall_s or 0.0, t["stalled_s_max"])
        if base is None:
            return
        for mine, theirs in zip(rec["per_robot"], base["per_robot"], strict=True):
            if theirs["suffix_cycles"] >= 1:
                self.base += 1
                self.hit += mine["suffix_cycles"] >= 1

    def rate(self) -> float:
        return self.people / self.hours if self.hours else 0.0


def common(recs: dict[tuple[str, str], Record]) -> set[str]:
    """The scenarios that every variant of the file ran (a batch extended by some
    strategies only is compared on the episodes they share)."""
    variants = {v for _, v in recs}
    scenarios = {s for s, _ in recs}
    return {s for s in scenarios if all((s, v) in recs for v in variants)}


def rows(recs: dict[tuple[str, str], Record]) -> dict[tuple[str, str], _Row]:
    """(family, variant) -> row, with ``all`` rows, over the :func:`common` scenarios."""
    out: dict[tuple[str, str], _Row] = defaultdict(_Row)
    shared = common(recs)
    for (scenario, variant), rec in sorted(recs.items()):
        if rec.get("error") or variant == BASE or scenario not in shared:
            continue
        base = recs.get((scenario, BASE))
        for family in (rec["meta"]["family"], "all"):
            out[family, variant].add(rec, base)
    return out


def markdown(recs: dict[tuple[str, str], Record]) -> str:
    table = rows(recs)
    lines = ["| family | strategy | robots | cycle where nominal w/o people has one "
             "| person contacts /rh (share of unshielded nominal's) | at fault | obstacle "
             "| traps | max stall s (corridor swaps) |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for (family, variant), r in sorted(table.items(), key=lambda kv: (kv[0][0] == "all", kv[0])):
        ref = table.get((family, UNSHIELDED))
        share = (f" ({100 * r.rate() / ref.rate():.1f}%)"
                 if ref is not None and ref.rate() > 0 and variant != UNSHIELDED else "")
        cyc = f"{100 * r.hit / r.base:.1f}% ({r.hit}/{r.base})" if r.base else "-"
        stall = f"{r.stall_s:.1f}" + (f" ({r.swap_stall_s:.1f})" if r.swap_stall_s is not None
                                      and family == "corridor" else "")
        lines.append(f"| {family} | {variant} | {r.robots} | {cyc} | {r.rate():.1f}{share} "
                     f"| {r.fault} | {r.obstacle} | {r.traps} | {stall} |")
    return "\n".join(lines)


def misses(recs: dict[tuple[str, str], Record]) -> list[str]:
    """One line per robot without a cycle where nominal without people has one."""
    out = []
    for (scenario, variant), rec in sorted(recs.items()):
        base = recs.get((scenario, BASE))
        if variant in (BASE, UNSHIELDED) or base is None or rec.get("error"):
            continue
        for mine, theirs in zip(rec["per_robot"], base["per_robot"], strict=True):
            if theirs["suffix_cycles"] >= 1 > mine["suffix_cycles"]:
                out.append(f"{variant} {scenario} {mine['name']}: stall {mine['stalled_s']} s, "
                           f"{mine['replans']} replans; nominal's first cycle "
                           f"{theirs['first_cycle_s']} s; {rec['robots']} robots, "
                           f"{rec['people']} people")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("records", type=Path, help="an eval batch's episodes.jsonl")
    parser.add_argument("--misses", action="store_true", help="list the missed robots too")
    args = parser.parse_args(argv)
    if not args.records.is_file():
        print(f"acceptance: no such file {args.records}", file=sys.stderr)
        return 2
    recs = records(args.records)
    print(f"{len(common(recs))} scenarios run by every variant of {args.records}\n")
    print(markdown(recs))
    if args.misses:
        print("\n".join(["", *misses(recs)]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
