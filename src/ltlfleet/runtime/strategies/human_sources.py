"""Human input sources for the runner: ``make(spec, ctx, scenario_dir) -> HumanInputSource``.

Registered in :data:`ltlfleet.runtime.strategies.HUMAN_SOURCES` for the three kinds of
:class:`~ltlfleet.world.config.HumanInputSpec`:

* ``scripted`` -- :class:`ScriptedSource` over the spec's ``entries`` (a ``timeline`` file
  is read into ``entries`` by :func:`ltlfleet.io.human_timeline.resolve_human_inputs`
  when the scenario is loaded with :func:`ltlfleet.io.scenario.load_scenario`);
* ``adversarial`` -- :class:`AdversarialSource`, full speed at the nearest ``target``;
* ``joystick`` -- a live gamepad (:class:`ltlfleet.humans.joystick.JoystickSource`).

Every source is silent (None) outside ``[start_s, end_s]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ltlfleet.dynamics import Command, UnicycleParams
from ltlfleet.errors import MissingExtraError, ScenarioError
from ltlfleet.geometry import Shape
from ltlfleet.humans.inputs import TargetKind, Timeline, adversarial_command, nearest_target
from ltlfleet.runtime.strategies import AgentContext, HumanInputSource, HumanView
from ltlfleet.world.config import HumanInputSpec, loop_period

__all__ = ["AdversarialSource", "ScriptedSource", "make", "static_shapes"]


def static_shapes(ctx: AgentContext) -> tuple[Shape, ...]:
    """Obstacle shapes and the shapes of blocked regions of the robot's workspace."""
    ws = ctx.workspace
    return tuple(ws.obstacles) + tuple(ws.regions[i].shape for i in sorted(ws.blocked))


@dataclass(frozen=True, slots=True)
class _Window:
    start_s: float
    end_s: float | None

    def open(self, t_s: float) -> bool:
        return t_s >= self.start_s and (self.end_s is None or t_s < self.end_s)


@dataclass(frozen=True, slots=True, eq=False)
class AdversarialSource:
    """Drives at full speed toward the nearest ``target`` (person, obstacle, trap, robot)."""

    target: TargetKind
    ctx: AgentContext
    window: _Window

    def command(self, view: HumanView, kind: TargetKind) -> Command:
        ws = self.ctx.workspace
        point = nearest_target(
            view.pose,
            kind,
            people=view.people,
            robots=view.robots,
            obstacles=static_shapes(self.ctx),
            traps=tuple(ws.regions[i].shape for i in sorted(view.trap_regions)),
        )
        return adversarial_command(view.pose, point, self.ctx.bounds)

    def poll(self, view: HumanView) -> Command | None:
        if not self.window.open(view.time_s):
            return None
        return self.command(view, self.target)


@dataclass(frozen=True, slots=True, eq=False)
class ScriptedSource:
    """Plays a robot's timeline rows; adversarial rows aim at their target."""

    robot: str
    timeline: Timeline
    adversary: AdversarialSource

    def poll(self, view: HumanView) -> Command | None:
        if not self.adversary.window.open(view.time_s):
            return None
        seg = self.timeline.at(self.robot, view.time_s)
        if seg is None or not seg.takeover:
            return None
        if seg.target is not None:
            return self.adversary.command(view, seg.target)
        return seg.command


def _joystick(spec: HumanInputSpec, bounds: UnicycleParams) -> HumanInputSource:
    from ltlfleet.humans.joystick import JoystickSource

    try:
        return JoystickSource(
            bounds, index=spec.joystick_index, axis_v=spec.axis_v, axis_w=spec.axis_w
        )
    except (MissingExtraError, LookupError) as exc:
        raise ScenarioError(f"human input for {spec.robot}: {exc}") from None


def make(spec: HumanInputSpec, ctx: AgentContext, scenario_dir: Path) -> HumanInputSource:
    """The source a human_inputs entry describes (``scenario_dir`` is not needed here)."""
    window = _Window(spec.start_s, spec.end_s)
    adversary = AdversarialSource(spec.target, ctx, window)
    if spec.source == "adversarial":
        return adversary
    if spec.source == "joystick":
        return _joystick(spec, ctx.bounds)
    if spec.timeline is not None and not spec.entries:
        raise ScenarioError(
            f"human input for {spec.robot}: timeline {spec.timeline!r} was not read; "
            "load the scenario with ltlfleet.io.scenario.load_scenario"
        )
    rows = tuple(r for r in spec.entries if r.robot == spec.robot)
    if not rows:
        raise ScenarioError(f"human input for {spec.robot}: the timeline has no rows for it")
    try:
        timeline = Timeline.from_rows(rows, period_s=loop_period(spec, rows))
    except ValueError as exc:
        raise ScenarioError(f"human input for {spec.robot}: {exc}") from None
    return ScriptedSource(spec.robot, timeline, adversary)
