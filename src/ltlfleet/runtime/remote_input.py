"""Human input from outside the run: a source fed by a live view or a bridge, not polled.

:class:`RemoteInput` is a :class:`~ltlfleet.runtime.strategies.HumanInputSource` whose
command is *set* between ticks (by the live web view's session, in the simulation's
thread) instead of read from a device or a script. While a person holds the robot
(``engaged``) it yields their command -- None when they give none, so that, as with a
released joystick, the mixed-initiative controller hands the robot back after its
takeover timeout; otherwise it defers to the robot's scenario source, if any.

:func:`with_remote_inputs` makes every robot of a prepared run drivable this way: it
wraps each robot's strategy with the mixed-initiative controller (as a scenario's
``human_inputs`` entry does; a wrapper with no input passes the autonomous decision
through unchanged) and installs a RemoteInput in front of its scenario source.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ltlfleet.dynamics import Command
from ltlfleet.errors import ScenarioError
from ltlfleet.runtime.setup import Prepared
from ltlfleet.runtime.strategies import HumanInputSource, HumanView, Strategy, load_wrapper
from ltlfleet.runtime.strategies.mixed_initiative import MixedInitiative

__all__ = ["RemoteInput", "with_remote_inputs"]


@dataclass(eq=False)
class RemoteInput:
    """A human input source set from outside; see the module docstring."""

    fallback: HumanInputSource | None = None
    engaged: bool = False
    command: Command | None = None

    def poll(self, view: HumanView) -> Command | None:
        if self.engaged:
            return self.command
        return None if self.fallback is None else self.fallback.poll(view)


def with_remote_inputs(prep: Prepared) -> tuple[Prepared, dict[int, RemoteInput]]:
    """``prep`` with every robot drivable through a RemoteInput (robot index -> source).

    A robot whose guard margins are too small for its speed and tick (docs/mic.md) is
    left alone and gets no source: nobody may drive a robot whose guard cannot hold.
    """
    strategies: list[Strategy[Any]] = list(prep.strategies)
    sources: dict[int, HumanInputSource] = dict(prep.human_sources)
    remote: dict[int, RemoteInput] = {}
    for i, ctx in enumerate(prep.contexts):
        if not isinstance(strategies[i], MixedInitiative):
            try:
                strategies[i] = load_wrapper("mic")(strategies[i], ctx)
            except ScenarioError:
                continue
        remote[i] = RemoteInput(sources.get(i))
        sources[i] = remote[i]
    return replace(prep, strategies=tuple(strategies), human_sources=sources), remote
