"""The simulator side of a distributed run: the world, the people and the shared clock.

:class:`SimServer` owns the world (:mod:`ltlfleet.sim.world`) and drives time. Tick k:

1. distances, contacts and sensing for every robot (as in the in-process runner);
   the metrics fold them in;
2. liveliness: which agents are up (``NS/alive/agent/<robot>``). An agent that
   vanished is *lost*: its robot is halted (zero command) until an agent for it comes
   back (*rejoined*); both are events in the report;
3. one :class:`~ltlfleet.transport.wire.WorldView` per robot on ``NS/sim/view/<robot>``:
   pose, region and Büchi set as the simulator tracks them, the detections inside the
   robot's sensing radius, whether it is halted, and how many broadcasts each sensed
   robot said (in its command of tick k - 1) it published, so the agent can wait for
   exactly those before it decides (the in-process rule: heard at the next tick);
4. the server waits for a :class:`~ltlfleet.transport.wire.CommandMsg` of tick k from
   every live agent, at most ``tick_timeout_s`` of wall clock, then applies what has
   arrived. A robot without a command for tick k holds still (zero command, the safe
   choice for a unicycle); a command for an earlier tick is **late**: counted and
   discarded, never applied out of time. Commands that never arrive are **dropped**;
5. the world steps by dt (optionally paced to the wall clock with ``real_time``).

The result is the in-process runner's :class:`~ltlfleet.runtime.runner.RunResult`
(so the same report and figures are made from it) plus :class:`TransportStats`.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ltlfleet.dynamics import Command, UnicycleParams, saturate
from ltlfleet.errors import FormatError, LtlfleetError
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import Plan, compile_robot_tasks, optimal_plan
from ltlfleet.runtime.agent import TimedEvent
from ltlfleet.runtime.metrics import MetricsAccumulator
from ltlfleet.runtime.runner import RunResult, Trace
from ltlfleet.runtime.setup import person_model
from ltlfleet.runtime.tick_hook import TickHook, TickState
from ltlfleet.sim.collisions import obstacle_field, step_geometry
from ltlfleet.sim.sensing import detections_from_distances
from ltlfleet.sim.world import RobotModel, SimModel, initial_world, step_world
from ltlfleet.transport import codec
from ltlfleet.transport.bus import LivelinessBus, wait_for_sample
from ltlfleet.transport.wire import CommandMsg, SentCount, SimStatus, Topics, WorldView
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario
from ltlfleet.world.scenario_models import RandomWalkMotion

__all__ = ["RobotTransport", "SimServer", "TransportStats", "world_model"]


@dataclass(frozen=True, slots=True, eq=False)
class WorldSide:
    """What the simulator needs of a scenario: the model, the initial plans, the seeds."""

    model: SimModel
    plans: tuple[Plan, ...]
    strategy_names: tuple[str, ...]
    person_seeds: tuple[int | None, ...]
    human_robots: frozenset[int]


def world_model(sc: Scenario, *, strategy: str | None = None) -> WorldSide:
    """Compile the tasks and build the world model, without building any strategy."""
    ws = sc.workspace_model()
    tasks = compile_robot_tasks(sc)
    robots, plans, names = [], [], []
    name = strategy or sc.strategy
    humans = {h.robot for h in sc.human_inputs}
    for i, spec in enumerate(sc.robots):
        task = tasks[i]
        start = Pose(spec.start.x_m, spec.start.y_m, spec.start.theta_rad)
        bounds = UnicycleParams(spec.v_max_mps, spec.w_max_radps, spec.a_max_mps2)
        robots.append(RobotModel(spec.name, start, bounds, spec.footprint_radius_m,
                                 spec.sensing_radius_m, task))  # fmt: skip
        plans.append(optimal_plan(task, sc.start_region(i), gamma=sc.gamma, robot=spec.name))
        names.append(f"{name}+mic" if spec.name in humans else name)
    people = tuple(person_model(p, ws) for p in sc.people)
    seeds = tuple(
        p.motion.seed if isinstance(p.motion, RandomWalkMotion) else None for p in sc.people
    )
    model = SimModel(ws, tuple(robots), people, sc.dt_s)
    human_idx = frozenset(i for i, r in enumerate(sc.robots) if r.name in humans)
    return WorldSide(model, tuple(plans), tuple(names), seeds, human_idx)


@dataclass(slots=True)
class RobotTransport:
    """Per-robot message accounting of one run (see :class:`TransportStats`)."""

    views_sent: int = 0
    on_time: int = 0
    late: int = 0
    missing: int = 0
    halted_ticks: int = 0
    losses: int = 0
    rejoins: int = 0
    injected_drops: int = 0
    late_broadcasts: dict[int, int] = field(default_factory=dict)  # incarnation -> total
    cpu_s: float = 0.0
    cpu_first_s: float | None = None
    latency_s: list[float] = field(default_factory=list)
    round_trip_s: list[float] = field(default_factory=list)

    @property
    def dropped(self) -> int:
        """Commands that never arrived (missing ones that did not turn up late either)."""
        return max(0, self.missing - self.late)

    @property
    def broadcasts_late(self) -> int:
        """Neighbours' broadcasts this robot's agents did not hold in time (all incarnations)."""
        return sum(self.late_broadcasts.values())


def _quantiles(xs: list[float]) -> dict[str, float | None]:
    if not xs:
        return {"median": None, "p99": None}
    arr = np.asarray(xs)
    return {"median": float(statistics.median(xs)), "p99": float(np.quantile(arr, 0.99))}


@dataclass(slots=True)
class TransportStats:
    """What happened to the messages of a distributed run, per robot and in total."""

    robots: dict[str, RobotTransport]
    ticks: int = 0
    wall_s: float = 0.0
    views_dropped_by_faults: int = 0
    malformed: int = 0

    def to_json(self) -> dict[str, Any]:
        """The ``transport`` section of report.json (docs/distributed.md)."""
        per = {}
        for name, r in self.robots.items():
            per[name] = {
                "views_sent": r.views_sent,
                "commands_on_time": r.on_time,
                "commands_late": r.late,
                "commands_dropped": r.dropped,
                "ticks_without_command": r.missing,
                "ticks_halted": r.halted_ticks,
                "agent_losses": r.losses,
                "agent_rejoins": r.rejoins,
                "injected_drops_agent": r.injected_drops,
                "broadcasts_late": r.broadcasts_late,
                "agent_cpu_s": round(r.cpu_s, 6),
                "agent_cpu_in_run_s": round(r.cpu_s - (r.cpu_first_s or r.cpu_s), 6),
                "latency_s": _quantiles(r.latency_s),
                "round_trip_s": _quantiles(r.round_trip_s),
            }
        all_lat = [x for r in self.robots.values() for x in r.latency_s]
        all_rtt = [x for r in self.robots.values() for x in r.round_trip_s]
        return {
            "ticks": self.ticks,
            "wall_s": round(self.wall_s, 6),
            "late": sum(r.late for r in self.robots.values()),
            "dropped": sum(r.dropped for r in self.robots.values()),
            "broadcasts_late": sum(r.broadcasts_late for r in self.robots.values()),
            "injected_drops_sim": self.views_dropped_by_faults,
            "malformed": self.malformed,
            "latency_s": _quantiles(all_lat),
            "round_trip_s": _quantiles(all_rtt),
            "robots": per,
        }


class SimServer:
    """Runs the world and the clock over a bus; agents run elsewhere (module docstring)."""

    def __init__(
        self,
        sc: Scenario,
        bus: LivelinessBus,
        *,
        duration_s: float | None = None,
        seed: int | None = None,
        strategy: str | None = None,
        params: RuntimeParams | None = None,
        topics: Topics | None = None,
        on_tick: Callable[[float], None] | None = None,
        world: WorldSide | None = None,
        injected_drops: Callable[[], int] | None = None,
    ) -> None:
        self.sc = sc
        self.bus = bus
        self.params = params if params is not None else sc.runtime
        self.topics = topics if topics is not None else Topics()
        self.duration_s = sc.duration_s if duration_s is None else duration_s
        self.seed = sc.seed if seed is None else seed
        self.side = world if world is not None else world_model(sc, strategy=strategy)
        self.on_tick = on_tick
        # a watcher (the live view): called at the start of every tick, may pause the clock;
        # it sees no agents (they run elsewhere) and cannot change the world
        self.before_tick: TickHook | None = None
        self._injected = injected_drops
        names = self.side.model.robot_names
        self.stats = TransportStats({n: RobotTransport() for n in names})
        self._index = {n: i for i, n in enumerate(names)}
        self._cmds = bus.subscribe(self.topics.all_commands)
        self._token = bus.declare_token(self.topics.sim_alive)

    def alive_robots(self) -> frozenset[str]:
        keys = self.bus.alive(self.topics.all_agents_alive)
        return frozenset(r for k in keys if (r := self.topics.robot_of(k)) in self._index)

    def wait_for_agents(self, timeout_s: float | None = None) -> None:
        """Block until every robot's agent is alive; LtlfleetError naming the missing ones."""
        limit = self.params.startup_timeout_s if timeout_s is None else timeout_s
        deadline = time.monotonic() + limit
        names = self.side.model.robot_names
        while True:
            up = self.alive_robots()
            if up >= set(names):
                return
            if time.monotonic() > deadline:
                missing = ", ".join(n for n in names if n not in up)
                raise LtlfleetError(f"agents not up after {limit:g} s: {missing}")
            self._status("waiting", 0, 0.0)
            time.sleep(0.05)

    def _status(self, state: Literal["waiting", "running", "done"], tick: int, t: float) -> None:
        msg = SimStatus(state, tick, t, self.side.model.robot_names)
        self.bus.publish(self.topics.status, codec.encode(msg))

    def run(self) -> RunResult:
        """Run the whole clock; returns the run's result (transport figures in ``stats``)."""
        model, plans = self.side.model, self.side.plans
        n, p = len(model.robots), len(model.people)
        rng = np.random.default_rng(self.seed)
        person_rngs = [
            np.random.default_rng(s if s is not None else [self.seed, k])
            for k, s in enumerate(self.side.person_seeds)
        ]
        world = initial_world(model, rng)
        steps = max(0, round(self.duration_s / model.dt_s))
        obstacles = obstacle_field(model.workspace)
        metrics = MetricsAccumulator(model, world)
        times = np.arange(steps + 1, dtype=np.float64) * model.dt_s
        robots_tr = np.zeros((steps + 1, n, 5))
        human_tr = np.zeros((steps + 1, n), dtype=bool)
        people_tr = np.zeros((steps + 1, p, 2))
        events: list[TimedEvent] = []
        names, pnames = model.robot_names, model.person_names
        laps: dict[str, dict[int, tuple[int, int]]] = {nm: {} for nm in names}
        was_alive = set(self.alive_robots())
        sent: dict[str, tuple[SentCount, ...]] = {}  # broadcasts of the last tick, per robot
        t_wall0 = time.monotonic()
        self._status("running", 0, 0.0)
        for k in range(steps + 1):
            t = float(times[k])
            if self.before_tick is not None:
                self.before_tick(TickState(t, k, k == steps, model, world, (), events))
            rxy, pxy = world.robot_xy(), world.person_xy()
            geo = step_geometry(rxy, model.robot_radii, pxy, model.person_radii, obstacles)
            events += metrics.observe(t, geo, world)
            robots_tr[k, :, 0:2] = rxy
            robots_tr[k, :, 2] = [r.pose.theta_rad for r in world.robots]
            if p:
                people_tr[k] = pxy
            if k == steps:
                break
            alive = set(self.alive_robots())
            for nm in names:
                if nm in was_alive and nm not in alive:
                    self.stats.robots[nm].losses += 1
                    events.append(TimedEvent(t, nm, "agent_lost", "robot halted"))
                elif nm not in was_alive and nm in alive and k > 0:
                    self.stats.robots[nm].rejoins += 1
                    events.append(TimedEvent(t, nm, "agent_rejoined", "robot released"))
            was_alive = alive
            rdata = (names, rxy, world.robot_velocity(), model.robot_radii)
            pdata = (pnames, pxy, world.person_velocity(), model.person_radii)
            sent_at = time.time()
            for i, nm in enumerate(names):
                det = detections_from_distances(
                    i, model.robots[i].sensing_radius_m, geo.robot_dist, geo.person_dist,
                    rdata, pdata,
                )  # fmt: skip
                rs = world.robots[i]
                human = i in self.side.human_robots
                view = WorldView(
                    nm, k, t, rs.pose, rs.command, rs.region, rs.buchi, det.robots, det.people,
                    nm not in alive, self.params.tick_timeout_s,
                    tuple(Point(float(x), float(y)) for x, y in pxy) if human else (),
                    tuple(Point(float(x), float(y)) for j, (x, y) in enumerate(rxy) if j != i)
                    if human else (),
                    tuple(c for d in det.robots for c in sent.get(d.name, ())),
                )  # fmt: skip
                self.bus.publish(self.topics.view(nm), codec.encode(view))
                self.stats.robots[nm].views_sent += 1
            got = self._collect(k, alive, sent_at)
            sent = {nm: msg.broadcasts for nm, msg in got.items()}
            commands: list[Command] = []
            for i, nm in enumerate(names):
                rt = self.stats.robots[nm]
                msg = got.get(nm)
                if nm not in alive:
                    rt.halted_ticks += 1
                if msg is None:
                    if nm in alive:
                        rt.missing += 1
                    commands.append(Command())
                    continue
                laps[nm][msg.incarnation] = (msg.laps, msg.replans)
                rt.late_broadcasts[msg.incarnation] = msg.broadcasts_late
                if rt.cpu_first_s is None:
                    rt.cpu_first_s = msg.cpu_s
                rt.cpu_s = msg.cpu_s if msg.cpu_s > rt.cpu_s else rt.cpu_s
                cmd = saturate(msg.command, model.robots[i].bounds)
                commands.append(cmd)
                human_tr[k, i] = msg.human_driven
                events += [TimedEvent(t, nm, e.kind, e.detail) for e in msg.events]
            for i, cmd in enumerate(commands):
                robots_tr[k, i, 3] = cmd.v_mps
                robots_tr[k, i, 4] = cmd.w_radps
            world, outcome = step_world(world, commands, model, rng, person_rngs)
            events += metrics.after_step(world, outcome)
            if self.params.real_time:
                delay = t_wall0 + (k + 1) * model.dt_s - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if self.on_tick is not None:
                self.on_tick(float(times[k + 1]))
        self._drain_late(steps)
        for _ in range(3):  # status is best effort: say it a few times
            self._status("done", steps, steps * model.dt_s)
        self.stats.ticks = steps
        self.stats.wall_s = time.monotonic() - t_wall0
        if self._injected is not None:
            self.stats.views_dropped_by_faults = self._injected()
        events.sort(key=lambda e: e.time_s)
        lap_totals = [sum(v[0] for v in laps[nm].values()) for nm in names]
        replan_totals = [sum(v[1] for v in laps[nm].values()) for nm in names]
        stats = metrics.finish(lap_totals, replan_totals, events)
        for a in (times, robots_tr, human_tr, people_tr):
            a.setflags(write=False)
        return RunResult(
            model=model, plans=plans, final_plans=plans, stats=stats, events=tuple(events),
            collisions=metrics.collisions, trace=Trace(times, robots_tr, human_tr, people_tr),
            duration_s=steps * model.dt_s, seed=self.seed, strategies=self.side.strategy_names,
            final_world=world, collision_totals=metrics.totals(),
        )  # fmt: skip

    def _collect(self, k: int, alive: set[str], sent_at: float) -> dict[str, CommandMsg]:
        """Commands of tick ``k`` that arrive before the deadline; count late ones."""
        got: dict[str, CommandMsg] = {}
        deadline = time.monotonic() + self.params.tick_timeout_s
        while True:
            for sample in self._cmds.drain():
                msg = self._decode(sample.payload)
                if msg is None or msg.robot not in self._index:
                    self.stats.malformed += 1
                    continue
                rt = self.stats.robots[msg.robot]
                rt.injected_drops = max(rt.injected_drops, msg.injected_drops)
                if msg.tick < k:
                    rt.late += 1
                elif msg.tick == k and msg.robot not in got:
                    now = time.time()
                    rt.on_time += 1
                    rt.latency_s.append(max(0.0, now - msg.sent_wall_s))
                    rt.round_trip_s.append(max(0.0, now - sent_at))
                    got[msg.robot] = msg
            if alive <= got.keys():
                return got
            left = deadline - time.monotonic()
            if left <= 0:
                return got
            if not wait_for_sample(self._cmds, min(left, 0.05)):
                time.sleep(0.0005 if left > 0.0005 else 0.0)

    def _drain_late(self, k: int) -> None:
        for sample in self._cmds.drain():
            msg = self._decode(sample.payload)
            if msg is not None and msg.robot in self._index and msg.tick < k:
                self.stats.robots[msg.robot].late += 1

    @staticmethod
    def _decode(payload: bytes) -> CommandMsg | None:
        try:
            return codec.decode_as(payload, CommandMsg)
        except FormatError:
            return None

    def close(self) -> None:
        self._cmds.close()
        self._token.undeclare()
