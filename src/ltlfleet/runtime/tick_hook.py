"""The runner's per-tick hook: what an outside controller (live view, bridge) sees and changes.

The tick loop (:func:`ltlfleet.runtime.tick_loop.run_ticks`, under the in-process runner
and the simulator server) calls ``before_tick(state)`` at the start of every tick, before
sensing, with a :class:`TickState`. In a distributed run the hook is a watcher: it sees
no agents and what it returns is ignored. In-process, the hook may

* take its time (pause, pace the run at real time): the simulation waits for it;
* change the agents through :mod:`ltlfleet.runtime.run_changes` (a new task, a newly
  blocked cell) and feed human input sources;
* return a new ``(model, world)`` pair -- a workspace with more blocked regions, robots
  with new tasks, their Büchi sets reset -- which the runner uses from this tick on
  (collision checks included); or None to change nothing.

The hook runs in the simulation's thread, between ticks, so whatever it changes takes
effect at a well-defined tick: a run is replayed exactly by applying the same changes
at the same ticks.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from ltlfleet.runtime.agent import Agent, TimedEvent
from ltlfleet.sim.world import SimModel, WorldState

__all__ = ["TickHook", "TickState", "chain"]


@dataclass(frozen=True, slots=True, eq=False)
class TickState:
    """The run at the start of tick ``step`` (time ``time_s``); ``last``: the final state.

    ``agents`` are the live agent objects (in robot order); ``events`` every event so far,
    oldest first (the runner's own list: read it, do not change it).
    """

    time_s: float
    step: int
    last: bool
    model: SimModel
    world: WorldState
    agents: Sequence[Agent]
    events: Sequence[TimedEvent]


TickHook = Callable[[TickState], "tuple[SimModel, WorldState] | None"]


def chain(*hooks: TickHook) -> TickHook:
    """One hook running ``hooks`` in order; each sees the model and world the previous
    ones returned (a live view that changes the run, then a recorder that logs it)."""

    def run_all(state: TickState) -> tuple[SimModel, WorldState] | None:
        changed: tuple[SimModel, WorldState] | None = None
        for hook in hooks:
            out = hook(state)
            if out is not None:
                changed = out
                state = replace(state, model=out[0], world=out[1])
        return changed

    return run_all
