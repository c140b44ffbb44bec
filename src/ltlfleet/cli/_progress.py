"""Progress for work that may take a while: a line on stderr once it has run a second.

The core stays pure (DESIGN.md rule 3): it never prints; the CLI wraps a call that may be
slow (building a large grid, compiling products, planning) in :func:`stage`. A stage that
ends within ``after_s`` prints nothing, so fast commands and error messages stay clean;
one that runs longer says what it is doing, then how long it has run every ``every_s``,
then how long it took.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

__all__ = ["stage"]


@contextmanager
def stage(
    text: str,
    *,
    quiet: bool = False,
    after_s: float = 1.0,
    every_s: float = 10.0,
    stream: TextIO | None = None,
) -> Iterator[None]:
    """Run the body; after ``after_s`` print ``ltlfleet: <text> ...`` to stderr."""
    if quiet:
        yield
        return
    out = stream if stream is not None else sys.stderr
    done = threading.Event()
    shown = threading.Event()
    t0 = time.monotonic()

    def report() -> None:
        if done.wait(after_s):
            return
        shown.set()
        print(f"ltlfleet: {text} ...", file=out, flush=True)
        while not done.wait(every_s):
            print(f"ltlfleet: {text}: {time.monotonic() - t0:.0f} s so far", file=out, flush=True)

    watcher = threading.Thread(target=report, name="ltlfleet-progress", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        done.set()
        watcher.join()
        if shown.is_set():
            print(f"ltlfleet: {text}: done in {time.monotonic() - t0:.1f} s", file=out, flush=True)
