"""ltlcross-style self-check of the translator on 500 seeded random formulas.

See :mod:`support.crosscheck`: for each formula ``f``, the products of the automata of
``f`` and ``!f`` (with and without the simplifier) are empty, and all four agree with
the exact lasso evaluator on random words. ``benchmarks/crosscheck.py`` runs the same
check on 20,000 formulas. Counterexamples it found, minimised, are kept below.
"""

from __future__ import annotations

import random

import pytest

from ltlfleet.automata import translate
from ltlfleet.logic import F, G, Not, U, X, ap, parse
from support.crosscheck import (
    check,
    check_exclusive,
    formula_stream,
    intersection_empty,
    random_formula,
    shrink,
)
from support.lasso import accepts

SEED = 20261213
COUNT, CHUNK = 500, 50
#: Tree sizes up to 25 here (the benchmark draws up to 30): the few formulas of size
#: 26-30 whose automata have hundreds of states would triple the suite's time.
FORMULAS = formula_stream(SEED, COUNT, max_size=25)


@pytest.mark.parametrize("start", range(0, COUNT, CHUNK))
def test_random_formulas_cross_check(start: int) -> None:
    failures = []
    for i in range(start, start + CHUNK):
        found = check(FORMULAS[i], words=6, seed=i)
        if found is not None:
            failures.append(f"#{i} {FORMULAS[i]}: {found.reason}")
    assert not failures, failures


@pytest.mark.parametrize("start", range(0, COUNT, 5 * CHUNK))
def test_random_formulas_with_an_exclusive_group(start: int) -> None:
    failures = []
    for i in range(start, start + 5 * CHUNK, 5):
        f = FORMULAS[i]
        atoms = sorted(f.atoms())
        if len(atoms) < 2:
            continue
        found = check_exclusive(f, atoms[:3], words=10, seed=i)
        if found is not None:
            failures.append(f"#{i} {f}: {found.reason}")
    assert not failures, failures


# Minimised counterexamples (each was a wrong automaton before its fix).
REGRESSIONS = [
    # the issue's formula: a safety self-loop on letters of another disjunct
    "<>(!<>X p2 || ((p2 && p4) || (<>p4 && X (p2 U p4)))) && p4",
    "F(p2 & p4 | F p4 & X(p2 U p4) | X G!p2)",
    # found by the crosscheck: a safety self-loop inside a larger SCC gave free marks
    "(p0 R (p0 xor F p0)) R (G p0 xor p1)",
    "!((p0 R (p0 xor F p0)) R (G p0 xor p1))",
]


@pytest.mark.parametrize("text", REGRESSIONS)
def test_regressions(text: str) -> None:
    assert check(parse(text), words=200, seed=1) is None


def test_issue_witness_word_is_rejected() -> None:
    f = parse("<>(!<>X p2 || ((p2 && p4) || (<>p4 && X (p2 U p4)))) && p4")
    for simplify in (True, False):
        nba = translate(f, simplify=simplify)
        assert not accepts(nba, [frozenset({"p4"})], [frozenset({"p2"})])


def test_the_check_can_fail() -> None:
    a = ap("a")
    # the automata of a formula and of itself intersect: a wrong "!f" would be caught
    assert not intersection_empty(translate(F(a)), translate(G(F(a))))
    assert intersection_empty(translate(F(a)), translate(G(Not(a))))


def test_shrink_finds_a_minimal_subformula() -> None:
    a, b = ap("a"), ap("b")
    big = U(X(F(a)), G(Not(U(b, X(a)))))
    small = shrink(big, lambda g: g.op.name == "U" and "b" in g.atoms())
    assert small.size() <= 3 and small.op.name == "U"


def test_generator_is_seeded_and_uses_every_operator() -> None:
    assert [str(f) for f in formula_stream(7, 20)] == [str(f) for f in formula_stream(7, 20)]
    rng = random.Random(3)
    ops = {
        g.op for _ in range(300) for g in random_formula(rng, ["p0", "p1", "p2"], 20).subformulas()
    }
    assert {o.name for o in ops} >= {"NOT", "X", "F", "G", "AND", "OR", "U", "R", "W", "M"}
    assert max(f.size() for f in FORMULAS) <= 25
    assert max(f.size() for f in formula_stream(1, 300)) <= 30
