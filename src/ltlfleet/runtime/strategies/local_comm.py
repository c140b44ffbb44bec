"""The ``local-comm`` strategy: broadcast, detect conflicts, yield by priority, Algorithm 1.

Every tick the robot (section III-A of the paper):

1. builds its local trajectory p_i([t, t + Delta_i]) -- the path it means to follow
   (plan, local branch, or its position when holding) clipped where it first leaves
   B(p_i, R_i) -- and broadcasts it on channel ``local_traj``
   (:class:`~ltlfleet.coordination.LocalTrajectory`, via the runtime codec);
2. decodes what its neighbours N_i(t) sent (the agent delivers only messages of
   robots it senses) and detects conflicts: common regions of the two trajectories;
3. orders each conflict with :mod:`ltlfleet.coordination.priority` (plan cost D less
   age and passage-depth terms, ties by name; both sides compare the messages they
   exchanged, so they agree), and adds the sensed people who would meet it on its way
   (:mod:`ltlfleet.coordination.people`: they outrank every robot). With no
   higher-priority conflict it keeps its plan. Steps 1--3 are
   :mod:`~ltlfleet.runtime.strategies.local_comm_exchange`;
4. otherwise it yields: the conflict regions (the regions its trajectory shares with
   higher-priority neighbours' trajectories) are O_conf, Algorithm 1
   (:func:`~ltlfleet.control.tree.sampling.grow_local_tree`) grows a tree to a leaf
   outside the sensing disc, and the global replan
   (:func:`~ltlfleet.planning.optimal_plan`) runs from the leaf's (region, Büchi set)
   with O_conf blocked; the robot replays the branch's inputs, then installs that plan,
   or, if it is infeasible, waits at the leaf until its normal plan is clear. A yield
   to people only *gives way*: the leaf is where the robot stands out of their
   predicted paths (possibly where it is), and there it lets them pass. No leaf within
   N_max samples: it holds for ``hold_retry_s`` and retries (a ``hold`` event). In a
   passage with no way round it backs out to a refuge instead, committed
   (:mod:`~ltlfleet.runtime.strategies.local_comm_retreat`).
If the task is lost (a trap state) it stops, records one ``hold`` event, and
broadcasts a ``hold`` trajectory of infinite potential (it never outranks anyone).
Every command passes the safety stop and the wall stop (``local_comm_motion.guard``).
Events: ``conflict`` once per conflict episode by the robot that yields, ``hold`` when
waiting or when no leaf was found, ``replan`` (by the agent) for every installed plan.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ltlfleet.control.nominal import PlanProgress, start_progress
from ltlfleet.control.tree.sampling import LocalTreeResult, grow_local_tree
from ltlfleet.control.tree.steering import end_pose
from ltlfleet.coordination import Conflict, LocalTrajectory
from ltlfleet.coordination.motion import detour_point, upcoming_regions
from ltlfleet.coordination.progress import remaining_plan_cost_m
from ltlfleet.dynamics import Command
from ltlfleet.geometry import Point
from ltlfleet.planning import Plan
from ltlfleet.runtime.strategies import AgentContext, Decision, Event, Observation, Outgoing
from ltlfleet.runtime.strategies import local_comm_exchange as exchange
from ltlfleet.runtime.strategies import local_comm_jam as jam
from ltlfleet.runtime.strategies import local_comm_retreat as retreat
from ltlfleet.runtime.strategies.local_comm_exchange import CHANNEL
from ltlfleet.runtime.strategies.local_comm_memory import BranchStep, LocalCommMemory
from ltlfleet.runtime.strategies.local_comm_motion import (
    conflict_regions,
    drive,
    guard,
    people_coming,
    replan,
    tree_context,
)
from ltlfleet.runtime.strategies.local_comm_wait import turn_while_waiting
from ltlfleet.runtime.strategies.nominal import lost_event, task_lost
from ltlfleet.sim.events import TREE_NO_LEAF
from ltlfleet.transport import codec

__all__ = ["CHANNEL", "BranchStep", "LocalCommMemory", "LocalCommStrategy", "make"]

_STOP = Command()
_AHEAD = 6  # plan regions looked at when building the local trajectory
_OFF_BRANCH_M = 0.05  # abandon a branch when this far from where replay puts us
_PAUSE_LIMIT_S = 3.0  # abandon a branch whose replay the safety stop paused this long
_VIA_MARGIN_M = 0.03  # extra clearance asked of the straight line from a leaf to the plan
_VIA_REACHED_M = 0.1  # the region-centre detour counts as done within this
_PEOPLE_WAIT_S = 8.0  # let walkers pass this long, then plan round their regions
_LET_PASS_MIN_S = 1.0  # ... and at least this long


@dataclass(frozen=True, slots=True)
class LocalCommStrategy:
    """Section III-A's local-communication replanning; memory is :class:`LocalCommMemory`."""

    channels: tuple[str, ...] = (CHANNEL,)

    def initial_memory(self) -> LocalCommMemory:
        return LocalCommMemory()

    # ------------------------------------------------------------------ messages

    def _trajectory(
        self, ctx: AgentContext, obs: Observation, path: list[Point], mem: LocalCommMemory,
        mode: Literal["plan", "local", "hold"], progress: PlanProgress | None = None,
    ) -> LocalTrajectory:
        """The broadcast with its priority data; ``progress`` is the plan being installed
        this tick, if any. decide() checked ``obs.region``."""
        pot = (  # the priority quantity: it falls with every region entered along the plan
            remaining_plan_cost_m(progress or obs.progress, ctx.ts)
            if obs.region is not None and not mem.lost else math.inf
        )
        defer = tuple(sorted((mem.defer_to if obs.time_s < mem.defer_until_s else frozenset())
                             | set(retreat.committed_to(mem.retreat, obs.time_s))))
        return exchange.local_trajectory(ctx, obs, path, seq=mem.seq, mode=mode,
                                         potential_m=pot, yields_to=defer,
                                         waited_s=mem.waited_s)

    def _plan_path(self, ctx: AgentContext, progress: PlanProgress) -> list[Point]:
        return [ctx.centres[r] for r in upcoming_regions(progress, _AHEAD)]

    def _branch_path(self, mem: LocalCommMemory, k: int, tau_s: float) -> list[Point]:
        return [end_pose(s.start, s.command.v_mps, s.command.w_radps, tau_s).point
                for s in mem.branch[k:]]

    # ------------------------------------------------------------------ decide

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: LocalCommMemory
    ) -> Decision[LocalCommMemory]:
        mem = replace(memory, seq=memory.seq + 1)
        received = exchange.received(obs)
        if obs.region is None:  # off the map: stop, stay silent
            return Decision(_STOP, mem)
        if task_lost(ctx, obs):  # a trap state: nothing to replan for
            events = () if mem.lost else (lost_event(ctx, obs),)  # once per episode
            mem = replace(mem, mode="hold", lost=True, branch=(), pending=None, via=None,
                          hold_until_s=obs.time_s, waiting=False)
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, events)
        if mem.lost:  # out of the trap again (it can only have crossed an obstacle)
            mem = replace(mem, lost=False)
        if mem.retreat is not None and mem.retreat.route:  # walkers coming, or a robot on
            if not (people_coming(ctx, obs) or retreat.blocked(ctx, obs, mem.retreat)):  # it
                return self._retreat(ctx, obs, mem, ())
            mem = replace(mem, retreat=None, mode="hold", hold_until_s=obs.time_s)
        if mem.mode == "local":
            return self._follow_branch(ctx, obs, mem, received)
        if mem.mode == "hold":
            return self._hold(ctx, obs, mem, received)
        return self._follow_plan(ctx, obs, mem, received, obs.progress, None, ())

    def _follow_plan(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        received: list[LocalTrajectory], progress: PlanProgress, plan: Plan | None,
        events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        if plan is None and progress.deviated:
            plan = replan(ctx, obs.region, obs.buchi, frozenset())  # type: ignore[arg-type]
            if plan is not None:
                progress = start_progress(plan, obs.region)  # type: ignore[arg-type]
                events = (*events, Event("deviation", "off route: replanned"))
        if plan is not None or mem.via is None:  # is the straight line to the target clear?
            via = detour_point(
                ctx.workspace, obs.pose.point, obs.region, progress.target,
                ctx.centres[progress.target], footprint_m=ctx.footprint_radius_m,
                margin_m=_VIA_MARGIN_M,
            )
            mem = replace(mem, via=via)
        reached = max(_VIA_REACHED_M, ctx.nominal.arrive_radius_m)  # the follower stops there
        if mem.via is not None and obs.pose.point.distance_to(mem.via) <= reached:
            mem = replace(mem, via=None)
        path = ([mem.via] if mem.via is not None else []) + self._plan_path(ctx, progress)
        me = self._trajectory(ctx, obs, path, mem, "plan")
        higher = [*exchange.outranking(ctx, me, mem.last_sent, received),
                  *exchange.people_in_the_way(ctx, obs, me)]
        if higher:
            return self._yield(ctx, obs, mem, higher, events)
        goal = mem.via if mem.via is not None else ctx.centres[progress.target]
        want = drive(ctx, obs.pose, goal, progress)
        cmd = guard(ctx, obs, want)
        mem = replace(mem, mode="plan", yielding_to=frozenset(), waiting=False, retreat=None,
                      blocked_s=mem.blocked_s + ctx.dt_s if cmd != want else 0.0)
        if mem.blocked_s >= ctx.local_comm.block_timeout_s:
            return self._defer(ctx, obs, mem, me, received, events, want)
        return self._finish(ctx, obs, mem, cmd, path, "plan", plan, events)

    def _defer(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory, me: LocalTrajectory,
        received: list[LocalTrajectory], events: tuple[Event, ...], want: Command,
    ) -> Decision[LocalCommMemory]:
        """Held by the safety stop too long: defer to the stuck robots in its way, or go
        round a holding one that defers to it (:mod:`.local_comm_jam`)."""
        conflicts = jam.blockers(ctx, obs, me, received, want, mem.last_sent)
        stuck = [] if conflicts else jam.stuck_yielders(ctx, obs, me, received, want)
        if not (conflicts or stuck):  # they are making way (or it is a person): keep waiting
            return self._finish(ctx, obs, mem, _STOP, [], "plan", None, events)
        mem, wait_s = replace(mem, blocked_s=0.0), ctx.local_comm.block_timeout_s
        if stuck:  # it found no way out: go round it, keeping the priority
            ev = Event("conflict", f"blocked {wait_s:.0f} s by "
                       f"{','.join(c.other for c in stuck)}, which cannot make way")
            return self._yield(ctx, obs, mem, stuck, (*events, ev))
        who = frozenset(c.other for c in conflicts)
        mem = replace(mem, defer_to=who, defer_until_s=obs.time_s + ctx.local_comm.defer_s,
                      yielding_to=mem.yielding_to | who)
        ev = Event("conflict", f"blocked {wait_s:.0f} s: defer to {','.join(sorted(who))}")
        return self._yield(ctx, obs, mem, conflicts, (*events, ev))

    def _yield(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        higher: list[Conflict], events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        """Run Algorithm 1 around the higher-priority trajectories, then the global replan."""
        o_conf = conflict_regions(ctx, higher)
        others = frozenset(c.other for c in higher)
        new = others - mem.yielding_to
        evs = list(events)
        if new:
            common = sorted({r for c in higher for r in c.regions})
            who = ",".join(sorted(others))
            evs.append(Event("conflict", f"yield to {who} in {','.join(common)}"))
        people_only = all(c.message.potential_m == -math.inf for c in higher)
        tree_ctx = tree_context(ctx, obs, o_conf, higher if people_only else [])
        rng = np.random.default_rng([ctx.seed, ctx.index, mem.trees])
        res = grow_local_tree(obs.pose, obs.buchi, tree_ctx, rng)
        mem = replace(mem, trees=mem.trees + 1, yielding_to=mem.yielding_to | others,
                      people_only=people_only)
        if res.found and len(res.branch) == 1:  # out of the walkers' way already
            return self._stand_clear(ctx, obs, mem, tuple(evs))
        leaf = res.branch_nodes[-1] if res.found else None
        pending = None if leaf is None else replan(ctx, leaf.region, leaf.buchi, o_conf)
        back = None if pending is not None else retreat.plan_retreat(
            ctx, obs, higher, None if leaf is None else leaf.region)
        if back is not None:  # no way round from inside a passage: back out, committed
            evs.append(Event("conflict", f"back out to {ctx.ts.names[back.route[-1]]} for "
                             f"{back.keeper}"))
            back = retreat.renewed(mem.retreat, back, obs.time_s)
            return self._retreat(ctx, obs, replace(mem, retreat=back, waiting=False, branch=(),
                                                   pending=None), tuple(evs))
        if not res.found:
            rj = res.rejected
            why = (f"buchi {rj.empty_buchi}, potential {rj.infinite_potential}, "
                   f"outside {rj.outside}, obstacle {rj.obstacle}, unsafe {rj.unsafe}")
            evs.append(Event("hold", f"{TREE_NO_LEAF} in {res.samples} samples ({why}; "
                             f"{len(res.nodes)} nodes)"))
            mem = replace(mem, mode="hold", hold_until_s=obs.time_s + ctx.local_comm.hold_retry_s,
                          waiting=False, branch=(), pending=None)
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, tuple(evs))
        return self._start_branch(ctx, obs, mem, res, o_conf, pending, tuple(evs))

    def _start_branch(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory, res: LocalTreeResult,
        o_conf: frozenset[int], pending: Plan | None, events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        nodes = res.branch_nodes
        steps = tuple(BranchStep(a.pose, b.command) for a, b in itertools.pairwise(nodes))
        mem = replace(mem, mode="local", branch=steps, branch_start_s=obs.time_s,
                      pending=pending, blocked=o_conf, waiting=False, paused_s=0.0)
        path = [n.pose.point for n in nodes[1:]]
        cmd = guard(ctx, obs, steps[0].command)
        if cmd != steps[0].command:
            mem = replace(mem, branch_start_s=obs.time_s + ctx.dt_s)
            cmd = _STOP
        return self._finish(ctx, obs, mem, cmd, path, "local", None, events)

    def _follow_branch(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        received: list[LocalTrajectory],
    ) -> Decision[LocalCommMemory]:
        tau = ctx.local_comm.tau_s
        elapsed = obs.time_s - mem.branch_start_s
        k = math.floor(elapsed / tau + 1e-9)
        if k >= len(mem.branch):
            return self._end_branch(ctx, obs, mem, received)
        step = mem.branch[k]
        expect = end_pose(step.start, step.command.v_mps, step.command.w_radps, elapsed - k * tau)
        if expect.point.distance_to(obs.pose.point) > _OFF_BRANCH_M:
            return self._regrow(ctx, obs, mem, "left the local branch (blocked?)")
        path = self._branch_path(mem, k, tau)
        cmd = guard(ctx, obs, step.command)
        if cmd != step.command:  # someone is in the way: pause the replay, keep the branch
            paused = mem.paused_s + ctx.dt_s
            if paused >= _PAUSE_LIMIT_S or people_coming(ctx, obs):  # stale: a new tree now
                return self._regrow(ctx, obs, mem, f"local branch blocked for {paused:.1f} s")
            mem = replace(mem, branch_start_s=mem.branch_start_s + ctx.dt_s, paused_s=paused)
            cmd = _STOP
        return self._finish(ctx, obs, mem, cmd, path, "local", None, ())

    def _regrow(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory, why: str
    ) -> Decision[LocalCommMemory]:
        """The branch cannot be replayed: yield afresh at once to people coming at the
        robot (a paused replay let walkers reach it), else hold and retry."""
        mem = replace(mem, mode="hold", hold_until_s=obs.time_s, branch=(), paused_s=0.0,
                      waiting=False)
        coming = people_coming(ctx, obs)
        if coming:
            return self._yield(ctx, obs, mem, coming, (Event("hold", f"{why}: new tree"),))
        ev = Event("hold", f"{why}: holding, will retry")
        return self._finish(ctx, obs, mem, _STOP, [], "hold", None, (ev,))

    def _end_branch(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        received: list[LocalTrajectory],
    ) -> Decision[LocalCommMemory]:
        region = obs.region
        assert region is not None
        plan = mem.pending
        if mem.people_only:  # a walker moves on: its regions stay open if it is out of the way
            free = replan(ctx, region, obs.buchi, frozenset())
            cand = None if free is None else self._trajectory(
                ctx, obs, self._plan_path(ctx, start_progress(free, region)), mem, "plan")
            if cand is not None and not exchange.outranking(ctx, cand, mem.last_sent, received):
                if exchange.people_in_the_way(ctx, obs, cand):  # out of their way: let them pass
                    return self._stand_clear(ctx, obs, replace(mem, branch=(), pending=None), ())
                plan = free
        if plan is None or plan.start != region:
            plan = replan(ctx, region, obs.buchi, mem.blocked)
        mem = replace(mem, branch=(), pending=None)
        if plan is None:  # the only way on is through the conflict: wait at the leaf
            ev = Event("hold", "plan around the conflict infeasible: waiting for it to clear")
            mem = replace(mem, mode="hold", waiting=True, hold_until_s=obs.time_s)
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, (ev,))
        mem = replace(mem, mode="plan")
        return self._follow_plan(ctx, obs, mem, received, start_progress(plan, region), plan, ())

    def _hold(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        received: list[LocalTrajectory],
    ) -> Decision[LocalCommMemory]:
        region = obs.region
        assert region is not None
        me = self._trajectory(ctx, obs, [], mem, "hold")
        higher = exchange.outranking(ctx, me, mem.last_sent, received)
        if higher and obs.time_s >= mem.hold_until_s:
            return self._yield(ctx, obs, mem, higher, ())
        if obs.time_s < mem.hold_until_s:
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, ())
        plan = replan(ctx, region, obs.buchi, frozenset())
        if plan is None:
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, ())
        progress = start_progress(plan, region)
        cand = self._trajectory(ctx, obs, self._plan_path(ctx, progress), mem, "plan")
        if mem.waiting:
            robots = exchange.outranking(ctx, cand, mem.last_sent, received)
            people = exchange.people_in_the_way(ctx, obs, cand)
            if people and not robots and mem.people_only:
                if obs.time_s - mem.hold_until_s < _PEOPLE_WAIT_S:  # stay (or step) clear
                    return self._yield(ctx, obs, mem, people, ())
                plan = replan(ctx, region, obs.buchi, conflict_regions(ctx, people)) or plan
                progress = start_progress(plan, region)  # long wait: go round them
            elif robots or people or (mem.people_only and obs.time_s - mem.hold_until_s
                                      < _LET_PASS_MIN_S):  # no flapping on the threshold
                return self._finish(ctx, obs, mem, _STOP, [], "hold", None, ())
        mem = replace(mem, mode="plan", waiting=False)
        return self._follow_plan(ctx, obs, mem, received, progress, plan, ())

    def _retreat(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        """Back out along the passage; in the refuge wait (committed) for it to clear."""
        assert mem.retreat is not None
        r, cmd = retreat.step(ctx, obs, mem.retreat)
        if cmd is None:  # :meth:`_hold` ends the wait, :meth:`_follow_plan` the commitment
            ev = Event("hold", "backed out of the passage: waiting for it to clear")
            mem = replace(mem, retreat=r, mode="hold", waiting=True, hold_until_s=obs.time_s,
                          people_only=False)
            return self._finish(ctx, obs, mem, _STOP, [], "hold", None, (*events, ev))
        path = [ctx.centres[i] for i in r.route]
        mem = replace(mem, retreat=r, mode="hold", waiting=False)
        return self._finish(ctx, obs, mem, cmd, path, "local", None, events)

    def _stand_clear(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory,
        events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        """Out of the walkers' predicted paths: wait where it stands for them to pass
        (``hold_until_s`` keeps when the wait began; :meth:`_hold` ends it)."""
        if not mem.waiting:
            events = (*events, Event("hold", "out of the walkers' way: letting them pass"))
        since = mem.hold_until_s if mem.waiting else obs.time_s
        mem = replace(mem, mode="hold", waiting=True, hold_until_s=since, branch=(),
                      pending=None)
        return self._finish(ctx, obs, mem, _STOP, [], "hold", None, events)

    # ------------------------------------------------------------------ helpers

    def _finish(
        self, ctx: AgentContext, obs: Observation, mem: LocalCommMemory, cmd: Command,
        path: list[Point], mode: Literal["plan", "local", "hold"], plan: Plan | None,
        events: tuple[Event, ...],
    ) -> Decision[LocalCommMemory]:
        if mode == "hold" and mem.waiting and mem.people_only and cmd == _STOP:
            cmd = turn_while_waiting(ctx, obs)  # letting walkers pass: face the way on
        fresh = None if plan is None or obs.region is None else start_progress(plan, obs.region)
        msg = self._trajectory(ctx, obs, path, mem, mode, fresh)
        # age: time since the last accepting state (V_P = 0), whatever the robot did
        accepting = obs.region is not None and ctx.task.potential(obs.region, obs.buchi) == 0.0
        waited = 0.0 if accepting else mem.waited_s + ctx.dt_s
        mem = replace(mem, last_sent=msg, waited_s=waited)
        out = (Outgoing(CHANNEL, codec.encode(msg)),)
        return Decision(cmd, mem, plan, events, out)


def make(ctx: AgentContext) -> LocalCommStrategy:
    """Factory registered as ``local-comm``."""
    return LocalCommStrategy()
