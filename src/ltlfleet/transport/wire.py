"""Topics and messages of the distributed runtime (one simulator, one process per robot).

Key expressions (``NS`` is the namespace, ``fleet`` by default; one run per namespace
and network):

====================================  ===========  ====================================
topic                                 from -> to   message
====================================  ===========  ====================================
``NS/sim/view/<robot>``               sim -> agent :class:`WorldView`, once per tick
``NS/agent/<robot>/cmd``              agent -> sim :class:`CommandMsg`, reply to a view
``NS/sim/status``                     sim -> all   :class:`SimStatus` (running, done)
``NS/robot/<robot>/<channel>``        agent -> all strategy broadcasts (e.g. H6's local
                                                   trajectories), each framed by a
                                                   :class:`BroadcastHeader` line
``NS/alive/sim``                      liveliness   the simulator is up
``NS/alive/agent/<robot>``            liveliness   the agent of ``<robot>`` is up
====================================  ===========  ====================================

Every payload is a codec message (:mod:`ltlfleet.transport.codec`): JSON with a type name
and a schema version, so that a mismatched build is refused with a clear error rather
than misread. :func:`register_wire_types` registers them (idempotent).

Broadcast bookkeeping (the in-process rule "a broadcast of tick k is heard at tick
k + 1", kept over a network whatever the load): an agent frames each broadcast it
publishes while answering the view of tick k with a :class:`BroadcastHeader` saying
tick k (:func:`wrap_broadcast`), and its :class:`CommandMsg` of tick k lists how many it
published per channel (:class:`SentCount`). The simulator copies the counts of the
robots that each robot senses into that robot's :class:`WorldView` of tick k + 1, so the
receiving agent knows exactly which broadcasts to wait for before it decides.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal

from ltlfleet.dynamics import Command
from ltlfleet.errors import FormatError
from ltlfleet.geometry import Point, Pose
from ltlfleet.planning import Plan
from ltlfleet.sim.events import Event
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.transport import codec

__all__ = [
    "DEFAULT_NAMESPACE",
    "BroadcastHeader",
    "CommandMsg",
    "SentCount",
    "SimStatus",
    "Topics",
    "WorldView",
    "register_wire_types",
    "unwrap_broadcast",
    "wrap_broadcast",
]

DEFAULT_NAMESPACE = "fleet"


@dataclass(frozen=True, slots=True)
class Topics:
    """The key expressions of one run, derived from its namespace."""

    ns: str = DEFAULT_NAMESPACE

    def view(self, robot: str) -> str:
        return f"{self.ns}/sim/view/{robot}"

    def command(self, robot: str) -> str:
        return f"{self.ns}/agent/{robot}/cmd"

    @property
    def all_commands(self) -> str:
        return f"{self.ns}/agent/*/cmd"

    @property
    def status(self) -> str:
        return f"{self.ns}/sim/status"

    def broadcast(self, robot: str, channel: str) -> str:
        return f"{self.ns}/robot/{robot}/{channel}"

    def all_broadcasts(self, channel: str) -> str:
        return f"{self.ns}/robot/*/{channel}"

    @property
    def sim_alive(self) -> str:
        return f"{self.ns}/alive/sim"

    def agent_alive(self, robot: str) -> str:
        return f"{self.ns}/alive/agent/{robot}"

    @property
    def all_agents_alive(self) -> str:
        return f"{self.ns}/alive/agent/*"

    def robot_of(self, topic: str) -> str | None:
        """The robot name in a command, broadcast or liveliness topic, else None."""
        parts = topic.split("/")
        prefix = self.ns.split("/")
        if parts[: len(prefix)] != prefix:
            return None
        rest = parts[len(prefix) :]
        if len(rest) >= 3 and rest[0] in ("agent", "robot"):
            return rest[1]
        if len(rest) == 3 and rest[:2] == ["alive", "agent"]:
            return rest[2]
        return None


@dataclass(frozen=True, slots=True)
class SentCount:
    """``robot`` published ``count`` broadcasts on ``channel`` while answering ``tick``."""

    robot: str
    tick: int
    channel: str
    count: int


@dataclass(frozen=True, slots=True)
class BroadcastHeader:
    """The frame of one broadcast: who sent it, answering the view of which tick."""

    MESSAGE_TYPE: ClassVar[str] = "ltlfleet.broadcast_header"
    SCHEMA_VERSION: ClassVar[int] = 1

    robot: str
    tick: int


def wrap_broadcast(header: BroadcastHeader, payload: bytes) -> bytes:
    """The header's codec line, a newline, then the strategy's bytes unchanged.

    The codec writes compact JSON (a newline inside a string is escaped), so the first
    newline ends the header whatever the payload holds.
    """
    return codec.encode(header) + b"\n" + payload


def unwrap_broadcast(data: bytes) -> tuple[BroadcastHeader, bytes]:
    """Split a framed broadcast; FormatError if it has no valid header."""
    head, sep, payload = data.partition(b"\n")
    if not sep:
        raise FormatError("broadcast without a header line")
    return codec.decode_as(head, BroadcastHeader), payload


@dataclass(frozen=True, slots=True)
class WorldView:
    """What the simulator tells one robot's agent at tick ``tick`` (time ``time_s``).

    ``region`` and ``buchi`` are tracked by the simulator from the regions the robot
    actually entered, so a restarted agent resumes from them (it replans from
    (region, Büchi set)); ``halted`` says the simulator holds the robot still because
    its agent was lost. ``reply_within_s`` is the wall-clock budget for the command.
    ``everyone_people`` / ``everyone_robots`` (all positions) are filled only for robots a
    human input may drive: the person at the joystick sees the whole room.
    ``broadcasts`` (v2) are the counts of broadcasts that the robots in ``robots``
    published at tick ``tick - 1``, as their commands of that tick said: the agent
    waits for them before deciding (a robot whose command did not arrive has none).
    """

    MESSAGE_TYPE: ClassVar[str] = "ltlfleet.world_view"
    SCHEMA_VERSION: ClassVar[int] = 2

    robot: str
    tick: int
    time_s: float
    pose: Pose
    last_command: Command
    region: int | None
    buchi: frozenset[int]
    robots: tuple[SensedDisc, ...] = ()
    people: tuple[SensedDisc, ...] = ()
    halted: bool = False
    reply_within_s: float = 0.0
    everyone_people: tuple[Point, ...] = ()
    everyone_robots: tuple[Point, ...] = ()
    broadcasts: tuple[SentCount, ...] = ()


@dataclass(frozen=True, slots=True)
class CommandMsg:
    """An agent's reply to the view of ``tick``: its command and what happened.

    ``sent_wall_s`` (the sender's ``time.time()``) lets the benchmark measure latency;
    ``events`` are the agent's report events of this tick (replans, conflicts, ...).
    ``incarnation`` identifies one run of the agent process (a restart gets a new one);
    ``laps`` and ``replans`` are that incarnation's running totals, ``cpu_s`` its CPU
    time so far and ``injected_drops`` the messages its fault layer dropped.
    ``broadcasts`` (v2) counts what the agent broadcast at this tick, per channel;
    ``broadcasts_late`` is this incarnation's running total of neighbours' broadcasts
    it did not hold when it decided the tick after theirs (it waited, then went on).
    ``plan`` (v3) is the agent's plan when it differs from the last one this incarnation
    sent (so always in its first reply), else None: the simulator reports the final plans.
    """

    MESSAGE_TYPE: ClassVar[str] = "ltlfleet.command"
    SCHEMA_VERSION: ClassVar[int] = 3

    robot: str
    tick: int
    command: Command
    events: tuple[Event, ...] = ()
    human_driven: bool = False
    incarnation: int = 0
    sent_wall_s: float = 0.0
    laps: int = 0
    replans: int = 0
    cpu_s: float = 0.0
    injected_drops: int = 0
    broadcasts: tuple[SentCount, ...] = ()
    broadcasts_late: int = 0
    plan: Plan | None = None


@dataclass(frozen=True, slots=True)
class SimStatus:
    """The simulator's state: ``waiting`` for agents, ``running``, or ``done``."""

    MESSAGE_TYPE: ClassVar[str] = "ltlfleet.sim_status"
    SCHEMA_VERSION: ClassVar[int] = 1

    state: Literal["waiting", "running", "done"]
    tick: int
    time_s: float
    robots: tuple[str, ...] = ()


def register_wire_types() -> None:
    """Register the runtime's wire messages with the codec (safe to call repeatedly)."""
    for cls in (WorldView, CommandMsg, SimStatus, BroadcastHeader):
        codec.register(cls)


register_wire_types()
