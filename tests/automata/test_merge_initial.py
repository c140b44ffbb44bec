"""Merging the initial state of a prefix-independent automaton (``reduce.merge_initial``).

The reduction is applied by ``translate`` only to formulas that are both eventual and
universal; it is checked here on a hand-made automaton where merging without the
reachability condition would be wrong, and by the cross-check on random
prefix-independent formulas (Boolean combinations of ``G F`` / ``F G`` of random
subformulas), which is where it fires.
"""

from __future__ import annotations

import random

from ltlfleet.automata import translate
from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.reduce import merge_initial
from ltlfleet.automata.tgba import Tgba
from ltlfleet.automata.translate import to_buchi
from ltlfleet.logic import And, F, Formula, G, Not, Or, parse
from support.crosscheck import check, random_formula
from support.lasso import accepts

SPACE = LetterSpace(1)
A, NOT_A = frozenset({"a"}), frozenset()


def _accepts(aut: Tgba, prefix: list[frozenset[str]], loop: list[frozenset[str]]) -> bool:
    return accepts(to_buchi(aut, ("a",)), prefix, loop)


def test_issue_formula_has_at_most_spots_24_states() -> None:
    f = parse("(GFp1 | FGp2) & (GFp2 | FGp3) & (GFp3 | FGp4) & (GFp4 | FGp5)")
    assert translate(f).num_states == 24  # Spot 2.12.1 ltl2tgba -B: 24; 25 before
    assert translate(parse("(GFp1 | FGp2) & (GFp2 | FGp3) & (GFp3 | FGp4)")).num_states == 13
    assert check(f, words=60, seed=3) is None


def test_merge_refused_when_a_new_edge_leads_back() -> None:
    a, na, full = SPACE.atom(0), SPACE.natom(0), SPACE.full
    # G F a: q0 --t--> 1 (accepting, a-loop), 1 --!a--> 2, 2 --a--> 1, 2 --!a--> 2.
    # q0's edge gives 1 and 2 a new !a edge to 1, which reaches both: merging q0 into
    # either would accept (!a)^omega.
    aut = Tgba(
        1,
        1,
        0,
        (((full, 0, 1),), ((a, 1, 1), (na, 1, 2)), ((a, 0, 1), (na, 0, 2))),
        True,
        frozenset({1}),
    )
    assert merge_initial(aut) is aut
    assert not _accepts(aut, [], [NOT_A])


def test_merge_into_a_state_with_the_same_edges() -> None:
    a, full = SPACE.atom(0), SPACE.full
    # F G a: q0 and 1 both wait (t-loop on 1), both may jump to the accepting a-loop 2
    aut = Tgba(
        1,
        1,
        0,
        (((full, 0, 1), (a, 0, 2)), ((full, 0, 1), (a, 0, 2)), ((a, 1, 2),)),
        True,
        frozenset({2}),
    )
    merged = merge_initial(aut)
    assert merged.num_states == 2
    words = [([], [A]), ([NOT_A], [A]), ([], [NOT_A, A]), ([NOT_A, A], [NOT_A])]
    for prefix, loop in words:
        assert _accepts(merged, prefix, loop) == _accepts(aut, prefix, loop)
    assert _accepts(merged, [NOT_A, NOT_A], [A])


def _prefix_independent(rng: random.Random, atoms: list[str]) -> Formula:
    parts = []
    for _ in range(rng.randint(2, 4)):
        inner = random_formula(rng, atoms, rng.randint(1, 5))
        parts.append(G(F(inner)) if rng.random() < 0.5 else F(G(inner)))
    f = parts[0]
    for p in parts[1:]:
        f = And(f, p) if rng.random() < 0.5 else Or(f, p)
    return Not(f) if rng.random() < 0.3 else f


def test_random_prefix_independent_formulas_cross_check() -> None:
    rng = random.Random(20261217)
    failures = []
    for i in range(60):
        f = _prefix_independent(rng, ["p0", "p1", "p2"])
        found = check(f, words=8, seed=i)
        if found is not None:
            failures.append(f"{f}: {found.reason}")
    assert not failures, failures
