"""Metrics of a run, accumulated tick by tick (the runner's mutable side-car).

What is measured, per robot (docs/report.md has the report schema):

* minimum centre distance to another robot and to a person, and minimum distance
  from its centre to a static obstacle, over every tick;
* maximum |v| and |w| of the commands actually applied (after saturation);
* visits per region (the start region counts once at t = 0) and the visit word
  (the sequence of regions entered), trap entries (entering a region from which no
  accepting run remains), accepting visits (entering a region where the tracked
  Büchi set holds a self-reachable accepting product state, V_P = 0; the start counts
  when it is one). Every accepting visit after the first closes one accepting cycle of
  the robot's product run: that is ``suffix_cycles``, task progress measured on the
  ground truth whatever plans the strategy followed (a replan does not reset it);
* collisions: the *onsets* of footprint overlaps (robot-robot pairs counted once,
  robot-person, robot-obstacle); a contact that lasts several ticks is one collision.

The accumulator is the only mutable object here; what it returns is immutable.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ltlfleet.planning import Task
from ltlfleet.runtime.agent import TimedEvent
from ltlfleet.sim.collisions import StepGeometry
from ltlfleet.sim.world import SimModel, StepOutcome, WorldState

__all__ = ["MetricsAccumulator", "RobotStats"]


@dataclass(frozen=True, slots=True)
class RobotStats:
    """The per-robot figures of a run (the ``robots`` entries of report.json)."""

    name: str
    satisfied: bool
    suffix_cycles: int  # accepting_visits - 1: returns to an accepting state (ground truth)
    visits: tuple[tuple[str, int], ...]  # (region name, entries), sorted by region index
    visit_word: tuple[int, ...]  # regions in the order entered, the start region first
    replans: int
    min_dist_robot_m: float
    min_dist_human_m: float
    min_dist_obstacle_m: float
    max_abs_v: float
    max_abs_w: float
    trap_entries: int
    collisions: int
    event_counts: tuple[tuple[str, int], ...]
    accepting_visits: int = 0
    plan_laps: int = 0  # laps of the plans' suffixes, as the agent's plan follower counted


class MetricsAccumulator:
    """Collects the run's figures; call :meth:`observe` every tick, :meth:`after_step` after."""

    def __init__(self, model: SimModel, world: WorldState) -> None:
        n = len(model.robots)
        self._model = model
        self._names = model.robot_names
        self._pnames = model.person_names
        self._region_names = model.workspace.names
        self.min_robot = np.full(n, np.inf)
        self.min_person = np.full(n, np.inf)
        self.min_obstacle = np.full(n, np.inf)
        self.max_v = np.zeros(n)
        self.max_w = np.zeros(n)
        self.words: list[list[int]] = [[] if r.region is None else [r.region] for r in world.robots]
        self.trap_entries = np.zeros(n, dtype=np.int64)
        self.accepting = np.zeros(n, dtype=np.int64)
        self._tasks = [r.task for r in model.robots]
        for i, r in enumerate(world.robots):  # a start that is already accepting counts
            if r.region is not None and self._tasks[i].potential(r.region, r.buchi) == 0.0:
                self.accepting[i] += 1
        self.robot_collisions = np.zeros(n, dtype=np.int64)
        self.collisions = 0
        p = len(model.people)
        self._prev_rr = np.zeros((n, n), dtype=bool)
        self._prev_rp = np.zeros((n, p), dtype=bool)
        self._prev_ro = np.zeros(n, dtype=bool)

    def retask(self, tasks: Sequence[Task]) -> None:
        """Judge later region entries by these tasks (a task changed or a cell was blocked)."""
        self._tasks = list(tasks)

    def observe(self, time_s: float, geo: StepGeometry) -> list[TimedEvent]:
        """Fold in one tick's distances; return collision events for new contacts."""
        n = self.min_robot.shape[0]
        if n > 1:
            np.minimum(self.min_robot, geo.robot_dist.min(axis=1), out=self.min_robot)
        if geo.person_dist.shape[1]:
            np.minimum(self.min_person, geo.person_dist.min(axis=1), out=self.min_person)
        np.minimum(self.min_obstacle, geo.obstacle_dist, out=self.min_obstacle)
        events: list[TimedEvent] = []
        rr = geo.robot_contact
        if rr.any() or self._prev_rr.any():
            new = np.triu(rr & ~self._prev_rr, 1)
            for i, j in zip(*np.nonzero(new), strict=True):
                events.append(self._collide(time_s, int(i), f"robot {self._names[j]}", int(j)))
            self._prev_rr = rr
        rp = geo.person_contact
        if rp.size and (rp.any() or self._prev_rp.any()):
            for i, j in zip(*np.nonzero(rp & ~self._prev_rp), strict=True):
                events.append(self._collide(time_s, int(i), f"person {self._pnames[j]}"))
            self._prev_rp = rp
        ro = geo.obstacle_contact
        if ro.any() or self._prev_ro.any():
            for i in np.nonzero(ro & ~self._prev_ro)[0]:
                events.append(self._collide(time_s, int(i), "static obstacle or boundary"))
            self._prev_ro = ro
        return events

    def _collide(self, time_s: float, i: int, what: str, j: int | None = None) -> TimedEvent:
        self.collisions += 1
        self.robot_collisions[i] += 1
        if j is not None:
            self.robot_collisions[j] += 1
        return TimedEvent(time_s, self._names[i], "collision", f"with {what}")

    def after_step(self, world: WorldState, outcome: StepOutcome) -> list[TimedEvent]:
        """Fold in the commands applied and the regions entered in the last step."""
        v = np.fromiter((abs(r.command.v_mps) for r in world.robots), float, len(world.robots))
        w = np.fromiter((abs(r.command.w_radps) for r in world.robots), float, len(world.robots))
        np.maximum(self.max_v, v, out=self.max_v)
        np.maximum(self.max_w, w, out=self.max_w)
        for i, region in outcome.entered:
            self.words[i].append(region)
            if self._tasks[i].potential(region, world.robots[i].buchi) == 0.0:
                self.accepting[i] += 1  # a self-reachable accepting product state
        events: list[TimedEvent] = []
        names = self._region_names
        for i, region in outcome.trap_entries:
            self.trap_entries[i] += 1
            events.append(TimedEvent(world.time_s, self._names[i], "trap_entry", names[region]))
        return events

    def finish(
        self, laps: Sequence[int], replans: Sequence[int], events: Sequence[TimedEvent]
    ) -> tuple[RobotStats, ...]:
        """The per-robot statistics (``laps``: the agents' plan laps, for ``plan_laps``)."""
        names = self._region_names
        cycles = np.maximum(self.accepting - 1, 0)
        out = []
        for i, name in enumerate(self._names):
            counts = Counter(self.words[i])
            visits = tuple((names[r], counts[r]) for r in sorted(counts))
            kinds = Counter(e.kind for e in events if e.robot == name)
            out.append(
                RobotStats(
                    name=name,
                    satisfied=int(cycles[i]) >= 1 and int(self.trap_entries[i]) == 0,
                    suffix_cycles=int(cycles[i]),
                    visits=visits,
                    visit_word=tuple(self.words[i]),
                    replans=int(replans[i]),
                    min_dist_robot_m=float(self.min_robot[i]),
                    min_dist_human_m=float(self.min_person[i]),
                    min_dist_obstacle_m=float(self.min_obstacle[i]),
                    max_abs_v=float(self.max_v[i]),
                    max_abs_w=float(self.max_w[i]),
                    trap_entries=int(self.trap_entries[i]),
                    collisions=int(self.robot_collisions[i]),
                    event_counts=tuple(sorted(kinds.items())),
                    accepting_visits=int(self.accepting[i]),
                    plan_laps=int(laps[i]),
                )
            )
        return tuple(out)
