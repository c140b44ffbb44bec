"""The figures of a batch report, as PNG bytes (``ltlfleet eval --report DIR``).

Three figures, built from the records and the rows of :mod:`ltlfleet.eval.report`:

* ``success_vs_people.png``: success rate (robots ``satisfied``) against the number of
  people in the episode, one line per strategy variant, 95% Wilson intervals as error
  bars;
* ``first_cycle_ecdf.png``: per variant, the fraction of robots that completed their
  first suffix cycle by time t (an ECDF over all robots of the variant, so a curve ends
  at the fraction that completed one at all);
* ``contacts_per_robot_hour.png``: contacts with people and robots per robot-hour, one
  bar per family x variant, at-fault (solid) and passive (hatched) stacked.

Drawing uses matplotlib's object API on an Agg canvas (no global backend, no window),
imported only when a figure is drawn; the file names are stable (:data:`FIGURES`).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ltlfleet.eval.report import ALL_FAMILIES, success_by_people, wilson_interval

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["FIGURES", "render_figures"]

# (file name, caption): the report links them in this order
FIGURES: tuple[tuple[str, str], ...] = (
    ("success_vs_people.png", "Success rate vs number of people, 95% Wilson intervals"),
    ("first_cycle_ecdf.png", "Time to first suffix cycle, ECDF over robots"),
    ("contacts_per_robot_hour.png", "Contacts with people and robots per robot-hour"),
)
_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")  # fmt: skip


def _figure(width_in: float, height_in: float) -> tuple[Figure, Axes]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in), dpi=110)
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot(1, 1, 1)


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Software": None})
    return buf.getvalue()


def _colour(variants: Sequence[str], v: str) -> str:
    return _COLOURS[list(variants).index(v) % len(_COLOURS)]


def _label(ax: Axes, x: str, y: str, title: str, ylim: tuple[float, float] | None) -> None:
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)


def _success_figure(records: Sequence[dict[str, Any]], variants: Sequence[str]) -> bytes:
    fig, ax = _figure(6.5, 4.0)
    data = success_by_people(records)
    width = 0.6 / max(len(variants), 1)
    for j, v in enumerate(variants):
        points = [(p, k, n) for p, (k, n) in data.get(v, {}).items() if n]
        if not points:
            continue
        xs = [p + (j - (len(variants) - 1) / 2) * width for p, _, _ in points]
        ys = [100.0 * k / n for _, k, n in points]
        cis = [wilson_interval(k, n) for _, k, n in points]
        err = [[y - 100 * lo for y, (lo, _) in zip(ys, cis, strict=True)],
               [100 * hi - y for y, (_, hi) in zip(ys, cis, strict=True)]]  # fmt: skip
        ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=v, color=_colour(variants, v))
    people = sorted({p for d in data.values() for p in d})
    ax.set_xticks(people)
    _label(ax, "people in the episode", "robots satisfied (%)",
           "Success rate vs number of people (95% Wilson intervals)", (-3, 103))  # fmt: skip
    ax.legend(title="strategy", fontsize=8)
    return _png(fig)


def _ecdf_figure(records: Sequence[dict[str, Any]], variants: Sequence[str]) -> bytes:
    fig, ax = _figure(6.5, 4.0)
    for v in variants:
        mine = [rec for rec in records if rec["variant"] == v and not rec.get("error")]
        robots = [r for rec in mine for r in rec["per_robot"]]
        if not robots:
            continue
        times = sorted(float(r["first_cycle_s"]) for r in robots
                       if r.get("first_cycle_s") is not None)  # fmt: skip
        end = max([float(rec["spec"]["duration_s"]) for rec in mine] + times)
        ys = [k / len(robots) for k in range(len(times) + 1)]
        ax.step([0.0, *times, end], [*ys, ys[-1]], where="post", color=_colour(variants, v),
                label=f"{v} ({len(times)}/{len(robots)})")  # fmt: skip
    _label(ax, "time to first suffix cycle (s)", "fraction of robots",
           "Time to first suffix cycle, all families (ECDF)", (-0.02, 1.02))  # fmt: skip
    ax.legend(title="strategy (robots with a cycle)", fontsize=8)
    return _png(fig)


def _contacts(row: dict[str, Any], how: str) -> float:
    values = [row.get(f"{how}_{k}_per_rh") for k in ("person", "robot")]
    return float(sum(v for v in values if v is not None))


def _contact_legend(variants: Sequence[str]) -> list[Any]:
    from matplotlib.patches import Patch

    handles = [Patch(color=_colour(variants, v), label=v) for v in variants]
    fault = Patch(facecolor="#555555", label="at fault (solid)")
    passive = Patch(facecolor="#555555", alpha=0.45, hatch="//", label="passive (hatched)")
    return [*handles, fault, passive]


def _contacts_figure(rows: Sequence[dict[str, Any]], variants: Sequence[str]) -> bytes:
    families = list(dict.fromkeys(r["family"] for r in rows))
    fig, ax = _figure(min(14.0, max(6.5, 0.5 * len(families) * len(variants) + 2)), 4.2)
    width = 0.8 / max(len(variants), 1)
    by_key = {(r["family"], r["variant"]): r for r in rows}
    for j, v in enumerate(variants):
        xs, fault, passive = [], [], []
        for i, f in enumerate(families):
            row = by_key.get((f, v))
            if row is None:
                continue
            xs.append(i + (j - (len(variants) - 1) / 2) * width)
            fault.append(_contacts(row, "fault"))
            passive.append(_contacts(row, "passive"))
        c = _colour(variants, v)
        ax.bar(xs, fault, width, color=c)
        ax.bar(xs, passive, width, bottom=fault, color=c, alpha=0.45, hatch="//", edgecolor=c)
    ax.set_xticks(range(len(families)))
    ax.set_xticklabels(["all families" if f == ALL_FAMILIES else f for f in families])
    _label(ax, "family", "contacts per robot-hour",
           "Contacts with people and robots per robot-hour (at fault / passive)", None)  # fmt: skip
    ax.legend(handles=_contact_legend(variants), fontsize=8)
    return _png(fig)


def render_figures(
    records: Sequence[dict[str, Any]], rows: Sequence[dict[str, Any]]
) -> dict[str, bytes]:
    """File name -> PNG bytes of every figure in :data:`FIGURES`."""
    variants = list(dict.fromkeys(r["variant"] for r in records))
    drawn = (_success_figure(records, variants), _ecdf_figure(records, variants),
             _contacts_figure(rows, variants))  # fmt: skip
    return {name: png for (name, _), png in zip(FIGURES, drawn, strict=True)}
