"""What one evaluation episode is: :class:`EpisodeSpec` in, a JSON-able record out.

A spec names everything that decides an episode -- the scenario family and its seed,
the strategy, the simulated duration, the shield setting and whether the people are
kept -- so :func:`ltlfleet.eval.episode.episode` is a pure function of it: the same
spec gives the same record on any machine, in any worker process, in any order.
That is what lets a distributed engine run the same episodes later.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ltlfleet.errors import ScenarioError
from ltlfleet.world.config import BASELINES

__all__ = ["BASELINES", "FAMILIES", "RECORD_SCHEMA", "STRATEGY_NAMES", "EpisodeSpec",
           "parse_strategy"]

RECORD_SCHEMA = "ltlfleet.eval/1"
FAMILIES: tuple[str, ...] = ("grid", "corridor", "rooms", "crowd", "hil", "social")
STRATEGY_NAMES: tuple[str, ...] = ("nominal", "local-comm", "comm-free", "orca", "cbf")
# BASELINES (world.config, so that a scenario file follows the same rule): shield=None
# means the shield is off for them; "+shield" turns it on.
_MODIFIERS = {"noshield": ("shield", False), "shield": ("shield", True),
              "nopeople": ("people", False)}  # fmt: skip


@dataclass(frozen=True, slots=True)
class EpisodeSpec:
    """One episode: scenario ``family`` number ``index`` (generated from ``seed``), driven
    by ``strategy`` for ``duration_s`` simulated seconds.

    ``shield``: None keeps the scenario's default (on, but off for the :data:`BASELINES`),
    True/False asks for the safety shield on or off (see
    :func:`ltlfleet.eval.episode.apply_spec`).
    ``people=False`` removes every person (the "nominal without people" baseline).
    """

    family: str
    index: int
    seed: int
    strategy: str
    duration_s: float = 180.0
    shield: bool | None = None
    people: bool = True

    def __post_init__(self) -> None:
        if self.family not in FAMILIES and self.family != "file":
            raise ScenarioError(
                f"unknown family {self.family!r}; choose from {', '.join(FAMILIES)}"
            )
        if self.strategy not in STRATEGY_NAMES:
            raise ScenarioError(
                f"unknown strategy {self.strategy!r}; choose from {', '.join(STRATEGY_NAMES)}"
            )
        if not self.duration_s > 0:
            raise ScenarioError(f"episode duration must be positive, got {self.duration_s:g} s")

    @property
    def variant(self) -> str:
        """The strategy with its modifiers, as the summary table groups it."""
        out = self.strategy
        if self.shield is not None:
            out += "+shield" if self.shield else "+noshield"
        if not self.people:
            out += "+nopeople"
        return out

    @property
    def scenario_seed(self) -> int:
        """The seed of the generated scenario (the same for every strategy of an index)."""
        return self.seed * 100_003 + self.index

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @staticmethod
    def from_dict(data: dict[str, Any]) -> EpisodeSpec:
        try:
            return EpisodeSpec(**data)
        except TypeError as exc:
            raise ScenarioError(f"not an episode spec: {exc}") from None


def parse_strategy(token: str) -> tuple[str, dict[str, Any]]:
    """``"nominal+noshield+nopeople"`` -> ``("nominal", {"shield": False, "people": False})``."""
    name, *mods = token.strip().split("+")
    extra: dict[str, Any] = {}
    for m in mods:
        if m not in _MODIFIERS:
            known = ", ".join(f"+{k}" for k in _MODIFIERS)
            raise ScenarioError(f"strategy {token!r}: unknown modifier +{m} (known: {known})")
        key, value = _MODIFIERS[m]
        extra[key] = value
    if name not in STRATEGY_NAMES:
        raise ScenarioError(
            f"unknown strategy {name!r} in {token!r}; choose from {', '.join(STRATEGY_NAMES)}"
        )
    return name, extra
