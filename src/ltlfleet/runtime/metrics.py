"""Metrics of a run, accumulated tick by tick (the runner's mutable side-car).

What is measured, per robot (docs/report.md has the report schema, version 2):

* minimum centre distance to another robot and to a person, and minimum distance
  from its centre to a static obstacle, over every tick;
* maximum |v| and |w| of the commands actually applied (after saturation);
* visits per region (the start region counts once at t = 0), the visit word (the
  regions entered) and trap entries (entering a region from which no accepting run
  remains);
* accepting visits along a *single* automaton run consistent with the visit word that
  can still be continued to an accepting run (:mod:`ltlfleet.sim.acceptance`);
  ``suffix_cycles`` is that count minus one (ground truth, whatever plans were followed);
* collisions: the *onsets* of footprint overlaps (robot-robot pairs counted once,
  robot-person, robot-obstacle including a centre leaving the workspace), by kind and by
  fault: a robot is *at fault* when at the onset its own velocity closes on the other
  body or the obstacle (:func:`~ltlfleet.sim.collisions.closing_speeds`), *passive*
  otherwise; in a robot-robot contact each robot is judged on its own velocity;
* ``stalled_s``: the longest time without progress toward the next accepting visit
  (:mod:`ltlfleet.sim.progress`).
* ``first_cycle_s``: the time of the region entry at which the visit word first had a
  live run with a completed suffix cycle (:func:`~ltlfleet.sim.acceptance.first_cycle_index`),
  for a robot that ends the run with ``suffix_cycles >= 1``.

The accumulator is the only mutable object here; what it returns is immutable.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ltlfleet.runtime.agent import TimedEvent
from ltlfleet.sim.acceptance import accepting_visits, first_cycle_index
from ltlfleet.sim.collisions import (
    CLOSING_EPS_MPS,
    StepGeometry,
    closing_speeds,
    obstacle_closing_speeds,
    obstacle_field,
)
from ltlfleet.sim.progress import RemainingCache, longest_stall_s, remaining_cost_m, task_done
from ltlfleet.sim.world import SimModel, StepOutcome, WorldState

__all__ = ["KINDS", "CollisionTotals", "MetricsAccumulator", "RobotStats"]

KINDS: tuple[str, ...] = ("robot", "person", "obstacle")


@dataclass(frozen=True, slots=True)
class RobotStats:
    """The per-robot figures of a run (the ``robots`` entries of report.json)."""

    name: str
    satisfied: bool
    suffix_cycles: int  # accepting_visits - 1 along one live run (ground truth)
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
    collisions_by_kind: tuple[tuple[str, int], ...] = tuple((k, 0) for k in KINDS)
    collisions_at_fault: int = 0
    collisions_passive: int = 0
    stalled_s: float = 0.0
    collisions_at_fault_by_kind: tuple[tuple[str, int], ...] = tuple((k, 0) for k in KINDS)
    first_cycle_s: float | None = None  # when the first suffix cycle was completed


@dataclass(frozen=True, slots=True)
class CollisionTotals:
    """Team collision figures: onsets by kind, onsets with a robot at fault, faulty parties."""

    by_kind: tuple[tuple[str, int], ...] = tuple((k, 0) for k in KINDS)
    at_fault: int = 0  # onsets in which at least one robot was at fault
    at_fault_parties: int = 0  # (onset, robot at fault) pairs: 2 when both robots were


class MetricsAccumulator:
    """Collects the run's figures; call :meth:`observe` every tick, :meth:`after_step` after."""

    def __init__(self, model: SimModel, world: WorldState) -> None:
        n = len(model.robots)
        self._model = model
        self._names = model.robot_names
        self._pnames = model.person_names
        self._region_names = model.workspace.names
        self._field = obstacle_field(model.workspace)
        self.min_robot = np.full(n, np.inf)
        self.min_person = np.full(n, np.inf)
        self.min_obstacle = np.full(n, np.inf)
        self.max_v = np.zeros(n)
        self.max_w = np.zeros(n)
        self.words: list[list[int]] = [[] if r.region is None else [r.region] for r in world.robots]
        self._word_times: list[list[float]] = [[0.0] * len(w) for w in self.words]
        self.trap_entries = np.zeros(n, dtype=np.int64)
        self._tasks = [r.task for r in model.robots]
        self._visit_times: list[list[float]] = [[] for _ in range(n)]
        for i, r in enumerate(world.robots):  # a start that is already accepting counts
            if r.region is not None and self._tasks[i].potential(r.region, r.buchi) == 0.0:
                self._visit_times[i].append(0.0)
        self.robot_collisions = np.zeros(n, dtype=np.int64)
        self.by_kind = np.zeros((n, len(KINDS)), dtype=np.int64)
        self.at_fault = np.zeros(n, dtype=np.int64)
        self.at_fault_kind = np.zeros((n, len(KINDS)), dtype=np.int64)
        self.passive = np.zeros(n, dtype=np.int64)
        self.team_kind: Counter[str] = Counter()
        self.team_at_fault = 0
        self.collisions = 0
        p = len(model.people)
        self._prev_rr = np.zeros((n, n), dtype=bool)
        self._prev_rp = np.zeros((n, p), dtype=bool)
        self._prev_ro = np.zeros(n, dtype=bool)
        self._times: list[float] = []
        self._remaining: list[list[float]] = [[] for _ in range(n)]
        self._done: list[list[bool]] = [[] for _ in range(n)]
        self._cache: RemainingCache = {}

    def retask(self, model: SimModel) -> None:
        """Use ``model`` from now on: a robot's task changed or a cell was blocked at run
        time (the live view). Acceptance is then judged by the robots' new tasks and
        collisions against the new obstacles."""
        self._model = model
        self._tasks = [r.task for r in model.robots]
        self._field = obstacle_field(model.workspace)
        self._cache = {}

    def observe(self, time_s: float, geo: StepGeometry, world: WorldState) -> list[TimedEvent]:
        """Fold in one tick's distances and progress; return collision events for new contacts."""
        n = self.min_robot.shape[0]
        if n > 1:
            np.minimum(self.min_robot, geo.robot_dist.min(axis=1), out=self.min_robot)
        if geo.person_dist.shape[1]:
            np.minimum(self.min_person, geo.person_dist.min(axis=1), out=self.min_person)
        np.minimum(self.min_obstacle, geo.obstacle_dist, out=self.min_obstacle)
        self._progress(time_s, world)
        rr, rp, ro = geo.robot_contact, geo.person_contact, geo.obstacle_contact
        new_rr = np.triu(rr & ~self._prev_rr, 1)
        new_rp = rp & ~self._prev_rp
        new_ro = ro & ~self._prev_ro
        self._prev_rr, self._prev_rp, self._prev_ro = rr, rp, ro
        if not (new_rr.any() or new_rp.any() or new_ro.any()):
            return []
        xy, vel = world.robot_xy(), world.robot_velocity()
        events: list[TimedEvent] = []
        if new_rr.any():
            close = closing_speeds(xy, vel, xy) > CLOSING_EPS_MPS
            for i, j in zip(*np.nonzero(new_rr), strict=True):
                i, j = int(i), int(j)
                faulty = [k for k in (i, j) if close[k, (j if k == i else i)]]
                events.append(self._collide(time_s, (i, j), "robot", faulty,
                                            f"robot {self._names[j]}"))  # fmt: skip
        if new_rp.any():
            close = closing_speeds(xy, vel, world.person_xy()) > CLOSING_EPS_MPS
            for i, j in zip(*np.nonzero(new_rp), strict=True):
                faulty = [int(i)] if close[i, j] else []
                what = f"person {self._pnames[j]}"
                events.append(self._collide(time_s, (int(i),), "person", faulty, what))
        if new_ro.any():
            to_obs, to_bounds = obstacle_closing_speeds(self._field, xy, vel)
            outside = self._field.inside_margin(xy) < 0
            for i in np.nonzero(new_ro)[0]:
                i = int(i)
                hit_obstacle = geo.obstacle_dist[i] < self._model.robot_radii[i]
                fault = (hit_obstacle and to_obs[i] > CLOSING_EPS_MPS) or (
                    bool(outside[i]) and to_bounds[i] > CLOSING_EPS_MPS
                )
                what = "static obstacle" if hit_obstacle else "the workspace boundary (left it)"
                events.append(self._collide(time_s, (i,), "obstacle", [i] if fault else [], what))
        return events

    def _collide(
        self, time_s: float, robots: tuple[int, ...], kind: str, faulty: list[int], what: str
    ) -> TimedEvent:
        self.collisions += 1
        self.team_kind[kind] += 1
        k = KINDS.index(kind)
        for i in robots:
            self.robot_collisions[i] += 1
            self.by_kind[i, k] += 1
            if i in faulty:
                self.at_fault[i] += 1
                self.at_fault_kind[i, k] += 1
            else:
                self.passive[i] += 1
        if faulty:
            self.team_at_fault += 1
        who = ", ".join(self._names[i] for i in faulty) if faulty else "none"
        detail = f"with {what}; at fault: {who}"
        return TimedEvent(time_s, self._names[robots[0]], "collision", detail)

    def _progress(self, time_s: float, world: WorldState) -> None:
        self._times.append(time_s)
        for i, r in enumerate(world.robots):
            task = self._tasks[i]
            if r.region is None:
                rem, done = float("inf"), False
            else:
                p = r.pose
                rem = remaining_cost_m(task, r.region, r.buchi, p.x_m, p.y_m, self._cache)
                done = task_done(task, r.buchi)
            self._remaining[i].append(rem)
            self._done[i].append(done)

    def after_step(self, world: WorldState, outcome: StepOutcome) -> list[TimedEvent]:
        """Fold in the commands applied and the regions entered in the last step."""
        v = np.fromiter((abs(r.command.v_mps) for r in world.robots), float, len(world.robots))
        w = np.fromiter((abs(r.command.w_radps) for r in world.robots), float, len(world.robots))
        np.maximum(self.max_v, v, out=self.max_v)
        np.maximum(self.max_w, w, out=self.max_w)
        for i, region in outcome.entered:
            self.words[i].append(region)
            self._word_times[i].append(world.time_s)
            if self._tasks[i].potential(region, world.robots[i].buchi) == 0.0:
                self._visit_times[i].append(world.time_s)  # progress: an accepting visit
        events: list[TimedEvent] = []
        names = self._region_names
        for i, region in outcome.trap_entries:
            self.trap_entries[i] += 1
            events.append(TimedEvent(world.time_s, self._names[i], "trap_entry", names[region]))
        return events

    def totals(self) -> CollisionTotals:
        """The team's collision figures so far."""
        return CollisionTotals(
            tuple((k, self.team_kind[k]) for k in KINDS),
            self.team_at_fault,
            int(self.at_fault.sum()),
        )

    def _first_cycle_s(self, i: int) -> float | None:
        """When robot ``i`` entered the region that completed its first suffix cycle."""
        k = first_cycle_index(self._tasks[i], self.words[i])
        return None if k is None else self._word_times[i][k]

    def finish(
        self, laps: Sequence[int], replans: Sequence[int], events: Sequence[TimedEvent]
    ) -> tuple[RobotStats, ...]:
        """The per-robot statistics (``laps``: the agents' plan laps, for ``plan_laps``)."""
        names = self._region_names
        out = []
        for i, name in enumerate(self._names):
            counts = Counter(self.words[i])
            visits = tuple((names[r], counts[r]) for r in sorted(counts))
            kinds = Counter(e.kind for e in events if e.robot == name)
            acc = accepting_visits(self._tasks[i], self.words[i])
            cycles = max(acc - 1, 0)
            resets = [e.time_s for e in events if e.robot == name and e.kind == "replan"]
            stalled = longest_stall_s(
                self._times, self._remaining[i], resets_s=resets,
                visits_s=self._visit_times[i], done=self._done[i],
            )  # fmt: skip
            out.append(
                RobotStats(
                    name=name,
                    satisfied=cycles >= 1 and int(self.trap_entries[i]) == 0,
                    suffix_cycles=cycles,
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
                    accepting_visits=acc,
                    plan_laps=int(laps[i]),
                    collisions_by_kind=tuple(
                        (k, int(self.by_kind[i, j])) for j, k in enumerate(KINDS)
                    ),
                    collisions_at_fault=int(self.at_fault[i]),
                    collisions_passive=int(self.passive[i]),
                    stalled_s=stalled,
                    collisions_at_fault_by_kind=tuple(
                        (k, int(self.at_fault_kind[i, j])) for j, k in enumerate(KINDS)
                    ),
                    first_cycle_s=self._first_cycle_s(i) if cycles >= 1 else None,
                )
            )
        return tuple(out)
