"""Running many episodes in parallel local processes; the timed worker wrapper.

:func:`iter_local` hands :class:`~ltlfleet.eval.spec.EpisodeSpec` values to a pool of
worker processes (``spawn``: nothing is inherited but the spec) and yields each result
as it finishes (the batch writer sorts them by episode id, see
:mod:`ltlfleet.eval.batch`). :func:`run_local` yields the same results in spec order,
untimed, so they are equal for any number of workers. ``workers=1`` runs in this
process.

:func:`run_timed` is what every backend runs in its worker: the pure episode
(:func:`run_kept`) with the worker's CPU and wall seconds around it, put in the
record's ``timing`` field -- the one field that differs between runs, which every
comparison of records leaves out (:func:`without_timing`). Timing is measured in the
worker because a remote engine's workers are not children of the driver
(``RUSAGE_CHILDREN`` does not see them).
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from functools import partial
from multiprocessing import get_context
from typing import Any

from ltlfleet.eval.episode import episode_scenario, error_record, run_episode, scenario_text
from ltlfleet.eval.spec import EpisodeSpec

__all__ = [
    "TIMING_KEY",
    "Outcome",
    "iter_local",
    "iter_pool",
    "run_kept",
    "run_local",
    "run_timed",
    "without_timing",
]

Outcome = tuple[dict[str, Any], str | None]  # (record, text of the kept scenario file)
TIMING_KEY = "timing"  # {"backend", "worker", "cpu_s", "wall_s"}: ignored in comparisons


def run_kept(spec: EpisodeSpec) -> Outcome:
    """The episode's record and the text of its scenario file (None if none was made)."""
    try:
        sc, data, meta = episode_scenario(spec)
    except Exception as exc:  # recorded, not raised: one bad draw must not end a batch
        return error_record(spec, exc), None
    return run_episode(sc, spec, meta), scenario_text(data, spec, meta)


def run_timed(spec: EpisodeSpec, backend: str) -> Outcome:
    """:func:`run_kept` with ``record["timing"]``: this worker's CPU seconds (all its
    threads, ``time.process_time``) and wall seconds spent on the episode, the backend's
    name and the worker that ran it (``host:pid``)."""
    cpu0, wall0 = time.process_time(), time.perf_counter()
    record, text = run_kept(spec)
    record[TIMING_KEY] = {
        "backend": backend,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "cpu_s": round(time.process_time() - cpu0, 4),
        "wall_s": round(time.perf_counter() - wall0, 4),
    }
    return record, text


def without_timing(record: dict[str, Any]) -> dict[str, Any]:
    """The record without its ``timing`` field: what must not depend on the backend."""
    return {k: v for k, v in record.items() if k != TIMING_KEY}


def iter_pool(
    fn: Callable[[EpisodeSpec], Outcome], specs: Sequence[EpisodeSpec], workers: int
) -> Iterator[tuple[int, Outcome]]:
    """``(k, fn(specs[k]))`` for every spec, in the order they finish (``fn`` picklable)."""
    if workers <= 1 or len(specs) <= 1:
        for k, spec in enumerate(specs):
            yield k, fn(spec)
        return
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        pending: dict[Future[Outcome], int] = {}
        queue = iter(enumerate(specs))
        for k, spec in queue:  # keep at most 2 * workers in flight (bounded memory)
            pending[pool.submit(fn, spec)] = k
            if len(pending) >= 2 * workers:
                break
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                k = pending.pop(fut)
                more = next(queue, None)
                if more is not None:
                    pending[pool.submit(fn, more[1])] = more[0]
                yield k, fut.result()


def iter_local(specs: Sequence[EpisodeSpec], *, workers: int = 1) -> Iterator[Outcome]:
    """Timed outcomes (:func:`run_timed`, backend ``local``) in the order they finish."""
    for _, out in iter_pool(partial(run_timed, backend="local"), specs, workers):
        yield out


def run_local(
    specs: Sequence[EpisodeSpec],
    *,
    workers: int = 1,
    on_done: Callable[[int], None] | None = None,
) -> Iterator[Outcome]:
    """Yield ``run_kept(spec)`` for every spec, in spec order; ``on_done(k)`` after each finish."""
    ready: dict[int, Outcome] = {}
    nxt = 0
    for k, out in iter_pool(run_kept, specs, workers):
        ready[k] = out
        if on_done is not None:
            on_done(k)
        while nxt in ready:
            yield ready.pop(nxt)
            nxt += 1
