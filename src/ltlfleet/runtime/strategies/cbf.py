"""The ``cbf`` baseline: the nominal command through a discrete-time CBF safety filter.

Plan following is the ``nominal`` strategy's, unchanged (same waypoints, same replan
after a deviation, the same stop once the task is lost: :func:`task_lost`). Its
command ``u_nom`` then goes through the QP of :mod:`ltlfleet.control.cbf`:

    minimise ||u - u_nom||_W^2  subject to  h_j(x_{k+1}) >= (1 - gamma) h_j(x_k)

(no deeper, h_j(x_{k+1}) >= h_j(x_k), where h_j < 0 already) for every sensed robot
and person (predicted at its sensed velocity), the static
obstacles near the robot, the four sides of the workspace bounds, and the input bounds
(|v| <= v_max, or v >= 0 without ``reverse``; the speeds the acceleration bound allows
this tick; |w| <= w_max). docs/baselines.md has the formulation and its limits.

Keep right: while a sensed body ahead is within ``pass_gap_m`` of its barrier, the
QP's target is (v_max, w_nom - ``pass_turn_radps``) instead of u_nom, so two robots
that meet head-on veer to their own right and pass instead of braking face to face
(:func:`_body_ahead`); only the objective changes, never a constraint.

When the QP is infeasible or OSQP fails, the robot brakes (speed toward 0 at
``a_max_mps2``, w = 0; at once without a bound) and the strategy records a
``solver_failure`` event -- one per failed solve, so ``event_counts["solver_failure"]``
in the report counts them. It never raises.

The filter reacts to bodies and obstacles only: trap regions are the plan's business
(the nominal route avoids them; a filtered command that pushes the robot off its route
leads to a replan, as under ``nominal``). The OSQP problem is set up once per robot in
:func:`make` and warm-started every tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ltlfleet.control.cbf.barriers import CbfMap, barriers, cbf_map, lookahead_point, n_rows
from ltlfleet.control.cbf.qp import CbfQp, build_qp
from ltlfleet.dynamics import Command, limit_acceleration, speed_window
from ltlfleet.geometry import MovingDisc
from ltlfleet.runtime.strategies import AgentContext, Decision, Event, Observation, SensedDisc
from ltlfleet.runtime.strategies.nominal import LOST, NominalMemory, NominalStrategy

__all__ = ["CbfStrategy", "filter_command", "make"]


def _discs(sensed: tuple[SensedDisc, ...]) -> tuple[MovingDisc, ...]:
    return tuple(d.disc for d in sensed)


def filter_command(
    m: CbfMap, qp: CbfQp, obs: Observation, u_nom: Command
) -> tuple[Command, Event | None]:
    """The CBF-filtered command, or the braking step and a ``solver_failure`` event."""
    bounds, dt = m.bounds, m.dt_s
    lo, hi = speed_window(obs.last_command.v_mps, bounds, dt)
    if not m.params.reverse:
        lo, hi = max(lo, 0.0), max(hi, 0.0)
    rows = barriers(m, obs.pose, _discs(obs.robots), _discs(obs.people))
    target = u_nom
    if m.params.pass_turn_radps > 0.0 and _body_ahead(m, obs):
        target = Command(bounds.v_max_mps, u_nom.w_radps - m.params.pass_turn_radps)
    res = qp.solve(rows, target, (lo, hi), bounds.w_max_radps)
    if res.command is not None:
        return res.command, None
    brake = limit_acceleration(obs.last_command, Command(), bounds, dt)
    worst = min(range(len(rows.labels)), key=lambda k: rows.h[k])
    detail = (
        f"cbf QP {res.status} after {res.iterations} iterations "
        f"(least h {rows.h[worst]:.3f} m, {rows.labels[worst] or 'none'}): braking"
    )
    return brake, Event("solver_failure", detail)


def _body_ahead(m: CbfMap, obs: Observation) -> bool:
    """Whether a sensed body in front of the robot is within ``pass_gap_m`` of its barrier."""
    p, pose = m.params, obs.pose
    qx, qy = lookahead_point(pose, p.lookahead_m)
    ex, ey = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    for d in (*obs.robots, *obs.people):
        dx, dy = d.position.x_m - pose.x_m, d.position.y_m - pose.y_m
        margin = p.robot_margin_m if d.kind == "robot" else p.person_margin_m
        reach = m.radius_m + d.radius_m + margin + p.lookahead_m + p.pass_gap_m
        if dx * ex + dy * ey > 0.0 and math.hypot(d.position.x_m - qx, d.position.y_m - qy) < reach:
            return True
    return False


@dataclass(frozen=True, slots=True, eq=False)
class CbfStrategy:
    """Nominal plan following, CBF-filtered; the memory is the nominal one."""

    cbf: CbfMap
    qp: CbfQp
    nominal: NominalStrategy = field(default_factory=NominalStrategy)
    channels: tuple[str, ...] = ()

    def initial_memory(self) -> NominalMemory:
        return self.nominal.initial_memory()

    def decide(
        self, ctx: AgentContext, obs: Observation, memory: NominalMemory
    ) -> Decision[NominalMemory]:
        inner = self.nominal.decide(ctx, obs, memory)
        if inner.memory == LOST:  # stopped for good: nothing to filter
            return inner
        cmd, failure = filter_command(self.cbf, self.qp, obs, inner.command)
        events = inner.events if failure is None else (*inner.events, failure)
        return Decision(cmd, inner.memory, inner.plan, events)


def make(ctx: AgentContext) -> CbfStrategy:
    """Factory registered as ``cbf``: the robot's barrier map and its OSQP problem."""
    m = cbf_map(ctx.workspace, ctx.bounds, ctx.footprint_radius_m, ctx.dt_s, ctx.cbf)
    return CbfStrategy(m, build_qp(n_rows(ctx.cbf), ctx.cbf))
