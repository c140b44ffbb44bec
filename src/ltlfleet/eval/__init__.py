"""Randomized evaluation: scenario generators by family, the pure episode function,
backends (local processes, Ray), resumable batches, Parquet files and the summary
table (``ltlfleet eval``, docs/evaluation.md). Ray and pyarrow are imported only when
used (:mod:`ltlfleet.eval.ray_backend`, :mod:`ltlfleet.eval.parquet`)."""

from ltlfleet.eval.batch import BACKENDS, BatchResult, run_batch
from ltlfleet.eval.episode import episode, episode_scenario, run_episode
from ltlfleet.eval.generators import GENERATORS, Generated, generate
from ltlfleet.eval.local import iter_local, run_kept, run_local, run_timed, without_timing
from ltlfleet.eval.spec import FAMILIES, STRATEGY_NAMES, EpisodeSpec, parse_strategy
from ltlfleet.eval.summary import COLUMNS, summarise

__all__ = [
    "BACKENDS",
    "COLUMNS",
    "FAMILIES",
    "GENERATORS",
    "STRATEGY_NAMES",
    "BatchResult",
    "EpisodeSpec",
    "Generated",
    "episode",
    "episode_scenario",
    "generate",
    "iter_local",
    "parse_strategy",
    "run_batch",
    "run_episode",
    "run_kept",
    "run_local",
    "run_timed",
    "summarise",
    "without_timing",
]
