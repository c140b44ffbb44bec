"""The priority hierarchy that orders the robots of a conflict.

Rule: a robot standing deeper inside a one-way passage has the higher priority
(:mod:`ltlfleet.coordination.passage`: the robot with the shorter way out of a
corridor yields; on the open floor the depth is 0 for all; a robot ``STARVING_S``
without an accepting visit ranks above every depth, and among such robots the deeper
first); at equal depth, a robot
with a *smaller aged key* ``D - AGING_MPS * waited_s`` has the higher priority: D is
the remaining cost of the robot's own plan to its next accepting visit
(:func:`ltlfleet.coordination.progress.remaining_plan_cost_m`, broadcast in
``potential_m``) and ``waited_s`` the robot's age: the time since it last reached an
accepting state, whatever it did meanwhile. Equal keys are broken by robot name
(lexicographically smaller wins); an infinite D (the task is lost) ranks below every
finite one, and a sensed person (``potential_m = -inf``, :mod:`ltlfleet.coordination.people`)
above every robot. Ageing is what keeps a robot that keeps losing (same task phase as
a faster neighbour) from starving. The higher-priority robot of a conflict keeps its
plan; the others plan around the conflict regions (``O_conf``).

Why nobody waits forever (docs/coordination.md has the long form):

1. At any instant the key ``(-depth, aged D, name)`` is a strict total order on the robots
   (names are unique), computed by both sides from the same broadcast data, so in a
   conflict exactly one side yields, and "i waits for j waits for i" cannot happen:
   waiting only ever points down the order, which has no cycles.
2. The top robot of every group of mutually conflicting robots never yields. It keeps
   its plan, along which D falls by the (positive) cost of every move until it reaches
   its accepting region -- which is progress on its task -- and it ages as fast as every
   robot that has not reached acceptance either, so its key falls at least as fast as
   theirs while it is on top. (The potential V_P does not have this property: the optimal plan may
   head for a farther accepting state, and V_P rises on the way; the counterexample is
   in tests/coordination/test_progress.py.) So each conflict is either left behind (the
   top robot moves on, its local trajectory no longer meets the others') or ends with
   the top robot making task progress.
3. No robot waits forever: until it reaches acceptance its key falls at AGING_MPS per
   second, while a robot that makes progress resets its age on acceptance and its D
   then jumps to its next lap's length; so a waiting robot's key eventually drops below
   its neighbours' and it becomes the top robot, which (by 2) then makes progress itself.
4. Yielding robots move away (Algorithm 1) or hold still; the safety stop of a robot
   keeping its plan only pauses it while a yielding robot is within reach, and that
   robot's tree moves it out of the higher robot's local trajectory.

Deference (the escape hatch for physical jams). Priority alone cannot untangle a jam
in which the top robot's way is physically blocked by lower robots that have nowhere
to go but through it (three robots in a one-cell dead end). A robot that keeps its plan
but is held by its safety stop for ``block_timeout_s`` defers, for ``defer_s``, to the
holding robots it is stuck behind (in conflict with it, or beside its route but stopping
its move): it lists them in ``yields_to`` and yields to them (Algorithm 1 moves it out
of their way). :func:`outranks` reads the list first, so both sides
agree on the inverted pair. Deference is temporary and only triggered by a robot that
is stuck, so it cannot create a lasting cycle; it can cost time (docs/coordination.md).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from ltlfleet.coordination.messages import LocalTrajectory

AGING_MPS = 0.5
"""Metres of potential a robot gains per second since its last accepting visit."""

STARVING_S = 20.0
"""A robot this long without an accepting visit ranks above every passage depth."""
STARVING_CLASS = 1.0e6
"""Depth added for a starving robot: above every passage depth, and among starving
robots the deeper one still first."""


def priority_key(potential_m: float, robot: str, waited_s: float = 0.0) -> tuple[float, str]:
    """The sort key: smaller is higher priority (nan counts as inf)."""
    pot = potential_m if not math.isnan(potential_m) else math.inf
    return (pot - AGING_MPS * max(0.0, waited_s), robot)


def key_of(
    msg: LocalTrajectory, depth: Mapping[str, int] | None = None
) -> tuple[float, float, str]:
    """The full key ``(-passage depth, aged D, name)`` of a message; smaller ranks first.

    A robot whose age ``waited_s`` reached :data:`STARVING_S` gets :data:`STARVING_CLASS`
    added to its depth: depth must not beat ageing for good (a cycle that never leaves a
    corridor would starve a robot waiting outside it), but among starving robots the
    deeper one still comes first (eval corridor-0020 of seed 17: with depth dropped for
    starving robots, a robot at a corridor's mouth was sent back through the whole
    corridor by one in the room, and neither completed a cycle).

    ``depth`` maps region names to their passage depth
    (:func:`ltlfleet.coordination.passage.passage_depth`), read at the sender's region
    (the first of ``msg.regions``); without it, or for a lost task (infinite D), the
    depth term is 0, so a lost task still ranks below every live one.
    """
    aged, name = priority_key(msg.potential_m, msg.robot, msg.waited_s)
    d = 0 if depth is None or not math.isfinite(aged) or not msg.regions else depth.get(
        msg.regions[0], 0)
    starving = math.isfinite(aged) and msg.waited_s >= STARVING_S
    return (-float(d) - (STARVING_CLASS if starving else 0.0), aged, name)


def outranks(
    a: LocalTrajectory, b: LocalTrajectory, depth: Mapping[str, int] | None = None
) -> bool:
    """Whether ``a`` has higher priority than ``b`` (deference first, then the key).

    If exactly one of the two lists the other in ``yields_to``, the listed one wins;
    otherwise the key order decides (:func:`key_of`: deeper in a passage first, then the
    aged D, then the name). Both robots evaluate this on the same pair of messages, so
    they agree.
    """
    a_defers = b.robot in a.yields_to
    b_defers = a.robot in b.yields_to
    if a_defers != b_defers:
        return b_defers
    return key_of(a, depth) < key_of(b, depth)


def order(
    messages: Iterable[LocalTrajectory], depth: Mapping[str, int] | None = None
) -> tuple[str, ...]:
    """Robot names from highest to lowest priority."""
    return tuple(m.robot for m in sorted(messages, key=lambda m: key_of(m, depth)))
