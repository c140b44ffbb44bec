"""Applying a page's inputs to a run, and the ``human_inputs`` record that replays them.

Every input that changes the run becomes a *record*, a JSON object with the tick
(``step``) and time (``t_s``) it took effect at and one of these ``type`` values:

* ``takeover`` / ``handback`` (``robot``): a viewer starts / stops holding the robot;
* ``drive`` (``robot``, ``v_mps``, ``w_radps``): the command in force from this tick
  on, both null once the viewer's last drive message is older than the input timeout
  (a released stick);
* ``task`` (``robot``, ``ltl``): an accepted task change;
* ``block`` / ``unblock`` (``region``): a cell became / stopped being a static obstacle.

:class:`Changes` applies records to the live agents -- the same code for the live view
(which records what it applies) and for a replay (:func:`replay_hook`), so replaying
``DIR/human_inputs.json`` with the same scenario and seed gives the same run.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ltlfleet.dynamics import Command
from ltlfleet.errors import FormatError, LtlfleetError
from ltlfleet.geometry import distance_point_shape
from ltlfleet.planning import Task, compile_task
from ltlfleet.runtime.remote_input import RemoteInput
from ltlfleet.runtime.run_changes import change_task, set_blocked, synced_model
from ltlfleet.runtime.setup import Prepared
from ltlfleet.runtime.tick_hook import TickHook, TickState
from ltlfleet.sim.world import SimModel, WorldState
from ltlfleet.world import TransitionSystem, Workspace

__all__ = [
    "FORMAT", "Changes", "changes_for", "read_records", "replay_hook", "write_records",
]  # fmt: skip

FORMAT = "ltlfleet-human-inputs"


@dataclass(eq=False)
class Changes:
    """The run-time changes of one run: remote sources, task texts, cells blocked at run time.

    ``apply`` performs one record on the tick's state (raising LtlSyntaxError,
    InfeasibleTaskError or ValueError, with nothing changed, when it cannot be done).
    """

    names: tuple[str, ...]
    base_ws: Workspace
    base_ts: TransitionSystem
    base_tasks: list[Task]
    ltl: list[str]
    remote: dict[int, RemoteInput]
    blocked: frozenset[int] = frozenset()
    dirty: bool = False  # a change the simulator must learn (return synced_model)
    replanned: set[int] = field(default_factory=set)

    def apply(self, rec: dict[str, Any], state: TickState) -> None:
        kind = rec["type"]
        if kind in ("block", "unblock"):
            self._block(rec["region"], kind == "block", state)
            return
        i = self.names.index(rec["robot"])
        agent = state.agents[i]
        if kind == "task":
            change_task(agent, rec["ltl"], pose=state.world.robots[i].pose)
            self.ltl[i] = rec["ltl"]
            nba = agent.ctx.task.nba
            # without the run-time blocks, so that unblocking a cell later is possible
            self.base_tasks[i] = compile_task(self.base_ts, nba) if self.blocked else agent.ctx.task
            self.dirty = True
            self.replanned.add(i)
            return
        src = self.remote.get(i)
        if src is None:
            raise ValueError(f"{rec['robot']} cannot be driven (its guard margins are too small)")
        if kind == "takeover":
            src.engaged = True
        elif kind == "handback":
            src.engaged, src.command = False, None
        elif kind == "drive":
            v, w = rec["v_mps"], rec["w_radps"]
            src.command = None if v is None else Command(float(v), float(w))

    def _block(self, name: str, on: bool, state: TickState) -> None:
        k = self.base_ws.index_of(name)
        if k in self.base_ws.blocked:
            raise ValueError(f"{name} is a static obstacle of the scenario")
        new = self.blocked | {k} if on else self.blocked - {k}
        if new == self.blocked:
            return
        if on:
            _footprints_clear(state, k)
        poses = [r.pose for r in state.world.robots]
        set_blocked(state.agents, self.base_ws, self.base_tasks, new, poses=poses)
        self.blocked = new
        self.dirty = True
        self.replanned.update(range(len(state.agents)))

    def synced(self, state: TickState) -> tuple[SimModel, WorldState] | None:
        """The model and world the runner must use now (None: nothing changed)."""
        if not self.dirty:
            return None
        self.dirty = False
        return synced_model(state.model, state.world, state.agents)


def _footprints_clear(state: TickState, k: int) -> None:
    shape = state.model.workspace.regions[k].shape
    for rm, rs in zip(state.model.robots, state.world.robots, strict=True):
        p = rs.pose.point
        if shape.contains(p) or distance_point_shape(p, shape) < rm.footprint_radius_m:
            raise ValueError(f"robot {rm.name} is in or next to {state.model.workspace.names[k]}")


def changes_for(prep: Prepared, remote: dict[int, RemoteInput]) -> Changes:
    """The run-time changes of a prepared run (its scenario's workspace, tasks, sources)."""
    model = prep.model
    return Changes(
        model.robot_names, model.workspace, prep.contexts[0].ts,
        [c.task for c in prep.contexts], [r.task for r in prep.scenario.robots], remote,
    )  # fmt: skip


def write_records(path: Path, records: Sequence[dict[str, Any]], *, dt_s: float) -> Path:
    """Write ``human_inputs.json``: ``{"format", "version", "dt_s", "records"}``."""
    doc = {"format": FORMAT, "version": 1, "dt_s": dt_s, "records": list(records)}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return path


def read_records(path: Path) -> list[dict[str, Any]]:
    """The records of a ``human_inputs.json``; FormatError naming the problem otherwise."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise FormatError(f"{path}: cannot read human inputs: {exc}") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise FormatError(f"{path}: not a {FORMAT} file (key 'format')")
    recs = doc.get("records")
    if not isinstance(recs, list) or not all(isinstance(r, dict) and "step" in r for r in recs):
        raise FormatError(f"{path}: 'records' must be a list of objects with a 'step'")
    return recs


def replay_hook(changes: Changes, records: Sequence[dict[str, Any]]) -> TickHook:
    """A ``before_tick`` hook that applies ``records`` at their ticks, as the live run did."""
    by_step: dict[int, list[tuple[int, dict[str, Any]]]] = {}
    for n, rec in enumerate(records):
        by_step.setdefault(int(rec["step"]), []).append((n, rec))

    def hook(state: TickState) -> tuple[SimModel, WorldState] | None:
        for n, rec in by_step.get(state.step, ()):
            try:
                changes.apply(rec, state)
            except (KeyError, TypeError, ValueError, LtlfleetError) as exc:
                raise FormatError(f"human inputs, records[{n}] (step {rec['step']}): "
                                  f"cannot apply {rec.get('type')!r}: {exc}") from None
        return changes.synced(state)

    return hook
