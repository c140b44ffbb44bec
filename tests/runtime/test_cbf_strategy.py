"""The ``cbf`` baseline in closed loop: the barrier condition holds at every step.

Seeded random scenarios (the eval generators place robots, people and obstacles at
random) run with every robot under ``cbf``, unshielded. A recording wrapper keeps what
each robot sensed and decided; the check recomputes every barrier -- written here
again, independently of ``control/cbf`` -- on the *simulated* states of consecutive
ticks and asserts

    h(x_{k+1}) >= h(x_k) - gamma max(h(x_k), 0) - arc_tol - e_k

(the condition (1 - gamma) h where h >= 0, "no deeper" inside the margin) whenever the
QP was feasible. ``arc_tol`` bounds the gap between the exact unicycle arc
and the Euler step the constraints are linearised on (0.5 dt^2 (v w + l w^2) at the
input bounds); ``e_k`` is how far the other body moved from where its sensed velocity
predicted (h is 1-Lipschitz in its centre): 0 for static obstacles and the bounds.
The same check on the unfiltered ``nominal`` strategy finds violations, so it can fail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pytest

from ltlfleet.eval.episode import episode_scenario
from ltlfleet.eval.spec import EpisodeSpec
from ltlfleet.geometry import Point, distance_point_shape
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.strategies import AgentContext, Decision, Observation, Strategy
from ltlfleet.world.scenario import scenario_from_dict

pytest.importorskip("osqp")

CASES = [("grid", 0), ("crowd", 0), ("corridor", 0), ("rooms", 1)]
DURATION_S = 20.0


@dataclass
class Recorder:
    """Wraps a strategy; keeps (time, observation, command, failed) for every tick."""

    inner: Strategy[Any]
    rows: list[tuple[float, Observation, bool]] = field(default_factory=list)

    @property
    def channels(self) -> tuple[str, ...]:
        return self.inner.channels

    def initial_memory(self) -> Any:
        return self.inner.initial_memory()

    def decide(self, ctx: AgentContext, obs: Observation, memory: Any) -> Decision[Any]:
        d = self.inner.decide(ctx, obs, memory)
        failed = any(e.kind == "solver_failure" for e in d.events) or d.memory == "lost"
        self.rows.append((obs.time_s, obs, failed))
        return d


def _run(family: str, index: int, strategy: str) -> tuple[Any, list[Recorder], Any]:
    spec = EpisodeSpec(family, index, 7, "cbf", duration_s=DURATION_S)
    _, data, _ = episode_scenario(spec)
    data["cbf"] = {"max_obstacles": 64, "max_bodies": 16}
    sc = scenario_from_dict(data)
    prep = prepare(sc, strategy=strategy)
    recs = [Recorder(s) for s in prep.strategies]
    result = run_scenario(sc, prepared=replace(prep, strategies=tuple(recs)))
    return sc, recs, result


def _static_shapes(sc: Any) -> list[Any]:
    ws = sc.workspace_model()
    return list(ws.obstacles) + [ws.regions[i].shape for i in sorted(ws.blocked)]


def _barrier_checks(family: str, index: int, strategy: str) -> tuple[int, int, float]:
    """(checks made near a barrier, violations, worst violation in m)."""
    sc, recs, result = _run(family, index, strategy)
    p, dt = sc.cbf, sc.dt_s
    model, trace = result.model, result.trace
    shapes = _static_shapes(sc)
    arena = sc.workspace_model().bounds
    names = {r.name: k for k, r in enumerate(model.robots)}
    people = {pm.name: k for k, pm in enumerate(model.people)}
    near = bad = 0
    worst = 0.0
    for i, rec in enumerate(recs):
        rm = model.robots[i]
        arc_tol = 0.5 * dt * dt * (rm.bounds.v_max_mps * rm.bounds.w_max_radps
                                   + p.lookahead_m * rm.bounds.w_max_radps ** 2) + 1e-5
        for (t0, o0, failed), (t1, o1, _) in zip(rec.rows, rec.rows[1:], strict=False):
            k = round(t0 / dt)
            if failed or round(t1 / dt) != k + 1:
                continue
            q0 = _q(o0.pose, p.lookahead_m)
            q1 = _q(o1.pose, p.lookahead_m)
            pairs: list[tuple[float, float, float]] = []  # (h0, h1, prediction error)
            for d in (*o0.robots, *o0.people):
                if d.kind == "robot":
                    c1 = trace.robots[k + 1, names[d.name], 0:2]
                    margin = p.robot_margin_m
                else:
                    c1 = trace.people[k + 1, people[d.name], 0:2]
                    margin = p.person_margin_m
                c0 = np.array([d.position.x_m, d.position.y_m])
                radius = rm.footprint_radius_m + d.radius_m + margin + p.lookahead_m
                err = float(np.hypot(*(c1 - c0 - dt * np.array([d.vx_mps, d.vy_mps]))))
                pairs.append((_dist(q0, c0) - radius, _dist(q1, c1) - radius, err))
            floor = rm.footprint_radius_m + p.obstacle_margin_m + p.lookahead_m
            for s in shapes:
                d0 = distance_point_shape(Point(*q0), s)
                if d0 <= p.obstacle_range_m:
                    pairs.append((d0 - floor, distance_point_shape(Point(*q1), s) - floor, 0.0))
            edge = p.boundary_margin_m + p.lookahead_m
            for a, b in _sides(arena, q0, q1):
                pairs.append((a - edge, b - edge, 0.0))
            for h0, h1, err in pairs:
                if h0 > 0.3:
                    continue  # far from the set: nothing to learn here
                near += 1
                miss = h0 - p.gamma * max(h0, 0.0) - arc_tol - err - h1
                if miss > 0.0:
                    bad += 1
                    worst = max(worst, miss)
    return near, bad, worst


def _q(pose: Any, l_m: float) -> tuple[float, float]:
    return (pose.x_m + l_m * math.cos(pose.theta_rad), pose.y_m + l_m * math.sin(pose.theta_rad))


def _dist(q: tuple[float, float], c: Any) -> float:
    return math.hypot(q[0] - float(c[0]), q[1] - float(c[1]))


def _sides(b: Any, q0: tuple[float, float], q1: tuple[float, float]) -> list[tuple[float, float]]:
    return [
        (q0[0] - b.xmin_m, q1[0] - b.xmin_m), (b.xmax_m - q0[0], b.xmax_m - q1[0]),
        (q0[1] - b.ymin_m, q1[1] - b.ymin_m), (b.ymax_m - q0[1], b.ymax_m - q1[1]),
    ]  # fmt: skip


def test_the_barrier_condition_holds_at_every_step_of_closed_loop_runs() -> None:
    total = 0
    for family, index in CASES:
        near, bad, worst = _barrier_checks(family, index, "cbf")
        assert bad == 0, f"{family}-{index}: {bad} violations, worst {worst:.4f} m"
        total += near
    assert total > 500  # the runs do come close to robots, people and obstacles


def test_without_the_filter_the_same_check_fails() -> None:
    bad = sum(_barrier_checks(family, index, "nominal")[1] for family, index in CASES[:2])
    assert bad > 0


def _head_on(pass_turn_radps: float) -> Any:
    from importlib.resources import files

    import yaml

    data = yaml.safe_load(files("ltlfleet.data").joinpath("exp1_local_comm.yaml").read_text())
    data.update(strategy="cbf", shield=False, cbf={"pass_turn_radps": pass_turn_radps})
    return run_scenario(scenario_from_dict(data), duration_s=30.0)


def test_keep_right_lets_robots_that_meet_head_on_pass() -> None:
    # the paper's first experiment: two robots swap sides along one row
    frozen, passing = _head_on(0.0), _head_on(0.35)
    for result in (frozen, passing):
        assert result.collisions == 0
    x = passing.trace.robots[:, :, 0]
    assert (x[-1, 0] < x[-1, 1]) and (x[0, 0] > x[0, 1])  # they got past each other
    x = frozen.trace.robots[:, :, 0]
    assert x[-1, 0] > x[-1, 1]  # without it they stop face to face
