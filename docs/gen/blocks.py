"""The generated blocks of the docs: ``<!-- gen:NAME -->`` ... ``<!-- /gen:NAME -->``.

Each block's text is made by one function of :data:`BLOCKS` from the paper runs
(:mod:`paper_runs`); ``python docs/gen/update.py`` rewrites them all, and
tests/docs/test_generated.py fails when a committed block differs from what the current
build produces.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
from paper_runs import ROOT, PaperRun, PaperRuns

Runs = Callable[[str], PaperRun]
_BLOCK = re.compile(
    r"(<!-- gen:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /gen:(?P=name) -->)", re.S
)


def _events(run: PaperRun, kind: str) -> list[str]:
    return [f"{e.robot} at {e.time_s:.1f} s" + (f" ({e.detail})" if e.detail else "")
            for e in run.result.events if e.kind == kind]  # fmt: skip


def _min_robot_distance(run: PaperRun) -> float:
    xy = run.result.trace.robots[:, :, :2]
    n = xy.shape[1]
    best = np.inf
    for i in range(n):
        for j in range(i + 1, n):
            best = min(best, float(np.hypot(*(xy[:, i] - xy[:, j]).T).min()))
    return best


def exp1(runs: Runs) -> str:
    run, nominal = runs("exp1"), runs("exp1_nominal")
    rep = run.report
    robots = ", ".join(f"{r['name']} {r['suffix_cycles']}" for r in rep["robots"])
    conflicts, replans = _events(run, "conflict"), _events(run, "replan")
    vmax = max(r["max_abs_v"] for r in rep["robots"])
    wmax = max(r["max_abs_w"] for r in rep["robots"])
    sat = "every robot satisfied" if rep["totals"]["all_satisfied"] else "NOT every robot satisfied"
    return (
        f"Simulated ({run.result.duration_s:g} s, seed {run.result.seed}): "
        f"{rep['totals']['collisions']} collisions (the nominal strategy: "
        f"{nominal.report['totals']['collisions']} on the same scenario), {sat} "
        f"(suffix cycles: {robots}), **{len(conflicts)} conflict(s) and {len(replans)} "
        f"replan(s)** (conflicts: {'; '.join(conflicts) or 'none'}; replans: "
        f"{'; '.join(replans) or 'none'}), minimum distance between the robots "
        f"{_min_robot_distance(run):.3f} m, max |v| {vmax:.3f} m/s, max |w| {wmax:.3f} rad/s.\n"
    )


def _person_gap(run: PaperRun, i: int) -> float:
    people = run.result.trace.people
    if not people.shape[1]:
        return float("inf")
    d = np.hypot(*(run.result.trace.robots[:, i, None, :2] - people).transpose(2, 0, 1))
    return float(d.min())


def _hil_table(run: PaperRun) -> str:
    driven = run.result.trace.human_driven
    lines = ["| robot | collisions | trap entries | suffix cycles | min centre distance to "
             "the person | human-driven ticks |", "|---|---|---|---|---|---|"]  # fmt: skip
    for i, r in enumerate(run.report["robots"]):
        lines.append(
            f"| {r['name']} | {r['collisions']} | {r['trap_entries']} | {r['suffix_cycles']} "
            f"| {_person_gap(run, i):.3f} m | {int(driven[:, i].sum())} |"
        )
    return "\n".join(lines) + "\n"


def exp3(runs: Runs) -> str:
    run = runs("exp3")
    vetoes = "; ".join(_events(run, "veto")) or "none"
    return (f"Measured in-process ({run.result.duration_s:g} s, seed {run.result.seed}):\n\n"
            f"{_hil_table(run)}\nVetoes: {vetoes}.\n")  # fmt: skip


def exp3_trap(runs: Runs) -> str:
    run = runs("exp3_trap")
    vetoes = "; ".join(_events(run, "veto")) or "none"
    return (f"The trap variant ({run.result.duration_s:g} s, seed {run.result.seed}):\n\n"
            f"{_hil_table(run)}\nVetoes: {vetoes}.\n")  # fmt: skip


def exp2(runs: Runs) -> str:
    run = runs("exp2")
    rep = run.report
    robots = ", ".join(f"{r['name']} {r['suffix_cycles']}" for r in rep["robots"])
    return (
        f"Measured in-process ({run.result.duration_s:g} s, seed {run.result.seed}): "
        f"{rep['totals']['collisions']} collisions, suffix cycles {robots}, "
        f"{len(_events(run, 'mpc_activation'))} MPC activations, "
        f"minimum robot-robot centre distance {_min_robot_distance(run):.3f} m, "
        f"robot-person {min(_person_gap(run, i) for i in range(len(rep['robots']))):.3f} m.\n"
    )


# block name -> (the doc it lives in, relative to the repository root; its generator)
BLOCKS: dict[str, tuple[str, Callable[[Runs], str]]] = {
    "exp1": ("docs/coordination.md", exp1),
    "exp2": ("docs/mpc.md", exp2),
    "exp3": ("docs/mic.md", exp3),
    "exp3-trap": ("docs/mic.md", exp3_trap),
}


def blocks_in(text: str) -> dict[str, str]:
    """The generated blocks of a document: name -> body."""
    return {m["name"]: m["body"] for m in _BLOCK.finditer(text)}


def rewrite(text: str, bodies: dict[str, str]) -> str:
    """``text`` with the bodies of the named blocks replaced."""
    def sub(m: re.Match[str]) -> str:
        body = bodies.get(m["name"], m["body"])
        return f"{m.group(1)}{body}{m.group(4)}"

    return _BLOCK.sub(sub, text)


def generate(runs: Runs | None = None) -> dict[str, str]:
    """Every block's text from the current build."""
    runs = runs or PaperRuns()
    return {name: gen(runs) for name, (_, gen) in BLOCKS.items()}


def docs() -> dict[str, Path]:
    return {name: ROOT / doc for name, (doc, _) in BLOCKS.items()}
