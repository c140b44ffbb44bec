"""ORCA robots in closed loop without the runtime: the ORCA core, the unicycle conversion
and the simulator's unicycle step, for the circle-swap and head-on sanity checks
(tests/control/test_orca.py) and benchmarks/orca_circle.py.

Each robot senses the others within ``sensing_m`` (centre to centre, their executed
velocities), as the simulator's sensing does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ltlfleet.control.orca import OrcaBody, OrcaSolver, Vec, orca_step, perturbation
from ltlfleet.dynamics import Command, UnicycleParams, step_unicycle
from ltlfleet.geometry import Point, Pose
from ltlfleet.world.config import NominalParams, OrcaParams


@dataclass(frozen=True, slots=True)
class LoopResult:
    """When every robot was within ``arrive_m`` of its goal (None: not within the time),
    the smallest centre distance between two robots at any tick, the poses per tick."""

    arrived_s: float | None
    min_gap_m: float
    poses: tuple[tuple[Pose, ...], ...]


def _sensed(poses: list[Pose], cmds: list[Command], i: int, r: float, sensing_m: float
            ) -> tuple[OrcaBody, ...]:  # fmt: skip
    p = poses[i]
    return tuple(
        OrcaBody((q.x_m, q.y_m), (c.v_mps * math.cos(q.theta_rad),
                                  c.v_mps * math.sin(q.theta_rad)), r)
        for j, (q, c) in enumerate(zip(poses, cmds, strict=True))
        if j != i and math.hypot(q.x_m - p.x_m, q.y_m - p.y_m) <= sensing_m
    )  # fmt: skip


def closed_loop(
    starts: list[Pose], goals: list[Point], *, seed: int, params: OrcaParams,
    radius_m: float = 0.15, sensing_m: float = 0.8, duration_s: float = 90.0,
    dt_s: float = 0.1, bounds: UnicycleParams | None = None, arrive_m: float = 0.2,
) -> LoopResult:  # fmt: skip
    """Drive every robot to its goal with ORCA until all arrive or time runs out."""
    b = bounds or UnicycleParams()
    solver, nominal, n = OrcaSolver((), params, dt_s), NominalParams(), len(starts)
    poses, cmds = list(starts), [Command()] * n
    virtual: list[Vec] = [(0.0, 0.0)] * n
    gap, trace = math.inf, []
    for tick in range(round(duration_s / dt_s)):
        out = [
            orca_step(solver, p, goals[i], virtual_velocity=virtual[i],
                      last_v_mps=cmds[i].v_mps, others=_sensed(poses, cmds, i, radius_m, sensing_m),
                      radius_m=radius_m, bounds=b, nominal=nominal, dt_s=dt_s,
                      noise=perturbation(seed, i, tick, params.perturbation_mps))
            for i, p in enumerate(poses)
        ]  # fmt: skip
        cmds, virtual = [c for c, _ in out], [u for _, u in out]
        poses = [step_unicycle(p, c, dt_s=dt_s, params=b) for p, c in zip(poses, cmds, strict=True)]
        trace.append(tuple(poses))
        xy = np.array([(p.x_m, p.y_m) for p in poses])
        d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
        gap = min(gap, float(d[np.triu_indices(n, 1)].min()))
        if all(p.point.distance_to(g) <= arrive_m for p, g in zip(poses, goals, strict=True)):
            return LoopResult((tick + 1) * dt_s, gap, tuple(trace))
    return LoopResult(None, gap, tuple(trace))


def circle_swap(n: int, seed: int, params: OrcaParams, *, circle_m: float = 2.0,
                **kwargs: object) -> LoopResult:  # fmt: skip
    """``n`` robots evenly on a circle (random rotation, headings within 0.5 rad of the
    centre) drive to their antipodes."""
    rng = np.random.default_rng([seed, n])
    off = rng.uniform(0.0, 2.0 * math.pi)
    angles = [off + 2.0 * math.pi * k / n for k in range(n)]
    starts = [Pose(circle_m * math.cos(a), circle_m * math.sin(a),
                   math.atan2(-math.sin(a), -math.cos(a)) + rng.uniform(-0.5, 0.5))
              for a in angles]  # fmt: skip
    goals = [Point(-s.x_m, -s.y_m) for s in starts]
    return closed_loop(starts, goals, seed=seed, params=params, **kwargs)  # type: ignore[arg-type]
