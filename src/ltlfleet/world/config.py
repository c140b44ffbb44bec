"""Typed parameters of the controllers and runtime, as they appear in a scenario file.

One model per concern, units in the names, defaults documented (the paper's values
where it gives them). The top-level :class:`~ltlfleet.world.scenario.Scenario` holds
one of each. Each model is owned by the package that consumes it:
``NominalParams`` -> control.nominal, ``MpcParams`` -> control.mpc,
``LocalCommParams`` -> control.sampling_tree / coordination, ``MicParams`` and
``HumanInputSpec`` -> control.mic / humans, ``ShieldParams`` -> control.shield,
``CbfParams`` -> control.cbf, ``OrcaParams`` -> control.orca (the baselines),
``RuntimeParams`` -> runtime.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ltlfleet.world._strict import StrictModel

Strategy = Literal["nominal", "local-comm", "comm-free", "orca", "cbf"]

BASELINES: frozenset[str] = frozenset({"orca", "cbf"})
"""Baseline strategies (docs/baselines.md): they run without the safety shield unless a
scenario's ``shield`` (or an eval ``+shield`` variant) turns it on, so that the method
itself is measured. The one place this rule is keyed (eval.spec re-exports it)."""


_Frozen = StrictModel  # frozen, extra keys refused, numbers finite and in range


class NominalParams(_Frozen):
    """Region-to-region tracking controller."""

    arrive_radius_m: float = Field(0.15, gt=0, description="waypoint reached within this")
    heading_gain: float = Field(1.5, gt=0, description="turn-rate gain on heading error, 1/s")
    turn_in_place_rad: float = Field(
        0.35, gt=0, lt=1.5, description="heading errors above this turn on the spot (v = 0)"
    )
    slow_radius_m: float = Field(
        0.3, gt=0, description="speed ramps down linearly inside this distance of the waypoint"
    )
    pass_radius_m: float = Field(
        0.3, gt=0, description="a region's centre counts as passed within this distance"
    )


class MpcParams(_Frozen):
    """The communication-free MPC of eq. (3); docs/mpc.md explains every term."""

    horizon_s: float = Field(3.0, gt=0, description="T")
    steps: int = Field(15, ge=2, le=100, description="N; the step is horizon_s / steps")
    q_position: float = Field(1.0, ge=0, description="Q on the position error, 1/(m^2 s)")
    r_v: float = Field(0.1, ge=0, description="R on v")
    r_w: float = Field(0.05, ge=0, description="R on w")
    q_terminal: float = Field(10.0, ge=0, description="Q_N on the terminal position error")
    w_obstacle: float = Field(1.5, ge=0, description="w_O, weight of 1/dist to obstacles")
    w_trap: float = Field(0.3, ge=0, description="w_G, weight of 1/dist to trap regions")
    dist_floor_m: float = Field(0.05, gt=0, description="smoothed distances stay above this")
    influence_m: float = Field(
        0.75, ge=0, description="1/dist penalties vanish beyond this distance (0: never)"
    )
    robot_influence_m: float = Field(
        0.75, ge=0, description="the same for sensed robots (they run the same shield)"
    )
    crossing_influence_m: float = Field(
        0.25, ge=0,
        description="comm-free: the same for a robot waiting, leaving or clear of the way",
    )
    smoothing_m: float = Field(0.05, gt=0, description="log-sum-exp length for polygon corners")
    clearance_m: float = Field(0.05, ge=0, description="extra margin added to obstacle radii")
    trap_margin_m: float = Field(0.05, ge=0, description="trap regions inflated by this")
    terminal_margin_m: float = Field(0.1, ge=0, description="xi(T) this deep inside X_des")
    reach_fraction: float = Field(
        0.8, gt=0, le=1, description="X_des reachable if dist <= this * v_max * T"
    )
    workspace_margin_m: float = Field(
        0.05, ge=0, description="the predicted centre stays this far inside the arena (hard)"
    )
    hard_clearance: bool = False
    hold_s: float = Field(
        1.5, ge=0, description="comm-free: keep the MPC on this long after a disc is lost"
    )
    pass_hold_s: float = Field(
        6.0, ge=0, description="comm-free: a lost disc that was in the way is kept this long "
        "at its last position, so a pass under way is finished (docs/mpc.md, passing)"
    )
    pass_gap_m: float = Field(
        0.3, ge=0, description="comm-free: passing offset beyond the two radii and clearance"
    )
    solver: Literal["fatrop", "ipopt"] = "fatrop"
    fallback_ipopt: bool = Field(True, description="retry with IPOPT when fatrop fails")
    max_iter: int = Field(100, ge=1, le=10_000, description="iteration cap per solve")
    mu_init: float = Field(
        0.1, gt=0, description="fatrop's initial barrier parameter"
    )
    max_planes: int = Field(4, ge=3, le=64, description="half-plane slots per polygon")
    restarts: bool = Field(True, description="re-solve from stop/back-off/swerve guesses "
                           "when the prediction overlaps an obstacle or trap")
    jit: bool = Field(False, description="compile the NLP callbacks with a C compiler")


class LocalCommParams(_Frozen):
    """Algorithm 1 (local sampling tree) and the broadcast of local trajectories.

    docs/coordination.md explains each parameter; the paper gives R_i (per robot),
    not eta, N_max, tau_s or R_safe, so those defaults are ours.
    """

    eta_m: float = Field(default=0.3, gt=0, description="sampling area is B(p, R + eta)")
    max_samples: int = Field(default=1000, ge=1, description="N_max")
    tau_s: float = Field(default=1.0, gt=0, description="steering time of one tree edge")
    safe_radius_m: float = Field(default=0.3, ge=0, description="R_safe used by safeMotion")
    heading_weight_m_per_rad: float = Field(
        default=0.1, ge=0, description="steering weight on the heading error (0: position only)"
    )
    allow_reverse: bool = Field(default=True, description="steering may use v < 0 (|v| <= v_max)")
    edge_resolution_m: float = Field(
        default=0.02, ge=1e-3, description="arc sub-step for locating region crossings on an edge"
    )
    trajectory_step_m: float = Field(
        default=0.05, ge=1e-3, description="spacing of the broadcast local-trajectory points"
    )
    hold_retry_s: float = Field(default=0.5, gt=0, description="after a failed tree, hold, retry")
    stop_distance_m: float = Field(
        default=0.1, ge=0, description="extra gap kept to a robot ahead (footprints excluded)"
    )
    block_timeout_s: float = Field(
        default=4.0, gt=0, description="held this long by the safety stop: defer to the blockers"
    )
    defer_s: float = Field(default=15.0, gt=0, description="how long a deference lasts")

class MicParams(_Frozen):
    """The mixed-initiative controller of section V (control.mic; docs/mic.md).

    The defaults fit the paper's Rosies (0.35 m/s, 10 Hz, sensing radius 0.8 m, 1 m cells):
    the band [d_s, d_s + eps] = [0.15, 0.35] m lies inside what a robot can sense of a
    neighbour (0.8 m between centres minus two footprints) and inside half a cell, so the
    nominal route (through cell centres) never enters it, and d_s exceeds what robot and a
    walking person close in one tick.
    """

    safety_distance_m: float = Field(default=0.15, gt=0, description="d_s; kappa = 0 below")
    buffer_m: float = Field(default=0.2, gt=0, description="eps; kappa = 1 beyond d_s + eps")
    g_mix: float = Field(default=0.5, ge=0, le=1, description="G_mix, obstacles vs traps")
    takeover_timeout_s: float = Field(default=0.5, gt=0, description="idle input hands back")
    input_deadzone: float = Field(
        default=0.05, ge=0, lt=1, description="|v|/v_max and |w|/w_max below this: no input"
    )
    veto_kappa: float = Field(default=0.5, ge=0, le=1, description="veto event if kappa < this")
    guard: bool = Field(default=True, description="one-step safety guard on top of the blend")
    mode: Literal["additive", "convex"] = Field(
        default="additive", description="u_r + kappa u_h (paper) or (1-kappa) u_r + kappa u_h"
    )


class ShieldParams(_Frozen):
    """The safety shield, the last step before a command is applied (docs/shield.md).

    ``others_speed_max_mps`` is the guarantee's assumption on every other robot and
    person (their speed never exceeds it); the other numbers shape the evasion, not the
    guarantee.
    """

    enabled: bool = Field(True, description="off: commands pass unfiltered (baseline)")
    others_speed_max_mps: float = Field(
        0.8, gt=0, description="assumed bound on the speed of every other robot and person"
    )
    obstacle_margin_m: float = Field(
        0.02, ge=0, description="kept between the footprint and static obstacles"
    )
    evade: bool = Field(True, description="move out of the way of bodies closing in")
    evade_robots: bool = Field(
        False, description="a robot its strategy holds still also evades robots closing in "
        "(people are evaded always; robots are kept off either way)"
    )
    evade_horizon_s: float = Field(2.0, gt=0, description="look-ahead of the evasion")
    evade_step_s: float = Field(0.2, gt=0, description="time step of the evasion look-ahead")
    evade_margin_m: float = Field(
        0.15, ge=0, description="gap an evasion aims for; it starts when a contact is "
        "predicted and ends when the strategy's command keeps this gap"
    )
    min_threat_speed_mps: float = Field(
        0.05, ge=0, description="bodies slower than this are not evaded (only kept off)"
    )


class CbfParams(_Frozen):
    """The cbf baseline: the nominal command through a discrete-time CBF safety filter.

    docs/baselines.md (section cbf) gives the formulation. Every barrier is a distance
    minus a radius; the QP keeps h(x_{k+1}) >= (1 - gamma) h(x_k) for each of them (no deeper,
    h(x_{k+1}) >= h(x_k), where h < 0).
    """

    gamma: float = Field(
        0.2, gt=0, le=1, description="decay per tick where h >= 0: h(x_{k+1}) >= (1 - gamma) h(x_k)"
    )
    lookahead_m: float = Field(
        0.1, gt=0, description="the constrained point lies this far ahead of the axle"
    )
    robot_margin_m: float = Field(0.05, ge=0, description="gap kept to other robots' footprints")
    person_margin_m: float = Field(0.1, ge=0, description="gap kept to people's footprints")
    obstacle_margin_m: float = Field(
        0.02, ge=0, description="gap kept between the footprint and static obstacles"
    )
    boundary_margin_m: float = Field(
        0.02, ge=0, description="the centre stays this far inside the workspace bounds"
    )
    weight_v: float = Field(1.0, gt=0, description="W on (v - v_nom)^2, 1/(m/s)^2")
    weight_w: float = Field(0.05, gt=0, description="W on (w - w_nom)^2, 1/(rad/s)^2")
    robots: bool = Field(True, description="a barrier per sensed robot")
    people: bool = Field(True, description="a barrier per sensed person")
    obstacles: bool = Field(True, description="a barrier per static obstacle near the robot")
    boundary: bool = Field(True, description="a barrier per side of the workspace bounds")
    obstacle_range_m: float = Field(
        1.0, gt=0, description="static obstacles within this of the look-ahead point get one"
    )
    max_bodies: int = Field(8, ge=1, le=64, description="barrier slots for the nearest bodies")
    max_obstacles: int = Field(
        8, ge=1, le=64, description="barrier slots for the nearest static obstacles"
    )
    reverse: bool = Field(True, description="the filter may drive backwards (v >= -v_max)")
    pass_turn_radps: float = Field(
        0.35, ge=0, description="with a body ahead within pass_gap_m of its barrier, the QP "
        "aims at w_nom minus this (keep right: breaks head-on deadlocks; 0: off)"
    )
    pass_gap_m: float = Field(0.15, ge=0, description="barrier value below which keep-right acts")
    max_iter: int = Field(4000, ge=10, le=100_000, description="OSQP iteration cap per solve")
    eps: float = Field(1e-7, gt=0, lt=1e-2, description="OSQP absolute and relative tolerance")


class OrcaParams(_Frozen):
    """The ``orca`` baseline: ORCA velocities (pyrvo) turned into unicycle inputs.

    docs/baselines.md explains every parameter and the unicycle conversion.
    """

    time_horizon_s: float = Field(
        2.0, gt=0, description="tau: velocities are collision-free this long w.r.t. other bodies"
    )
    time_horizon_obstacles_s: float = Field(
        1.0, gt=0, description="tau_obst: the same against static obstacles and the boundary"
    )
    neighbour_distance_m: float = Field(
        2.0, gt=0, description="bodies farther than this (centre to centre) are ignored; "
        "only sensed bodies are ever considered"
    )
    max_neighbours: int = Field(10, ge=1, le=100, description="nearest bodies taken into account")
    radius_margin_m: float = Field(
        0.05, ge=0, description="added to the robot's footprint radius inside ORCA"
    )
    people_margin_m: float = Field(
        0.05, ge=0, description="added to a person's radius (people do not reciprocate)"
    )
    perturbation_mps: float = Field(
        0.01, ge=0, description="size of the seeded random perturbation of the preferred "
        "velocity (breaks symmetric head-on cases; 0: none)"
    )
    deadlock_speed_mps: float = Field(
        0.01, ge=0, description="an ORCA velocity slower than this while the preferred one "
        "is not is a deadlock: solved again with the preferred velocity turned right (0: off)"
    )
    heading_gain: float = Field(
        1.5, gt=0, description="turn-rate gain toward the ORCA velocity's direction, 1/s"
    )
    boundary: bool = Field(True, description="the workspace boundary is an ORCA obstacle")
    clip_to_lines: bool = Field(
        True, description="forward speed clipped so that the executed velocity keeps the "
        "ORCA half-planes where some speed along the heading does"
    )
    route_guard: bool = Field(
        True, description="the nominal route guard: no forward speed into a region the "
        "route does not allow next (off: ORCA may push the robot off its route)"
    )


class HumanTimelineRow(_Frozen):
    """One row of a scripted human input: from time_s on, until the next row for the robot.

    With ``target`` set the row is an adversarial segment (drive at full speed toward the
    nearest person/obstacle/trap region/robot) and v, w are ignored.
    """

    time_s: float = Field(ge=0)
    robot: str
    v_mps: float = 0.0
    w_radps: float = 0.0
    takeover: bool = True
    target: Literal["person", "obstacle", "trap", "robot"] | None = None


class HumanInputSpec(_Frozen):
    """Who drives which robot, and how: scripted timeline, adversarial profile or joystick.

    ``scripted``: rows inline in ``entries`` or in the CSV/YAML file ``timeline`` (a path
    relative to the scenario file, resolved by ltlfleet.io.human_timeline). ``adversarial``:
    drives toward the nearest ``target`` from start_s to end_s. ``joystick``: a live device.
    """

    robot: str
    source: Literal["scripted", "adversarial", "joystick"] = "scripted"
    start_s: float = Field(default=0.0, ge=0)
    end_s: float | None = None
    timeline: str | None = Field(default=None, description="CSV/YAML: time, robot, v, w, ...")
    entries: tuple[HumanTimelineRow, ...] = ()
    loop: bool = Field(default=False, description="scripted: replay the rows every "
                       "loop_period_s, counted from the robot's first row")
    loop_period_s: float | None = Field(
        default=None, gt=0, description="with loop: the period (default: twice the span of the "
        "rows, so the last row -- typically a let-go -- holds as long as the script ran)"
    )
    target: Literal["person", "obstacle", "trap", "robot"] = "person"
    joystick_index: int = Field(default=0, ge=0, description="pygame joystick device number")
    axis_v: int = Field(default=1, ge=0, description="stick axis for speed (pushed up = fast)")
    axis_w: int = Field(default=0, ge=0, description="stick axis for turn rate (left = +)")


    @model_validator(mode="after")
    def _period_spans_rows(self) -> HumanInputSpec:
        rows = [r.time_s for r in self.entries if r.robot == self.robot]
        if self.loop and self.loop_period_s is not None and rows:
            span = max(rows) - min(rows)
            if self.loop_period_s <= span:
                raise ValueError(
                    f"loop_period_s {self.loop_period_s:g} must exceed the span of the rows "
                    f"({span:g} s)"
                )
        return self


def loop_period(spec: HumanInputSpec, rows: tuple[HumanTimelineRow, ...]) -> float | None:
    """The replay period of a scripted input (None when it does not loop)."""
    if not spec.loop or not rows:
        return None
    if spec.loop_period_s is not None:
        return spec.loop_period_s
    times = [r.time_s for r in rows]
    return max(2.0 * (max(times) - min(times)), 1.0)


class RuntimeParams(_Frozen):
    """The distributed runtime: clock deadlines and message faults (runtime.distributed).

    Faults are zero by default; they act at the sender (a dropped message is lost for
    every receiver) and are drawn from a generator seeded by ``fault_seed`` (or the
    scenario's seed) and the process's role, so a run's fault pattern is reproducible.
    See docs/distributed.md.
    """

    drop_fraction: float = Field(0.0, ge=0, lt=1, description="share of messages never sent")
    delay_s: float = Field(0.0, ge=0, description="extra latency of a delayed message, s")
    delay_fraction: float = Field(
        1.0, ge=0, le=1, description="share of messages delayed by delay_s (when delay_s > 0)"
    )
    fault_channels: tuple[Literal["view", "command", "broadcast"], ...] = Field(
        ("view", "command", "broadcast"),
        description="which messages faults apply to: sim->agent views, agent->sim commands, "
        "agent->agent broadcasts",
    )
    fault_seed: int | None = Field(None, ge=0, description="None: derived from the scenario seed")
    tick_timeout_s: float = Field(
        0.25, gt=0, description="wall-clock wait for the agents' commands of one tick"
    )
    real_time: bool = Field(False, description="pace ticks at dt_s of wall clock")
    startup_timeout_s: float = Field(
        60.0, gt=0, description="wait this long for every agent to come up before tick 0"
    )
