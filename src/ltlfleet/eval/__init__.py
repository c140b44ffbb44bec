"""Randomized evaluation: scenario generators by family, the pure episode function,
parallel local runs and the summary table (``ltlfleet eval``, docs/evaluation.md)."""

from ltlfleet.eval.episode import episode, episode_scenario, run_episode
from ltlfleet.eval.generators import GENERATORS, Generated, generate
from ltlfleet.eval.local import run_kept, run_local
from ltlfleet.eval.spec import FAMILIES, STRATEGY_NAMES, EpisodeSpec, parse_strategy
from ltlfleet.eval.summary import COLUMNS, summarise

__all__ = [
    "COLUMNS",
    "FAMILIES",
    "GENERATORS",
    "STRATEGY_NAMES",
    "EpisodeSpec",
    "Generated",
    "episode",
    "episode_scenario",
    "generate",
    "parse_strategy",
    "run_episode",
    "run_kept",
    "run_local",
    "summarise",
]
