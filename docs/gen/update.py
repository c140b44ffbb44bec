"""Rewrite every generated block of the docs from the current build (or check them).

    python docs/gen/update.py            # rewrite the blocks in place
    python docs/gen/update.py --check    # exit 1 and name the stale blocks

Runs each paper experiment once, in-process (a few minutes on a loaded 2-core machine).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from blocks import blocks_in, docs, generate, rewrite


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only compare; exit 1 if stale")
    args = ap.parse_args(argv)
    bodies = generate()
    stale = []
    for path in sorted(set(docs().values())):
        text = path.read_text(encoding="utf-8")
        mine = {n: b for n, b in bodies.items() if docs()[n] == path}
        missing = set(mine) - set(blocks_in(text))
        if missing:
            print(f"{path}: no <!-- gen:NAME --> block for {', '.join(sorted(missing))}")
            return 1
        new = rewrite(text, mine)
        if new != text:
            stale += [n for n in mine if blocks_in(text)[n] != mine[n]]
            if not args.check:
                path.write_text(new, encoding="utf-8")
    verb = "stale" if args.check else "rewritten"
    print(f"{verb}: {', '.join(stale)}" if stale else "every generated block is up to date")
    return 1 if stale and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
