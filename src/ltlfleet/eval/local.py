"""Running many episodes in parallel local processes, in a reproducible order.

:func:`run_local` hands :class:`~ltlfleet.eval.spec.EpisodeSpec` values to a pool of
worker processes (``spawn``: nothing is inherited but the spec) and yields the
results in spec order whatever order they finish in, so the JSON lines written from
them are the same file for any number of workers. ``workers=1`` runs in this process.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import get_context
from typing import Any

from ltlfleet.eval.episode import episode_scenario, run_episode, scenario_text
from ltlfleet.eval.spec import RECORD_SCHEMA, EpisodeSpec

__all__ = ["Outcome", "run_kept", "run_local"]

Outcome = tuple[dict[str, Any], str | None]  # (record, text of the kept scenario file)


def run_kept(spec: EpisodeSpec) -> Outcome:
    """The episode's record and the text of its scenario file (None if none was made)."""
    try:
        sc, data, meta = episode_scenario(spec)
    except Exception as exc:  # recorded, not raised: one bad draw must not end a batch
        rec = {"schema": RECORD_SCHEMA, "spec": spec.to_dict(), "variant": spec.variant,
               "error": f"{type(exc).__name__}: {exc}", "totals": {}, "per_robot": []}  # fmt: skip
        return rec, None
    return run_episode(sc, spec, meta), scenario_text(data, spec, meta)


def run_local(
    specs: Sequence[EpisodeSpec],
    *,
    workers: int = 1,
    on_done: Callable[[int], None] | None = None,
) -> Iterator[Outcome]:
    """Yield ``run_kept(spec)`` for every spec, in spec order; ``on_done(k)`` after each finish."""
    if workers <= 1 or len(specs) <= 1:
        for k, spec in enumerate(specs):
            out = run_kept(spec)
            if on_done is not None:
                on_done(k)
            yield out
        return
    ready: dict[int, Outcome] = {}
    nxt = 0
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        pending: dict[Future[Outcome], int] = {}
        queue = iter(enumerate(specs))
        for k, spec in queue:  # keep at most 2 * workers in flight (bounded memory)
            pending[pool.submit(run_kept, spec)] = k
            if len(pending) >= 2 * workers:
                break
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                k = pending.pop(fut)
                ready[k] = fut.result()
                if on_done is not None:
                    on_done(k)
                more = next(queue, None)
                if more is not None:
                    pending[pool.submit(run_kept, more[1])] = more[0]
            while nxt in ready:
                yield ready.pop(nxt)
                nxt += 1
