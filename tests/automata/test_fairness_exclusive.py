"""G F conjunctions built directly, exclusive atom groups, and translation budgets."""

from __future__ import annotations

import random

import pytest

from ltlfleet.automata import translate
from ltlfleet.automata.fairness import gf_conjunction
from ltlfleet.automata.letters import LetterSpace
from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets
from ltlfleet.logic import And, F, G, Not, ap, parse
from support.crosscheck import check_exclusive, random_word
from support.lasso import accepts, holds


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_counter_automaton_is_exact(n: int) -> None:
    rng = random.Random(n)
    lits = [ap(f"p{i}") if i % 2 else Not(ap(f"p{i}")) for i in range(1, n + 1)]
    f = And(*(G(F(lit)) for lit in lits))
    nba = gf_conjunction(f, min_conjuncts=1)
    assert nba is not None and nba.num_states == n + 1 and len(nba.accepting) == 1
    atoms = sorted(f.atoms())
    for _ in range(300):
        prefix, loop = random_word(rng, atoms)
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (prefix, loop)


def test_twenty_gf_conjuncts_without_enumerating_letters() -> None:
    f = parse(" & ".join(f"GF p{i}" for i in range(1, 21)))
    nba = translate(f, budgets=Budgets(alphabet_letters=2))  # no letter is enumerated
    assert nba.num_states == 21
    rng = random.Random(5)
    atoms = sorted(f.atoms())
    for _ in range(50):
        prefix, loop = random_word(rng, atoms)
        loop = [*loop, frozenset(atoms)] if rng.random() < 0.5 else loop
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop)


def test_gf_shapes_that_are_not_literal_conjunctions_use_the_tableau() -> None:
    assert gf_conjunction(parse("GF a & GF !a"), min_conjuncts=1) is None  # atom twice
    assert gf_conjunction(parse("GF (a | b) & GF c"), min_conjuncts=1) is None
    assert gf_conjunction(parse("GF a & F b"), min_conjuncts=1) is None


def test_exclusive_letter_space_has_only_the_respecting_letters() -> None:
    sp = LetterSpace(5, ((0, 1, 2),))  # at most one of atoms 0..2, atoms 3 and 4 free
    assert len(sp.letters or ()) == 4 * 4
    r0, r1 = sp.atom(0), sp.atom(1)
    assert r0 & r1 == 0
    assert sp.to_cubes(r0 | r1) == ((1, 0), (2, 0))
    assert sp.to_cubes(sp.full & ~r0 & ~r1) == ((0, 3),)  # none of them, or atom 2


def test_patrol_thirty_exclusive_regions() -> None:
    regions = [f"R{i}" for i in range(1, 37)]
    f = parse(" && ".join(f"[]<> R{i}" for i in range(1, 31)) + " && [] !R31")
    with pytest.raises(BudgetExceededError, match=r"alphabet_letters.*--exclusive-ap"):
        translate(f, symbolic=False)  # 2**31 letters, refused before any is built
    with pytest.raises(BudgetExceededError, match=r"alphabet_letters.*--exclusive-ap"):
        # symbolically: 2**30 terms in the one tableau state (2**12 allowed here)
        translate(f, budgets=Budgets(alphabet_letters=1 << 12))
    nba = translate(f, exclusive=[regions])
    assert nba.num_states == 31
    # one region at a time: a tour of R1..R30 is accepted, one through R31 is not
    tour = [frozenset({r}) for r in regions[:30]]
    assert accepts(nba, [], tour)
    assert not accepts(nba, [frozenset({"R31"})], tour)
    assert not accepts(nba, [], tour[:29])


@pytest.mark.parametrize(
    "text",
    [
        "G(a -> X(!a U b)) & GF c",
        "(a U b) R (F c | G !a)",
        "G(a | b | c) & F(a & X c)",
        "!(F(a & X b) | G c)",
    ],
)
def test_exclusive_translation_is_exact_on_respecting_words(text: str) -> None:
    assert check_exclusive(parse(text), ["a", "b", "c"], words=300, seed=3) is None


def test_state_budget_stops_the_tableau() -> None:
    f = And(*(F(ap(f"p{i}")) for i in range(1, 7)))  # 64 states
    with pytest.raises(BudgetExceededError, match="automaton_states"):
        translate(f, budgets=Budgets(automaton_states=20))


def test_an_atom_in_two_groups_is_refused() -> None:
    with pytest.raises(ValueError, match="two exclusive groups"):
        translate(parse("F a & F b"), exclusive=[["a", "b"], ["b", "c"]])
