"""The pydantic models of a scenario file's sections (see docs/scenarios.md).

Every model is frozen and forbids unknown keys. Units are in the key names. The
top-level :class:`~ltlfleet.world.scenario.Scenario` and its validation live in
:mod:`ltlfleet.world.scenario`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from ltlfleet.geometry import Box, Point, Polygon, Shape
from ltlfleet.world._strict import StrictModel

Atom = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
XY = tuple[float, float]


_Frozen = StrictModel  # frozen, extra keys refused, numbers finite and in range


class GridSpec(_Frozen):
    """``rows x cols`` square cells ``R1..R(rows*cols)``, row by row from the lower-left."""

    rows: int = Field(ge=1)
    cols: int = Field(ge=1)
    cell_m: float = Field(gt=0)
    x0_m: float = 0.0
    y0_m: float = 0.0


class ShapeSpec(_Frozen):
    """Exactly one of ``box: [xmin, ymin, xmax, ymax]`` or ``polygon: [[x, y], ...]``, metres."""

    box: tuple[float, float, float, float] | None = None
    polygon: list[XY] | None = Field(None, min_length=3)

    @model_validator(mode="after")
    def _one_shape(self) -> ShapeSpec:
        if (self.box is None) == (self.polygon is None):
            raise ValueError("give exactly one of 'box' or 'polygon'")
        if self.box is not None:
            x0, y0, x1, y1 = self.box
            if not (x0 < x1 and y0 < y1):
                raise ValueError(
                    "box must be [xmin, ymin, xmax, ymax], xmin < xmax and ymin < ymax"
                )
        return self

    def shape(self) -> Shape:
        if self.box is not None:
            return Box(*self.box)
        assert self.polygon is not None
        return Polygon(tuple(Point(x, y) for x, y in self.polygon))


class RegionSpec(ShapeSpec):
    """A named region (box or polygon); its name is an atom of the tasks."""

    name: Atom


class WorkspaceSpec(_Frozen):
    """A grid and/or named regions, extra labels per region, obstacles."""

    grid: GridSpec | None = None
    regions: list[RegionSpec] = Field(default_factory=list)
    labels: dict[Atom, list[str]] = Field(
        default_factory=dict, description="extra atom -> region names carrying it"
    )
    obstacles: list[str | ShapeSpec] = Field(
        default_factory=list, description="region names (kept, blocked) or shapes"
    )

    @model_validator(mode="after")
    def _something(self) -> WorkspaceSpec:
        if self.grid is None and not self.regions:
            raise ValueError("give a 'grid' or a list of 'regions' (or both)")
        return self


class PoseSpec(_Frozen):
    x_m: float
    y_m: float
    theta_rad: float = 0.0


class RobotSpec(_Frozen):
    """One robot: start pose, LTL task, input bounds and sizes (the paper's values by default)."""

    name: Atom
    start: PoseSpec
    task: str = Field(min_length=1, description="LTL formula over region names and labels")
    v_max_mps: float = Field(0.35, gt=0, le=50)
    w_max_radps: float = Field(0.35, gt=0, le=100)
    a_max_mps2: float | None = Field(
        None, gt=0, le=1000, description="bound on the change of linear speed (None: none)"
    )
    footprint_radius_m: float = Field(0.15, gt=0, le=100)
    sensing_radius_m: float = Field(0.8, gt=0)
    color: str | None = None


class ScriptedMotion(_Frozen):
    """Walk the waypoints at a constant speed from ``start_s`` (and again if ``loop``)."""

    kind: Literal["scripted"]
    waypoints: list[XY] = Field(min_length=1)
    speed_mps: float = Field(gt=0, le=50)
    loop: bool = False
    start_s: float = Field(0.0, ge=0)


class RandomWalkMotion(_Frozen):
    """A seeded random walk inside ``area`` (default: the workspace bounds)."""

    kind: Literal["random-walk"]
    start: XY
    speed_mps: float = Field(gt=0, le=50)
    turn_rate_radps: float = Field(0.5, ge=0, le=100, description="std of the heading change rate")
    seed: int | None = Field(None, ge=0, description="default: derived from the scenario seed")
    area: tuple[float, float, float, float] | None = None


class GoalSeekingMotion(_Frozen):
    """Walk straight to each goal in turn, ignoring robots (cycling if ``loop``)."""

    kind: Literal["goal-seeking"]
    start: XY
    goals: list[XY] = Field(min_length=1)
    speed_mps: float = Field(gt=0, le=50)
    loop: bool = True
    start_s: float = Field(0.0, ge=0)


class SocialForceMotion(_Frozen):
    """Helbing & Molnár's social forces: to each goal, away from people, robots and walls.

    The table of parameters, units, defaults and references is in docs/scenarios.md.
    """

    kind: Literal["social"]
    start: XY
    goals: list[XY] = Field(default_factory=list, description="empty: drawn in free space")
    speed_mps: float = Field(gt=0, le=50, description="desired walking speed v0")
    speed_max_mps: float | None = Field(None, gt=0, le=50, description="default 1.3 v0")
    relaxation_time_s: float = Field(0.5, gt=0, le=100)
    people_strength_mps2: float = Field(2.0, ge=0, le=1000)
    people_range_m: float = Field(0.3, gt=0, le=100)
    robot_strength_mps2: float = Field(3.0, ge=0, le=1000)
    robot_range_m: float = Field(0.4, gt=0, le=100)
    wall_strength_mps2: float = Field(3.0, ge=0, le=1000)
    wall_range_m: float = Field(0.15, gt=0, le=100)
    anisotropy: float = Field(0.35, ge=0, le=1)
    noise_mps2: float = Field(0.05, ge=0, le=100)
    patience_s: float = Field(60.0, gt=0)
    pause_s: float = Field(0.0, ge=0)
    loop: bool = True
    start_s: float = Field(0.0, ge=0)
    seed: int | None = Field(None, ge=0, description="default: derived from the scenario seed")

    @model_validator(mode="after")
    def _cap(self) -> SocialForceMotion:
        if self.speed_max_mps is not None and self.speed_max_mps < self.speed_mps:
            raise ValueError("speed_max_mps must be at least speed_mps (or left out)")
        return self


Motion = Annotated[
    ScriptedMotion | RandomWalkMotion | GoalSeekingMotion | SocialForceMotion,
    Field(discriminator="kind"),
]


class PersonSpec(_Frozen):
    """A person: a moving obstacle with a round footprint."""

    name: Atom
    radius_m: float = Field(0.25, gt=0, le=100)
    motion: Motion
