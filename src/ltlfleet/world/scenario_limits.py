"""The sizes of a scenario checked against its budgets (:mod:`ltlfleet.limits`).

Run by :func:`~ltlfleet.world.scenario.scenario_from_dict` right after the shape of the
data is checked and before anything is built, so a grid of 10^10 cells or a run of
10^9 ticks is refused at once (docs/limits.md lists the budgets and their defaults).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ltlfleet.limits import check

if TYPE_CHECKING:
    from ltlfleet.world.scenario import Scenario

__all__ = ["check_sizes", "ticks"]


def ticks(duration_s: float, dt_s: float) -> int:
    """The number of control ticks of a run (as the runner counts them)."""
    return max(0, round(duration_s / dt_s))


def check_sizes(sc: Scenario, *, duration_s: float | None = None) -> None:
    """Refuse a scenario whose sizes exceed its budgets, before anything is built.

    Grid cells, robots, people, ticks (``duration_s`` / ``dt_s``, the scenario's duration
    unless overridden) and local-tree samples; raises BudgetExceededError (exit 4).
    """
    b = sc.limits()
    g = sc.workspace.grid
    if g is not None:
        check(b, "grid_cells", g.rows * g.cols, what=f"workspace.grid is {g.rows} x {g.cols}")
    check(b, "robots", len(sc.robots), what="robots")
    check(b, "people", len(sc.people), what="people")
    duration = sc.duration_s if duration_s is None else duration_s
    check(b, "ticks", ticks(duration, sc.dt_s), what=f"{duration:g} s at dt_s = {sc.dt_s:g} s")
    check(b, "tree_samples", sc.local_comm.max_samples, what="local_comm.max_samples")


