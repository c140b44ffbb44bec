"""Benchmark: LTL -> state-based Büchi translation over benchmarks/data/bench.ltl.

Translates every formula in-process, several times each (the reported time is
the median of the repeats), and prints one row per family (the ``# [name]``
headers of the file) with the number of formulas, total states, total edges,
and median / max milliseconds per formula, then the totals. Reference totals
(Spot 2.12.1 ``ltl2tgba -B``, LTL3BA 1.1.3, ltl2ba 1.2b1) come from the issue.

    python benchmarks/translate.py [--file PATH] [--repeat N] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from ltlfleet.automata import translate
from ltlfleet.logic.parser import parse

DEFAULT_FILE = Path(__file__).resolve().parent / "data" / "bench.ltl"
SPOT_TOTAL, LTL3BA_TOTAL, LTL2BA_TOTAL = 1211, 1466, 1963
SPOT_FAMILY = {"robot": 181, "and-gf": 65}


@dataclass(frozen=True, slots=True)
class Row:
    family: str
    line: int
    formula: str
    states: int
    edges: int
    ms: float


def read_bench(path: Path) -> list[tuple[str, int, str]]:
    """(family, line number, formula text) for every formula line of ``path``."""
    family = "misc"
    out = []
    for number, raw in enumerate(path.read_text().splitlines(), start=1):
        text = raw.strip()
        if text.startswith("# [") and "]" in text:
            family = text[3 : text.index("]")]
            continue
        if text and not text.startswith("#"):
            out.append((family, number, text))
    return out


def measure(items: list[tuple[str, int, str]], repeat: int) -> list[Row]:
    rows = []
    for family, number, text in items:
        f = parse(text)
        times = []
        nba = None
        for _ in range(repeat):
            t0 = time.perf_counter()
            nba = translate(f)
            times.append(time.perf_counter() - t0)
        assert nba is not None
        rows.append(
            Row(family, number, text, nba.num_states, nba.num_edges, 1e3 * statistics.median(times))
        )
    return rows


def summarize(rows: list[Row]) -> list[dict[str, object]]:
    families: dict[str, list[Row]] = {}
    for r in rows:
        families.setdefault(r.family, []).append(r)
    table: list[dict[str, object]] = []
    for name, rs in [*families.items(), ("TOTAL", rows)]:
        ms = [r.ms for r in rs]
        table.append(
            {
                "family": name,
                "formulas": len(rs),
                "states": sum(r.states for r in rs),
                "edges": sum(r.edges for r in rs),
                "median_ms": statistics.median(ms),
                "max_ms": max(ms),
                "spot_states": SPOT_FAMILY.get(name, SPOT_TOTAL if name == "TOTAL" else None),
            }
        )
    return table


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", type=Path, default=DEFAULT_FILE)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    if not args.file.exists():
        print(f"benchmark file not found: {args.file}", file=sys.stderr)
        return 2
    rows = measure(read_bench(args.file), args.repeat)
    table = summarize(rows)
    head = f"{'family':<12} {'n':>4} {'states':>7} {'edges':>7} {'med ms':>8} {'max ms':>8}  Spot"
    print(head)
    print("-" * len(head))
    for t in table:
        spot = "" if t["spot_states"] is None else str(t["spot_states"])
        print(
            f"{t['family']!s:<12} {t['formulas']:>4} {t['states']:>7} {t['edges']:>7} "
            f"{t['median_ms']:>8.2f} {t['max_ms']:>8.1f}  {spot}"
        )
    total = table[-1]
    print(
        f"\nreference totals: Spot {SPOT_TOTAL}, LTL3BA {LTL3BA_TOTAL}, ltl2ba {LTL2BA_TOTAL} "
        f"(on 202); ltlfleet {total['states']}"
    )
    slowest = max(rows, key=lambda r: r.ms)
    print(f"slowest: {slowest.ms:.1f} ms  {slowest.formula[:70]}")
    if args.json is not None:
        payload = {
            "file": str(args.file),
            "repeat": args.repeat,
            "families": table,
            "formulas": [asdict(r) for r in rows],
        }
        args.json.write_text(json.dumps(payload, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
