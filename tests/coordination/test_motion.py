"""Safety stop, wall stop and region-centre detour."""

from __future__ import annotations

from ltlfleet.control.tree.steering import end_pose
from ltlfleet.coordination.motion import entry_point, safety_stop, wall_stop
from ltlfleet.dynamics import Command
from ltlfleet.geometry import MovingDisc, Point, Pose, distance_point_shape
from ltlfleet.world.grid import grid_workspace


def _stop(pose: Pose, cmd: Command, bodies: list[MovingDisc]) -> Command:
    return safety_stop(pose, cmd, bodies, footprint_m=0.15, gap_m=0.1, horizon_s=1.0, dt_s=0.1)


def test_safety_stop_cancels_closing_in_and_allows_moving_away() -> None:
    ahead = [MovingDisc(0.6, 0.0, 0.15)]
    go = Command(0.35, 0.1)
    assert _stop(Pose(0, 0, 0), go, ahead) == Command(0.0, 0.1)
    assert _stop(Pose(0, 0, 3.14159), go, ahead) == go  # driving away
    assert _stop(Pose(0, 0, 0), go, [MovingDisc(3.0, 0.0, 0.15)]) == go  # far away
    assert _stop(Pose(0, 0, 0), Command(0.0, 0.3), ahead) == Command(0.0, 0.3)


def test_safety_stop_sees_bodies_crossing_mid_horizon() -> None:
    # a walker crossing our path: close in the middle of the horizon, far at both ends
    walker = [MovingDisc(0.2, -0.6, 0.2, vx_mps=0.0, vy_mps=1.2)]
    assert _stop(Pose(0, 0, 0), Command(0.35, 0.0), walker).v_mps == 0.0


def test_safety_stop_lets_a_robot_back_away_from_a_walker_coming_at_it() -> None:
    """Closing in is judged against standing still: moving away from a walker who comes
    at the robot faster than it can drive is not cancelled (the distance still falls,
    but more slowly than if it stopped); driving towards a standing body still is."""
    walker = [MovingDisc(0.7, 0.0, 0.25, vx_mps=-0.5)]
    away = Command(0.35, 0.0)
    assert _stop(Pose(0, 0, 3.14159), away, walker) == away
    assert _stop(Pose(0, 0, 0.0), away, walker).v_mps == 0.0  # towards the walker
    assert _stop(Pose(0, 0, 1.5708), away, walker) == away  # stepping aside


def test_entry_point_only_when_the_line_clips_an_obstacle() -> None:
    ws = grid_workspace(3, 3, 1.0, obstacle_cells=["R9"])  # R9: x in [2, 3), y in [2, 3)
    r5 = ws.index_of("R5")
    # from the top-right of R5 straight to R6's centre grazes R9's corner
    here, target = Point(1.82, 1.99), ws.regions[ws.index_of("R6")].centre
    assert entry_point(ws, here, r5, target, footprint_m=0.15, margin_m=0.03) == (
        ws.regions[r5].centre
    )
    # from R5's centre the line is clear
    centre = ws.regions[r5].centre
    assert entry_point(ws, centre, r5, target, footprint_m=0.15, margin_m=0.03) is None


def test_wall_stop_keeps_every_tick_off_walls_and_inside_the_bounds() -> None:
    ws = grid_workspace(3, 3, 1.0, obstacle_cells=["R8"])  # R8: x in [1, 2), y in [2, 3)
    r8 = ws.regions[ws.index_of("R8")].shape

    def stop(pose: Pose, cmd: Command) -> Command:
        return wall_stop(ws, pose, cmd, footprint_m=0.15, dt_s=0.1)

    up, turn = Command(0.35, 0.0), Command(0.0, 0.3)
    assert stop(Pose(1.5, 1.5, 1.5708), up) == up  # 0.5 m below the wall
    assert stop(Pose(1.5, 1.83, 1.5708), up) == Command(0.0, 0.0)  # would reach 0.135 m
    assert stop(Pose(1.5, 1.83, -1.5708), up) == up  # backing off the wall
    assert stop(Pose(1.5, 1.83, 1.5708), turn) == turn  # turning in place is allowed
    # property: from any pose clear of the wall, a command it lets through keeps the
    # footprint clear along the whole tick (the exact arc, densely sampled)
    passed = 0
    for y in (1.8, 1.82, 1.835, 1.845, 1.849):  # 0.151 to 0.2 m below the wall
        for k in range(-6, 6):
            pose = Pose(1.5, y, k * 3.14159 / 6)
            for v in (-0.35, -0.1, 0.1, 0.35):
                for w in (-0.35, 0.0, 0.35):
                    cmd = Command(v, w)
                    if stop(pose, cmd) != cmd:
                        continue
                    passed += 1
                    arc = (end_pose(pose, v, w, 0.1 * q / 50).point for q in range(51))
                    assert min(distance_point_shape(p, r8) for p in arc) >= 0.15 - 1e-9
    assert passed > 100  # the wall stop does not simply refuse everything
    # the centre may not leave the workspace
    assert stop(Pose(0.02, 0.5, 3.14159), up) == Command(0.0, 0.0)
