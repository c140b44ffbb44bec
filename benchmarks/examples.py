"""Every scenario in examples/ under the paper's reactive strategies: tasks and contacts.

Runs each ``examples/*.yaml`` (the paper's three experiments in ``examples/paper/`` are
checked by their own tests) for its own ``duration_s`` under ``local-comm`` and
``comm-free`` (shielded, as they ship) and prints one row per run: robots whose task is
satisfied (a suffix cycle along one live automaton run, no trap entry), at-fault
contacts, contacts with obstacles, trap entries, the longest stall.

    python benchmarks/examples.py [--strategies local-comm,comm-free] [--json FILE]

Exit status 1 when any run misses a task or has an at-fault, obstacle or trap event
(the issue 11 bar for examples/), so the script doubles as a check.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from support.examples import EXAMPLES, meets_the_bar, run_example


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strategies", default="local-comm,comm-free")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    rows = [
        run_example(path, strategy)
        for path in sorted(EXAMPLES.glob("*.yaml"))
        for strategy in args.strategies.split(",")
    ]
    cols = ("example", "strategy", "duration_s", "robots", "satisfied", "at_fault",
            "obstacle", "trap_entries", "stalled_s", "cpu_s")  # fmt: skip
    print("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols))
    for row in rows:
        print("| " + " | ".join(str(row[c]) for c in cols) + " |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0 if all(meets_the_bar(r) for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
