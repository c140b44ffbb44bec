"""The ``mic`` wrapper: any strategy, shared with a person who may take the robot over.

:func:`wrap` (registered as :data:`WRAPPERS["mic"] <ltlfleet.runtime.strategies.WRAPPERS>`)
returns a strategy that, every tick,

1. runs the wrapped strategy -- nominal, Algorithm 1 or the MPC, whichever is active --
   to get the autonomous command u_r (it keeps running, so plans, replans, messages and
   MPC warm starts carry on during a takeover);
2. advances the takeover clock (:func:`ltlfleet.humans.inputs.update_takeover`) with the
   human command of the tick (``obs.human``): the first input starts a takeover, 0.5 s
   without input hands the robot back; ``takeover`` and ``handback`` events;
3. under takeover, applies the guarded mixed-initiative controller
   (:func:`ltlfleet.control.mic.mix`) with the distances sensed now: static obstacles
   and the workspace walls, sensed robots and people (with their velocities), and the
   trap regions of the robot's current Büchi set; a ``veto`` event when the human,
   pushing, starts being overruled (kappa below ``veto_kappa`` or the guard cutting the
   human part), and a ``veto`` end line when they regain authority.

Decisions made under takeover are ``human_driven``: the trace marks them for the figure.
Outside a takeover the wrapped strategy's decision passes through unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from ltlfleet.control.mic import MicResult, Obstacle, Surroundings, margin_problems, mix
from ltlfleet.dynamics import Command
from ltlfleet.errors import ScenarioError
from ltlfleet.humans.inputs import Takeover, is_input, update_takeover
from ltlfleet.planning import avoid_regions
from ltlfleet.runtime.strategies import AgentContext, Decision, Event, Observation, Strategy
from ltlfleet.runtime.strategies.human_sources import static_shapes

__all__ = ["MicMemory", "MixedInitiative", "surroundings", "wrap"]

M = TypeVar("M")


@dataclass(frozen=True, slots=True)
class MicMemory(Generic[M]):
    """The wrapped strategy's memory, the takeover clock and the last MIC outcome."""

    inner: M
    takeover: Takeover = field(default_factory=Takeover)
    vetoing: bool = False
    last: MicResult | None = None


def surroundings(ctx: AgentContext, obs: Observation) -> Surroundings:
    """What the guard must keep clear of, for this robot and tick.

    The trap regions are :func:`ltlfleet.planning.avoid_regions` (the one rule the
    shield and the MPC use too).
    """
    discs: tuple[Obstacle, ...] = tuple(d.disc for d in obs.robots + obs.people)
    ws = ctx.workspace
    traps = avoid_regions(ctx.task, obs.buchi, obs.region)
    return Surroundings(
        robot_radius_m=ctx.footprint_radius_m,
        obstacles=static_shapes(ctx) + discs,
        traps=tuple(ws.regions[i].shape for i in sorted(traps)),
        boundary=ws.bounds,
    )


def _veto_detail(res: MicResult) -> str:
    return (
        f"kappa={res.kappa:.2f} human_scale={res.human_scale:.2f} "
        f"d_o={res.d_obstacle_m:.2f}m d_t={res.d_trap_m:.2f}m"
    )


@dataclass(frozen=True, slots=True, eq=False)
class MixedInitiative(Generic[M]):
    """A strategy wrapped by the mixed-initiative controller (see the module docstring)."""

    inner: Strategy[M]

    @property
    def channels(self) -> tuple[str, ...]:
        return self.inner.channels

    def initial_memory(self) -> MicMemory[M]:
        return MicMemory(self.inner.initial_memory())

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: MicMemory[M]
    ) -> Decision[MicMemory[M]]:
        auto = self.inner.decide(ctx, obs, memory.inner)
        clock, change = update_takeover(memory.takeover, obs.time_s, obs.human, ctx.mic, ctx.bounds)
        events = list(auto.events)
        if change == "takeover":
            events.append(Event("takeover", "human input"))
        elif change == "handback":
            events.append(Event("handback", f"no input for {ctx.mic.takeover_timeout_s:g} s"))
        if not clock.active:
            if memory.vetoing:
                events.append(Event("veto", "end (handback)"))
            mem = MicMemory(auto.memory, clock, False, None)
            return Decision(auto.command, mem, auto.plan, tuple(events), auto.outgoing, False)
        pushing = is_input(obs.human, ctx.mic, ctx.bounds)
        u_h = obs.human if pushing and obs.human is not None else Command()
        res = mix(
            obs.pose, auto.command, u_h, surroundings(ctx, obs), ctx.mic,
            bounds=ctx.bounds, dt_s=ctx.dt_s,
        )  # fmt: skip
        vetoing = pushing and (
            res.kappa < ctx.mic.veto_kappa or res.human_scale < res.kappa - 1e-6
        )
        if vetoing and not memory.vetoing:
            events.append(Event("veto", _veto_detail(res)))
        elif memory.vetoing and not vetoing:
            events.append(Event("veto", "end"))
        mem = MicMemory(auto.memory, clock, vetoing, res)
        return Decision(res.command, mem, auto.plan, tuple(events), auto.outgoing, True)


def wrap(inner: Strategy[Any], ctx: AgentContext) -> MixedInitiative[Any]:
    """Wrapper registered as ``mic``: applied by the runner to robots a human may drive.

    Raises ScenarioError when the scenario's d_s and eps are too small for the robot's
    speed and tick (docs/mic.md, assumption 2): nobody may drive a robot whose guard
    cannot hold. The runner then records ``human_input_unavailable`` and runs it alone.
    """
    problems = margin_problems(ctx.mic, v_max_mps=ctx.bounds.v_max_mps, dt_s=ctx.dt_s)
    if problems:
        raise ScenarioError(f"mic for {ctx.name}: " + "; ".join(problems))
    return MixedInitiative(inner)
