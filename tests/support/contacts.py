"""Contacts of a run, read from its trace, with the fault rule of issue 11 (for tests).

A contact *onset* is a tick k at which two footprints overlap and did not at k-1. The
robot is *at fault* when its own velocity then closes on the other body: v (the command
that brought it there, applied over [k-1, k]) times its heading, dotted with the
direction to the other body's centre, is positive. The heading is taken at both ends
of the step; either one closing counts (the stricter reading).

Obstacle contacts: the footprint overlaps a static obstacle or the centre is outside
the workspace bounds, counted per onset, as the simulator counts them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ltlfleet.runtime.runner import RunResult
from ltlfleet.sim.collisions import obstacle_field


@dataclass(frozen=True)
class Contacts:
    at_fault: int  # onsets with a robot or person where the robot closed on the other
    passive: int  # other onsets with a robot or person
    person: int  # onsets with a person (either fault)
    obstacle: int  # onsets with a static obstacle or the workspace boundary
    details: tuple[str, ...]

    @property
    def bodies(self) -> int:
        return self.at_fault + self.passive


def _closing(tr: np.ndarray, k: int, i: int, other_xy: np.ndarray) -> bool:
    v = tr[k - 1, i, 3]
    if v == 0.0:
        return False
    rel = other_xy - tr[k, i, 0:2]
    for th in (tr[k - 1, i, 2], tr[k, i, 2]):
        if v * (np.cos(th) * rel[0] + np.sin(th) * rel[1]) > 0.0:
            return True
    return False


def contacts(res: RunResult) -> Contacts:
    """Count contact onsets of a run (see the module docstring)."""
    tr = res.trace.robots
    people = res.trace.people
    rr = res.model.robot_radii
    pr = res.model.person_radii
    n = tr.shape[1]
    at_fault = passive = person = 0
    details: list[str] = []
    names = res.model.robot_names
    for k in range(1, tr.shape[0]):
        for i in range(n):
            others: list[tuple[str, np.ndarray, np.ndarray, float]] = []
            for j in range(n):
                if j != i:
                    others.append((names[j], tr[k, j, 0:2], tr[k - 1, j, 0:2], rr[i] + rr[j]))
            for p in range(people.shape[1]):
                others.append((f"person{p}", people[k, p], people[k - 1, p], rr[i] + pr[p]))
            for name, now, before, reach in others:
                touching = np.hypot(*(now - tr[k, i, 0:2])) < reach
                was = np.hypot(*(before - tr[k - 1, i, 0:2])) < reach
                if not touching or was:
                    continue
                if name.startswith("person"):
                    person += 1
                if _closing(tr, k, i, now):
                    at_fault += 1
                    details.append(f"t={res.trace.times_s[k]:.1f} {names[i]} at fault vs {name}")
                else:
                    passive += 1
    field = obstacle_field(res.model.workspace)
    xy = tr[:, :, 0:2].reshape(-1, 2)
    bad = (field.distances(xy) < np.tile(rr, tr.shape[0])) | field.outside_bounds(
        xy, np.zeros(xy.shape[0])
    )
    bad = bad.reshape(tr.shape[0], n)
    onsets = int((bad[1:] & ~bad[:-1]).sum() + bad[0].sum())
    return Contacts(at_fault, passive, person, onsets, tuple(details))
