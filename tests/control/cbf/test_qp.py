"""The CBF rows and their QP: the filter changes nothing when no barrier binds, keeps
every row when one does, and says so when none can be kept."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ltlfleet.control.cbf import barriers, cbf_map, lookahead_point, n_rows
from ltlfleet.control.cbf.qp import build_qp  # imports osqp only when a QP is built
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Box, MovingDisc, Pose
from ltlfleet.world.config import CbfParams
from ltlfleet.world.scenario import scenario_from_dict

pytest.importorskip("osqp")

BOUNDS = UnicycleParams(0.35, 1.5)
DT = 0.1


def _map(params: CbfParams | None = None, obstacle: bool = True) -> object:
    data = {
        "workspace": {"grid": {"rows": 4, "cols": 4, "cell_m": 1.0},
                      "obstacles": ["R6"] if obstacle else []},
        "robots": [{"name": "r", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "F R16"}],
    }  # fmt: skip
    ws = scenario_from_dict(data).workspace_model()
    return cbf_map(ws, BOUNDS, 0.15, DT, params or CbfParams())


def _random_case(rng: np.random.Generator, far: bool) -> tuple[Pose, tuple[MovingDisc, ...]]:
    pose = Pose(float(rng.uniform(0.5, 1.0)), float(rng.uniform(0.3, 0.9)),
                float(rng.uniform(-math.pi, math.pi)))  # fmt: skip
    gap = rng.uniform(2.0, 3.0) if far else rng.uniform(0.65, 0.9)
    ang = rng.uniform(-math.pi, math.pi)
    q = lookahead_point(pose, 0.1)
    person = MovingDisc(q[0] + gap * math.cos(ang), q[1] + gap * math.sin(ang), 0.25,
                        float(-0.2 * math.cos(ang)), float(-0.2 * math.sin(ang)))  # fmt: skip
    return pose, (person,)


def test_the_solution_is_the_nominal_command_when_no_barrier_binds() -> None:
    m = _map(obstacle=False)
    qp = build_qp(n_rows(m.params), m.params)
    rng = np.random.default_rng(3)
    for _ in range(50):
        pose, people = _random_case(rng, far=True)
        u_nom = Command(float(rng.uniform(0, 0.35)), float(rng.uniform(-1.5, 1.5)))
        rows = barriers(m, pose, (), people)
        assert (rows.a @ (u_nom.v_mps, u_nom.w_radps) > rows.b).all()  # no row binds
        out = qp.solve(rows, u_nom, (-0.35, 0.35), 1.5).command
        assert out is not None
        assert out.v_mps == pytest.approx(u_nom.v_mps, abs=1e-5)
        assert out.w_radps == pytest.approx(u_nom.w_radps, abs=1e-5)


def test_a_binding_barrier_is_kept_exactly_and_the_next_state_satisfies_it() -> None:
    m = _map(obstacle=False)
    qp = build_qp(n_rows(m.params), m.params)
    rng = np.random.default_rng(4)
    changed = 0
    for _ in range(60):
        pose, people = _random_case(rng, far=False)
        heading = math.atan2(people[0].y_m - pose.y_m, people[0].x_m - pose.x_m)
        u_nom = Command(0.35, 0.0)
        pose = Pose(pose.x_m, pose.y_m, heading)  # drive straight at the person
        rows = barriers(m, pose, (), people)
        out = qp.solve(rows, u_nom, (-0.35, 0.35), 1.5).command
        if out is None:
            continue
        changed += out != u_nom
        assert (rows.a @ (out.v_mps, out.w_radps) >= rows.b - 1e-6).all()
        p1 = step_unicycle(pose, out, dt_s=DT, params=BOUNDS)
        q0, q1 = lookahead_point(pose, 0.1), lookahead_point(p1, 0.1)
        c0 = (people[0].x_m, people[0].y_m)
        c1 = (c0[0] + DT * people[0].vx_mps, c0[1] + DT * people[0].vy_mps)
        r = 0.15 + 0.25 + 0.1 + 0.1
        h0, h1 = math.dist(q0, c0) - r, math.dist(q1, c1) - r
        arc = 0.5 * DT * DT * (0.35 * 1.5 + 0.1 * 2.25)
        assert h1 >= h0 - m.params.gamma * max(h0, 0.0) - arc
    assert changed > 40  # the filter did act


def test_obstacles_and_bounds_get_rows_and_infeasible_problems_are_reported() -> None:
    m = _map()
    rows = barriers(m, Pose(0.5, 1.5, 0.0))  # next to the blocked cell R6 = [1, 2] x [1, 2]
    assert "obstacle" in rows.labels and rows.labels.count("boundary") == 4
    k = rows.labels.index("obstacle")
    assert rows.h[k] == pytest.approx(0.5 - 0.1 - 0.15 - 0.02 - 0.1)
    assert m.boxes.tolist() == [[1.0, 1.0, 2.0, 2.0]]
    assert isinstance(m.arena, Box)
    # a person running into a robot that may not move: no command keeps the barrier
    qp = build_qp(n_rows(m.params), m.params)
    person = MovingDisc(0.5 + 0.1 + 0.55, 0.5, 0.25, -1.0, 0.0)
    res = qp.solve(barriers(m, Pose(0.5, 0.5, 0.0), (), (person,)), Command(0.3), (0.0, 0.0), 0.0)
    assert res.command is None and "infeasible" in res.status


def test_without_osqp_the_message_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    from ltlfleet.errors import ScenarioError

    monkeypatch.setitem(__import__("sys").modules, "osqp", None)  # import osqp now fails
    with pytest.raises(ScenarioError, match=r"pip install 'ltlfleet\[baselines\]'"):
        build_qp(4, CbfParams())
