"""Accepting visits along one live run: the DP against exhaustive search over runs."""

from __future__ import annotations

import math
from collections.abc import Sequence

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.automata.translate import translate
from ltlfleet.logic import parse
from ltlfleet.planning import Task, compile_task
from ltlfleet.sim.acceptance import accepting_visits, first_cycle_index, live_counts
from ltlfleet.world.grid import grid_workspace
from ltlfleet.world.transition_system import transition_system

FORMULAS = (
    "F G a",
    "G F a && G F b",
    "G F a && G !b",
    "F (a && F b) && G !c",
    "G F a && G (a -> X (!a U b))",
    "G F a || F G b",
    "F G a && G F b",
    "a U (b && G F c)",
)
_TASKS: dict[str, Task] = {}


def _task(formula: str) -> Task:
    if formula not in _TASKS:
        ws = grid_workspace(2, 3, 1.0, labels={"a": ["R1", "R2"], "b": ["R3", "R6"],
                                               "c": ["R5"]})  # fmt: skip
        _TASKS[formula] = compile_task(transition_system(ws), translate(parse(formula)))
    return _TASKS[formula]


def brute_force(task: Task, word: Sequence[int]) -> int:
    """Max accepting visits over every run on ``word`` that can still be continued."""
    best = 0

    def walk(k: int, b: int, count: int) -> None:
        nonlocal best
        region = word[k]
        count += 1 if task.self_reachable[task.state(region, b)] else 0
        if k == len(word) - 1:
            if math.isfinite(float(task.values[task.state(region, b)])):
                best = max(best, count)
            return
        nxt = word[k + 1]
        for b2 in task.succ[int(task.mask_id[nxt])][b]:
            walk(k + 1, b2, count)

    for b0 in task.initial_buchi(word[0]):
        walk(0, b0, 0)
    return best


@settings(max_examples=150, deadline=None)
@given(
    formula=st.sampled_from(FORMULAS),
    word=st.lists(st.integers(0, 5), min_size=1, max_size=8),
)
def test_dp_equals_exhaustive_search_over_runs(formula: str, word: list[int]) -> None:
    task = _task(formula)
    assert accepting_visits(task, word) == brute_force(task, word)


@settings(max_examples=150, deadline=None)
@given(
    formula=st.sampled_from(FORMULAS),
    word=st.lists(st.integers(0, 5), min_size=1, max_size=8),
)
def test_first_cycle_index_is_the_first_prefix_with_a_cycle(formula: str, word: list[int]) -> None:
    """first_cycle_index (first_cycle_s of the report) against exhaustive search on every
    prefix: the first k at which one live run on word[:k+1] has 2 accepting visits."""
    task = _task(formula)
    counts = [brute_force(task, word[: k + 1]) for k in range(len(word))]
    assert list(live_counts(task, word)) == counts
    expected = next((k for k, c in enumerate(counts) if c >= 2), None)
    assert first_cycle_index(task, word) == expected


def test_first_cycle_of_gf_a_and_gf_b() -> None:
    """GF a && GF b (a on R1, R2; b on R3, R6): the cycle closes at the second accepting visit."""
    task = _task("G F a && G F b")
    r1, r3, r4 = 0, 2, 3
    word = [r4, r1, r4, r3, r4, r1, r3]
    # a at 1, b at 3 (the first accepting visit), a at 5, b at 6: the first cycle closes
    assert list(live_counts(task, word)) == [0, 0, 0, 1, 1, 1, 2]
    assert first_cycle_index(task, word) == 6
    assert first_cycle_index(task, [r4, r1, r4]) is None  # never reaches b
    assert first_cycle_index(task, []) is None


def test_fg_a_example_of_issue_11() -> None:
    """FG a with a on R1 and R2: R3 (R2 R3)^10 has no run with an accepting cycle."""
    task = _task("F G a")
    r1, r2, r3 = 0, 1, 2
    assert accepting_visits(task, [r3] + [r2, r3] * 10) == 0
    # the tracked *set* would hold an accepting state at every R2 (what schema 1 counted)
    b = task.initial_buchi(r3)
    set_count = 0
    for r in [r2, r3] * 10:
        b = task.advance(b, r)
        set_count += task.potential(r, b) == 0.0
    assert set_count == 10
    # staying in a forever after the last R3: one run visits accepting states 5 times
    assert accepting_visits(task, [r3, r2, r3, r2, r1, r2, r1, r2]) == 5
