"""The strategy interface: how a robot's agent turns what it knows into a command.

A *strategy* is the decision part of a robot's agent: the nominal controller, the
local-communication replanner (Algorithm 1, ``local-comm``), the communication-free
MPC (``comm-free``), possibly wrapped by the mixed-initiative controller for robots
a person may drive. The agent (:class:`ltlfleet.runtime.agent.Agent`) owns all state;
a strategy is a pure function of its inputs plus an explicit *memory* value it gets
back every tick.

The contract
------------
``Strategy[M]`` (a Protocol, generic in the memory type ``M``)::

    channels: tuple[str, ...]                   # message channels it listens to
    def initial_memory(self) -> M
    def decide(self, ctx: AgentContext, obs: Observation, memory: M) -> Decision[M]

* :class:`AgentContext` -- fixed for the run: robot name and index, input bounds,
  footprint and sensing radii, its compiled ``Task`` (``ltlfleet.planning``), the
  ``Workspace`` and ``TransitionSystem``, region centres, ``dt_s``, ``gamma`` and the
  typed parameter models (``nominal``, ``mpc``, ``local_comm``, ``mic``, ``shield``,
  ``cbf``, ``orca``),
  and the ``HumanInputSpec`` entries that name this robot.
* :class:`Observation` -- this tick: ``time_s``, the robot's ``pose``, ``last_command``,
  current ``region`` (index or None), its tracked Büchi set ``buchi``, its
  ``progress`` (:class:`~ltlfleet.control.nominal.PlanProgress`, already advanced for
  the region it is in), the ``robots`` and ``people`` it senses
  (:class:`~ltlfleet.sim.sensing.SensedDisc`: kind, name, position, velocity, radius;
  only those inside its sensing radius), the ``messages`` it received from its
  neighbours since the last tick (:class:`Received`), and ``human`` -- the human
  command for this robot this tick, or None.
* :class:`Decision` -- the ``command`` (filtered by the safety shield,
  :mod:`ltlfleet.control.shield`, unless ``shield.enabled`` is off, then saturated
  again by the simulator), the new
  ``memory``, optionally a new ``plan`` (a replan: the agent restarts its progress
  on it and records a ``replan`` event), ``events`` (typed :class:`Event`, time-stamped
  by the agent), ``outgoing`` messages (:class:`Outgoing`; the agent publishes them on
  ``fleet/robot/<name>/<channel>``), and ``human_driven`` (the command was shaped by
  a human input: the figure marks those segments).

A strategy factory takes the context and returns a strategy (build solvers here,
once per robot): ``StrategyFactory = Callable[[AgentContext], Strategy[Any]]``.

Registries (name -> ``"module:attribute"``, imported lazily so that e.g. CasADi is
only loaded when the MPC is used):

* :data:`STRATEGIES` -- ``"nominal"``, ``"local-comm"``, ``"comm-free"`` and the
  baselines ``"orca"`` and ``"cbf"`` (docs/baselines.md); each module
  defines ``make(ctx) -> Strategy``. Add one with a one-line edit.
* :data:`WRAPPERS` -- ``"mic"``: ``wrap(inner: Strategy, ctx) -> Strategy``, applied
  by the runner to every robot that a ``human_inputs`` entry names.
* :data:`HUMAN_SOURCES` -- per ``HumanInputSpec.source`` (``scripted``, ...):
  ``make(spec, ctx, scenario_dir) -> HumanInputSource``; the runner polls
  ``source.poll(view: HumanView) -> Command | None`` every tick.

Messages: an agent only hears robots it senses (the sender must be among
``obs.robots``), one tick late in-process (all agents read their inboxes before any
of them decides), exactly what the paper's neighbour set N_i(t) allows.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar

from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.errors import ScenarioError
from ltlfleet.geometry import Point, Pose
from ltlfleet.sim.events import Event, EventKind
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.world import TransitionSystem, Workspace
from ltlfleet.world.config import (
    CbfParams,
    HumanInputSpec,
    LocalCommParams,
    MicParams,
    MpcParams,
    NominalParams,
    OrcaParams,
    ShieldParams,
)

if TYPE_CHECKING:
    from ltlfleet.control.nominal import PlanProgress
    from ltlfleet.planning import Plan, Task

__all__ = [
    "HUMAN_SOURCES",
    "STRATEGIES",
    "WRAPPERS",
    "AgentContext",
    "Decision",
    "Event",
    "EventKind",
    "HumanInputSource",
    "HumanView",
    "Observation",
    "Outgoing",
    "Received",
    "SensedDisc",
    "Strategy",
    "StrategyFactory",
    "load_human_source",
    "load_strategy",
    "load_wrapper",
]

M = TypeVar("M")

@dataclass(frozen=True, slots=True)
class Outgoing:
    """A message to broadcast; published on ``fleet/robot/<sender>/<channel>``."""

    channel: str
    payload: bytes


@dataclass(frozen=True, slots=True)
class Received:
    """A message from a neighbour, as bytes (decode with ``ltlfleet.transport.codec``)."""

    channel: str
    sender: str
    payload: bytes


@dataclass(frozen=True, slots=True, eq=False)
class AgentContext:
    """What a robot's agent knows for the whole run."""

    name: str
    index: int
    bounds: UnicycleParams
    footprint_radius_m: float
    sensing_radius_m: float
    task: Task
    workspace: Workspace
    ts: TransitionSystem
    centres: tuple[Point, ...]
    dt_s: float
    gamma: float
    nominal: NominalParams
    mpc: MpcParams
    local_comm: LocalCommParams
    mic: MicParams
    human_inputs: tuple[HumanInputSpec, ...] = ()
    seed: int = 0  # the run's seed; a strategy that samples derives its generators from it
    shield: ShieldParams = field(default_factory=lambda: ShieldParams.model_validate({}))
    cbf: CbfParams = field(default_factory=lambda: CbfParams.model_validate({}))
    orca: OrcaParams = field(default_factory=lambda: OrcaParams.model_validate({}))


@dataclass(frozen=True, slots=True)
class Observation:
    """What a robot knows this tick (sensed, received, tracked)."""

    time_s: float
    pose: Pose
    last_command: Command
    region: int | None
    buchi: frozenset[int]
    progress: PlanProgress
    robots: tuple[SensedDisc, ...]
    people: tuple[SensedDisc, ...]
    messages: tuple[Received, ...] = ()
    human: Command | None = None


@dataclass(frozen=True, slots=True)
class Decision(Generic[M]):
    """What a strategy decided this tick."""

    command: Command
    memory: M
    plan: Plan | None = None
    events: tuple[Event, ...] = ()
    outgoing: tuple[Outgoing, ...] = ()
    human_driven: bool = False


class Strategy(Protocol[M]):
    """A decision rule; state lives in the memory value, not in the strategy."""

    @property
    def channels(self) -> tuple[str, ...]:
        """Message channels this strategy listens to (may be empty)."""
        ...

    def initial_memory(self) -> M: ...

    def decide(self, ctx: AgentContext, obs: Observation, memory: M) -> Decision[M]: ...


StrategyFactory = Callable[[AgentContext], "Strategy[Any]"]
StrategyWrapper = Callable[["Strategy[Any]", AgentContext], "Strategy[Any]"]


@dataclass(frozen=True, slots=True)
class HumanView:
    """What a human input source may look at: the driven robot and the world around it.

    ``people`` are all people's positions (the person knows where everyone is);
    ``trap_regions`` those of the robot's current Büchi set.
    """

    time_s: float
    pose: Pose
    people: tuple[Point, ...]
    robots: tuple[Point, ...]
    trap_regions: frozenset[int]


class HumanInputSource(Protocol):
    """Yields the human's command for one robot, or None when the human is idle."""

    def poll(self, view: HumanView) -> Command | None: ...


HumanSourceFactory = Callable[[HumanInputSpec, AgentContext, Path], HumanInputSource]

STRATEGIES: dict[str, str] = {
    "nominal": "ltlfleet.runtime.strategies.nominal:make",
    "local-comm": "ltlfleet.runtime.strategies.local_comm:make",
    "comm-free": "ltlfleet.runtime.strategies.comm_free:make",
    "cbf": "ltlfleet.runtime.strategies.cbf:make",
    "orca": "ltlfleet.runtime.strategies.orca:make",
}

WRAPPERS: dict[str, str] = {
    "mic": "ltlfleet.runtime.strategies.mixed_initiative:wrap",
}

HUMAN_SOURCES: dict[str, str] = {
    "scripted": "ltlfleet.runtime.strategies.human_sources:make",
    "adversarial": "ltlfleet.runtime.strategies.human_sources:make",
    "joystick": "ltlfleet.runtime.strategies.human_sources:make",
}


def _load(registry: dict[str, str], name: str, what: str) -> Any:
    try:
        target = registry[name]
    except KeyError:
        known = ", ".join(sorted(registry))
        raise ScenarioError(f"unknown {what} {name!r} (known: {known})") from None
    module_name, _, attr = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        raise ScenarioError(f"{what} {name!r} is not available in this build") from None
    return getattr(module, attr)


def load_strategy(name: str) -> StrategyFactory:
    """The factory registered under ``name``; ScenarioError if unknown or not built."""
    factory: StrategyFactory = _load(STRATEGIES, name, "strategy")
    return factory


def load_wrapper(name: str) -> StrategyWrapper:
    """The strategy wrapper registered under ``name`` (``mic``)."""
    wrapper: StrategyWrapper = _load(WRAPPERS, name, "strategy wrapper")
    return wrapper


def load_human_source(kind: str) -> HumanSourceFactory:
    """The factory of human input sources of ``kind`` (``scripted``, ...)."""
    factory: HumanSourceFactory = _load(HUMAN_SOURCES, kind, "human input source")
    return factory
