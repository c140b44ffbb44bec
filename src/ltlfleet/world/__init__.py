"""Regions, workspaces, transition systems and the typed scenario (layer 2)."""

from ltlfleet.world.grid import cell_name, grid_workspace
from ltlfleet.world.polygons import polygon_workspace, shared_edge_length
from ltlfleet.world.regions import GridLayout, Region, Workspace, overlapped_regions
from ltlfleet.world.scenario import (
    GoalSeekingMotion,
    PersonSpec,
    RandomWalkMotion,
    RobotSpec,
    Scenario,
    ScriptedMotion,
    SocialForceMotion,
    WorkspaceSpec,
    build_workspace,
    scenario_from_dict,
)
from ltlfleet.world.transition_system import TransitionSystem, transition_system

__all__ = [
    "GoalSeekingMotion",
    "GridLayout",
    "PersonSpec",
    "RandomWalkMotion",
    "Region",
    "RobotSpec",
    "Scenario",
    "ScriptedMotion",
    "SocialForceMotion",
    "TransitionSystem",
    "Workspace",
    "WorkspaceSpec",
    "build_workspace",
    "cell_name",
    "grid_workspace",
    "overlapped_regions",
    "polygon_workspace",
    "scenario_from_dict",
    "shared_edge_length",
    "transition_system",
]
