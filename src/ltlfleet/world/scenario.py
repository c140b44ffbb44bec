"""The typed scenario: one experiment (workspace, robots, people, controllers, timing).

A scenario comes from a mapping (parsed YAML, see :func:`ltlfleet.io.load_scenario`)
through :func:`scenario_from_dict`, which checks both the shape of the data (pydantic)
and its meaning (region names exist, start poses are free, tasks parse and mention
only atoms some region carries, names are unique). Every problem becomes a
:class:`~ltlfleet.errors.ScenarioError` whose lines read ``<source>: <key path>: <reason>``,
e.g. ``robots[1].task: column 9: unexpected end of formula``.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from typing import Any, Literal

from pydantic import Field, PrivateAttr, ValidationError, field_validator, model_validator

from ltlfleet.errors import BudgetExceededError, LtlSyntaxError, ScenarioError
from ltlfleet.geometry import Point, distance_point_shape
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets
from ltlfleet.logic import Formula, parse
from ltlfleet.world.config import (
    BASELINES,
    CbfParams,
    HumanInputSpec,
    LocalCommParams,
    MicParams,
    MpcParams,
    NominalParams,
    OrcaParams,
    RuntimeParams,
    ShieldParams,
    Strategy,
)
from ltlfleet.world.grid import grid_workspace
from ltlfleet.world.polygons import polygon_workspace
from ltlfleet.world.regions import Region, Workspace
from ltlfleet.world.scenario_errors import pydantic_problems, raise_problems
from ltlfleet.world.scenario_limits import check_sizes
from ltlfleet.world.scenario_models import (
    GoalSeekingMotion,
    GridSpec,
    PersonSpec,
    PoseSpec,
    RandomWalkMotion,
    RegionSpec,
    RobotSpec,
    ScriptedMotion,
    ShapeSpec,
    SocialForceMotion,
    WorkspaceSpec,
    _Frozen,
)
from ltlfleet.world.transition_system import TransitionSystem, transition_system


class Scenario(_Frozen):
    """A whole experiment. Build it with :func:`scenario_from_dict` to get every check."""

    name: str = ""
    description: str = ""
    workspace: WorkspaceSpec
    robots: list[RobotSpec] = Field(min_length=1)
    people: list[PersonSpec] = Field(default_factory=list)
    strategy: Strategy = "nominal"
    nominal: NominalParams = Field(default_factory=lambda: NominalParams.model_validate({}))
    mpc: MpcParams = Field(default_factory=lambda: MpcParams.model_validate({}))
    local_comm: LocalCommParams = Field(default_factory=lambda: LocalCommParams.model_validate({}))
    mic: MicParams = Field(default_factory=lambda: MicParams.model_validate({}))
    shield: ShieldParams = Field(default_factory=lambda: ShieldParams.model_validate({}))
    cbf: CbfParams = Field(default_factory=lambda: CbfParams.model_validate({}))
    orca: OrcaParams = Field(default_factory=lambda: OrcaParams.model_validate({}))
    human_inputs: list[HumanInputSpec] = Field(default_factory=list)
    runtime: RuntimeParams = Field(default_factory=lambda: RuntimeParams.model_validate({}))
    gamma: float = Field(10.0, gt=0, description="suffix weight of the plan cost")
    connectivity: Literal[4, 8] = 4
    duration_s: float = Field(60.0, gt=0, le=1e7)
    dt_s: float = Field(0.1, ge=1e-3, le=10.0)
    seed: int = Field(0, ge=0)
    budgets: dict[str, int] = Field(
        default_factory=dict, description="resource budgets raised or lowered (docs/limits.md)"
    )

    @model_validator(mode="before")
    @classmethod
    def _baseline_unshielded(cls, data: object) -> object:
        """A baseline strategy (``BASELINES``) runs unshielded unless ``shield`` says
        ``enabled`` (docs/baselines.md): the method itself is measured."""
        name = data.get("strategy") if isinstance(data, Mapping) else None
        if not isinstance(data, Mapping) or not isinstance(name, str) or name not in BASELINES:
            return data
        shield = data.get("shield")
        if shield is None:
            return {**data, "shield": {"enabled": False}}
        if isinstance(shield, Mapping) and "enabled" not in shield:
            return {**data, "shield": {**shield, "enabled": False}}
        return data

    @field_validator("shield", mode="before")
    @classmethod
    def _shield_switch(cls, value: object) -> object:
        """``shield: true`` / ``false`` is short for ``shield: {enabled: ...}``."""
        return {"enabled": value} if isinstance(value, bool) else value

    # Caches remember what they were built from, so a model_copy(update=...) that changes
    # the workspace or the connectivity never sees a stale model.
    _workspace: tuple[WorkspaceSpec, Workspace] | None = PrivateAttr(None)
    _ts: tuple[Workspace, int, TransitionSystem] | None = PrivateAttr(None)

    @field_validator("budgets")
    @classmethod
    def _known_budgets(cls, value: dict[str, int]) -> dict[str, int]:
        for name, n in value.items():
            if name not in Budgets.names():
                raise ValueError(f"unknown budget {name!r} (known: {', '.join(Budgets.names())})")
            if n < 1:
                raise ValueError(f"budget {name} must be a positive integer, got {n}")
        return value

    def limits(self) -> Budgets:
        """The budgets of this scenario: the defaults with its ``budgets:`` entries."""
        return DEFAULT_BUDGETS.with_overrides(self.budgets)

    def workspace_model(self) -> Workspace:
        """The workspace (built once, then cached)."""
        hit = self._workspace
        if hit is None or hit[0] is not self.workspace:
            hit = self._workspace = (self.workspace, build_workspace(self.workspace))
        return hit[1]

    def transition_system(self) -> TransitionSystem:
        """The transition system of the workspace with the scenario's connectivity (cached)."""
        ws = self.workspace_model()
        hit = self._ts
        if hit is None or hit[0] is not ws or hit[1] != self.connectivity:
            ts = transition_system(ws, connectivity=self.connectivity)
            hit = self._ts = (ws, self.connectivity, ts)
        return hit[2]

    def robot(self, name: str) -> RobotSpec:
        for r in self.robots:
            if r.name == name:
                return r
        known = ", ".join(r.name for r in self.robots)
        raise ScenarioError(f"no robot named {name!r} (robots: {known})")

    def robot_index(self, name: str) -> int:
        return self.robots.index(self.robot(name))

    def task_formula(self, robot: str | int) -> Formula:
        spec = self.robots[robot] if isinstance(robot, int) else self.robot(robot)
        # declared regions and labels are atoms even when they start with F, G or X
        return parse(spec.task, atoms=self.workspace_model().atoms)

    def start_region(self, robot: str | int) -> int:
        """Index of the region the robot starts in."""
        spec = self.robots[robot] if isinstance(robot, int) else self.robot(robot)
        i = self.workspace_model().region_index_at(Point(spec.start.x_m, spec.start.y_m))
        if i is None:  # excluded by validation
            raise ScenarioError(f"robot {spec.name}: start pose outside the workspace")
        return i


def build_workspace(spec: WorkspaceSpec | Scenario) -> Workspace:
    """The :class:`Workspace` a workspace section (or a whole scenario) describes.

    Grid cells come first (``R1`` is index 0), then the named regions in file order.
    Obstacles given as names block those regions; obstacle shapes block every region
    they overlap and are kept as shapes for geometric checks.
    """
    if isinstance(spec, Scenario):
        spec = spec.workspace
    shapes = tuple(o.shape() for o in spec.obstacles if isinstance(o, ShapeSpec))
    names = [o for o in spec.obstacles if isinstance(o, str)]
    labels_of: dict[str, set[str]] = {}
    for atom, regions in spec.labels.items():
        for r in regions:
            labels_of.setdefault(r, set()).add(atom)
    base: Workspace | None = None
    if spec.grid is not None:
        g = spec.grid
        cells = g.rows * g.cols
        in_grid = {f"R{k}" for k in range(1, cells + 1)}
        grid_labels = {a: [r for r in rs if r in in_grid] for a, rs in spec.labels.items()}
        base = grid_workspace(
            g.rows,
            g.cols,
            g.cell_m,
            labels=grid_labels,
            obstacle_cells=[n for n in names if n in in_grid],
            boxes=shapes if not spec.regions else (),
            x0_m=g.x0_m,
            y0_m=g.y0_m,
        )
        if not spec.regions:
            return base
        names = [n for n in names if n not in in_grid]
    extra = [
        Region(r.name, r.shape(), frozenset({r.name, *labels_of.get(r.name, ())}))
        for r in spec.regions
    ]
    return polygon_workspace(extra, obstacles=shapes, obstacle_regions=names, base=base)


# ---------------------------------------------------------------- validation


def _hint(name: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, known, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _semantic_problems(sc: Scenario) -> list[tuple[str, str]]:
    problems: list[tuple[str, str]] = []
    spec = sc.workspace
    grid_names = []
    if spec.grid is not None:
        grid_names = [f"R{k}" for k in range(1, spec.grid.rows * spec.grid.cols + 1)]
    all_names = grid_names + [r.name for r in spec.regions]
    known = set(all_names)
    seen_names: set[str] = set(grid_names)
    for i, r in enumerate(spec.regions):
        if r.name in seen_names:
            problems.append((f"workspace.regions[{i}].name", f"duplicate region name {r.name!r}"))
        seen_names.add(r.name)
    for atom, regions in spec.labels.items():
        for j, name in enumerate(regions):
            if name not in known:
                why = f"no region named {name!r}{_hint(name, all_names)}"
                problems.append((f"workspace.labels.{atom}[{j}]", why))
    for j, obs in enumerate(spec.obstacles):
        if isinstance(obs, str) and obs not in known:
            why = f"no region named {obs!r}{_hint(obs, all_names)}"
            problems.append((f"workspace.obstacles[{j}]", why))
    if problems:
        return problems  # the workspace cannot be built; later checks would only echo this
    try:
        ws = sc.workspace_model()
    except (KeyError, ValueError) as exc:
        return [("workspace", str(exc).strip("'\""))]
    problems += _robot_problems(sc, ws)
    problems += _people_problems(sc, ws)
    robots = {r.name for r in sc.robots}
    for i, h in enumerate(sc.human_inputs):
        if h.robot not in robots:
            why = f"no robot named {h.robot!r}{_hint(h.robot, sorted(robots))}"
            problems.append((f"human_inputs[{i}].robot", why))
    return problems


def _where(p: Point, ws: Workspace) -> str | None:
    """Why a point is not a free place to stand, or None if it is."""
    i = ws.region_index_at(p)
    b = ws.bounds
    if i is None:
        return (
            f"({p.x_m:g}, {p.y_m:g}) is outside the workspace "
            f"(x in [{b.xmin_m:g}, {b.xmax_m:g}), y in [{b.ymin_m:g}, {b.ymax_m:g}))"
        )
    if i in ws.blocked or any(o.contains(p) for o in ws.obstacles):
        return f"({p.x_m:g}, {p.y_m:g}) is inside an obstacle ({ws.regions[i].name})"
    return None


def _robot_problems(sc: Scenario, ws: Workspace) -> list[tuple[str, str]]:
    problems: list[tuple[str, str]] = []
    atoms = ws.atoms
    names: dict[str, int] = {}
    for i, r in enumerate(sc.robots):
        if r.name in names:
            why = f"duplicate robot name {r.name!r} (also robots[{names[r.name]}])"
            problems.append((f"robots[{i}].name", why))
        names.setdefault(r.name, i)
        p = Point(r.start.x_m, r.start.y_m)
        bad_start = _where(p, ws)
        if bad_start:
            problems.append((f"robots[{i}].start", bad_start))
        for j, other in enumerate(sc.robots[:i]):
            gap = math.hypot(p.x_m - other.start.x_m, p.y_m - other.start.y_m)
            if gap < r.footprint_radius_m + other.footprint_radius_m:
                why = f"overlaps the footprint of robots[{j}] ({other.name})"
                problems.append((f"robots[{i}].start", why))
        try:
            f = parse(r.task, atoms=atoms)
        except LtlSyntaxError as exc:
            why = f"column {exc.column}: {exc.reason} in {r.task!r}"
            problems.append((f"robots[{i}].task", why))
            continue
        for atom in sorted(f.atoms() - atoms):
            hint = _hint(atom, sorted(atoms))
            problems.append(
                (
                    f"robots[{i}].task",
                    f"atom {atom!r} is carried by no region{hint}; "
                    "declare it under workspace.labels or fix the name",
                )
            )
    return problems


def _people_problems(sc: Scenario, ws: Workspace) -> list[tuple[str, str]]:
    problems: list[tuple[str, str]] = []
    names: set[str] = set()
    b = ws.bounds
    for i, person in enumerate(sc.people):
        if person.name in names:
            problems.append((f"people[{i}].name", f"duplicate person name {person.name!r}"))
        names.add(person.name)
        m = person.motion
        points: list[tuple[str, tuple[float, float]]] = []
        if isinstance(m, ScriptedMotion):
            points = [(f"waypoints[{j}]", w) for j, w in enumerate(m.waypoints)]
        elif isinstance(m, GoalSeekingMotion | SocialForceMotion):
            points = [("start", m.start)] + [(f"goals[{j}]", g) for j, g in enumerate(m.goals)]
        else:
            points = [("start", m.start)]
        for key, (x, y) in points:
            if not (b.xmin_m <= x <= b.xmax_m and b.ymin_m <= y <= b.ymax_m):
                why = f"({x:g}, {y:g}) is outside the workspace"
                problems.append((f"people[{i}].motion.{key}", why))
            elif isinstance(m, SocialForceMotion) and (why_not := _clear(x, y, person, ws)):
                problems.append((f"people[{i}].motion.{key}", why_not))
    return problems


def _clear(x: float, y: float, person: PersonSpec, ws: Workspace) -> str | None:
    """Why a social walker's disc at (x, y) overlaps the boundary or an obstacle, or None:
    its steps are projected to stay clear, so it must start (and aim) clear."""
    b, r, p = ws.bounds, person.radius_m, Point(x, y)
    if not (b.xmin_m + r <= x <= b.xmax_m - r and b.ymin_m + r <= y <= b.ymax_m - r):
        return (f"({x:g}, {y:g}) is closer than radius_m {r:g} to the workspace boundary; "
                "move it inward")  # fmt: skip
    shapes = list(ws.obstacles) + [ws.regions[k].shape for k in sorted(ws.blocked)]
    if any(distance_point_shape(p, o) <= r for o in shapes):
        return (f"({x:g}, {y:g}) is within radius_m {r:g} of an obstacle or blocked region; "
                "move it into free space")  # fmt: skip
    return None


def scenario_from_dict(
    data: Mapping[str, Any],
    *,
    source: str = "<scenario>",
    budgets: Mapping[str, int] | None = None,
) -> Scenario:
    """Validate ``data`` (parsed YAML) into a :class:`Scenario`; ScenarioError on any problem.

    ``budgets`` (the CLI's ``--budget NAME=N``) override the file's ``budgets:`` entries;
    sizes beyond a budget raise BudgetExceededError before the workspace is built.
    """
    if not isinstance(data, Mapping):
        got = type(data).__name__
        raise ScenarioError(f"{source}: <top>: a scenario must be a mapping of keys, got {got}")
    try:
        sc = Scenario.model_validate(dict(data))
    except ValidationError as exc:
        raise_problems(pydantic_problems(exc), source)
        raise  # unreachable: raise_problems always raises
    if budgets:
        sc = sc.model_copy(update={"budgets": {**sc.budgets, **budgets}})
    try:
        check_sizes(sc)
    except BudgetExceededError as exc:
        raise BudgetExceededError(f"{source}: {exc}") from None
    problems = _semantic_problems(sc)
    if problems:
        raise_problems(problems, source)
    return sc


__all__ = [
    "GoalSeekingMotion",
    "GridSpec",
    "PersonSpec",
    "PoseSpec",
    "RandomWalkMotion",
    "RegionSpec",
    "RobotSpec",
    "Scenario",
    "ScriptedMotion",
    "ShapeSpec",
    "SocialForceMotion",
    "WorkspaceSpec",
    "build_workspace",
    "check_sizes",
    "scenario_from_dict",
]
