"""LTL -> Büchi translation: exact agreement with the lasso evaluator, and known sizes."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltlfleet.automata import Buchi, translate
from ltlfleet.logic import FALSE, TRUE, And, F, Formula, G, Not, Or, U, X, ap
from ltlfleet.logic.parser import parse
from support.lasso import accepts, holds
from support.strategies import formulas, lasso_words

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "data" / "bench.ltl"
ATOMS = ("a", "b", "c")


def _bench_formulas() -> list[str]:
    lines = (ln.strip() for ln in BENCH.read_text().splitlines())
    return [ln for ln in lines if ln and not ln.startswith("#")]


def _well_formed(nba: Buchi) -> None:
    assert len(nba.initial) == 1
    for es in nba.edges:
        assert len({e.dst for e in es}) == len(es), "parallel edges must be merged"
        for e in es:
            assert e.guard.cubes, "no edge with a false guard"


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(ATOMS, max_depth=4), st.lists(lasso_words(ATOMS), min_size=8, max_size=8))
def test_translation_agrees_with_semantics(
    f: Formula, words: list[tuple[list[frozenset[str]], list[frozenset[str]]]]
) -> None:
    nba = translate(f)
    _well_formed(nba)
    for prefix, loop in words:
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (str(f), prefix, loop)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(ATOMS, max_depth=4), st.lists(lasso_words(ATOMS), min_size=8, max_size=8))
def test_translation_without_simplifier_agrees(
    f: Formula, words: list[tuple[list[frozenset[str]], list[frozenset[str]]]]
) -> None:
    nba = translate(f, simplify=False)
    for prefix, loop in words:
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (str(f), prefix, loop)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(ATOMS, max_depth=3), st.lists(lasso_words(ATOMS), min_size=8, max_size=8))
def test_weak_until_folds_agree(
    phi: Formula, words: list[tuple[list[frozenset[str]], list[frozenset[str]]]]
) -> None:
    """The shapes that the translator folds into weak untils, around random ``phi``."""
    a, b = ap("a"), ap("b")
    shapes = [
        Or(G(Not(a)), U(phi, a)),
        Or(G(Not(a)), U(Or(Not(b), U(Not(a), phi)), a)),
        Or(G(Not(a)), U(Or(Not(b), U(Not(a), And(phi, Not(a), X(U(Not(a), phi))))), a)),
        Or(G(a), U(a, phi)),
        Or(G(a), F(And(Not(a), F(phi)))),
    ]
    for f in shapes:
        nba = translate(f, simplify=False)
        for prefix, loop in words:
            assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (str(f), prefix, loop)


def _random_word(
    rng: random.Random, atoms: list[str]
) -> tuple[list[frozenset[str]], list[frozenset[str]]]:
    def letter() -> frozenset[str]:
        return frozenset(a for a in atoms if rng.random() < 0.5)

    prefix = [letter() for _ in range(rng.randint(0, 5))]
    loop = [letter() for _ in range(rng.randint(1, 5))]
    return prefix, loop


def test_every_bench_formula_on_random_lassos() -> None:
    texts = _bench_formulas()
    assert len(texts) > 200
    rng = random.Random(20261213)
    for text in texts:
        f = parse(text)
        nba = translate(f)
        _well_formed(nba)
        atoms = sorted(f.atoms())
        n_words = 40 if len(text) > 150 else 120
        for _ in range(n_words):
            prefix, loop = _random_word(rng, atoms)
            assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (text, prefix, loop)


OBSTACLES = " | ".join(f"o{i}" for i in range(1, 21))


@pytest.mark.parametrize(
    "text",
    [
        # 12 atoms, 8 only together: letter sets compressed to guard blocks
        "[] !(o1 | o2 | o3 | o4 | o5 | o6 | o7 | o8) && <>(a && <>b) && [](a -> X !b) && []<> a",
        # 23 atoms: the obstacle block is abstracted to one atom during translation
        f"[] !({OBSTACLES}) && []<> r1 && []<> r2 && [](r1 -> X !r2)",
        f"(!r1 U ({OBSTACLES})) || <>[] r1",
    ],
)
def test_many_atoms(text: str) -> None:
    f = parse(text)
    nba = translate(f)
    _well_formed(nba)
    assert nba.atoms == tuple(sorted(f.atoms(), key=lambda a: (a[0], int(a[1:] or 0))))
    rng = random.Random(7)
    atoms = sorted(f.atoms())
    obstacles = {a for a in atoms if a.startswith("o")}
    for _ in range(150):
        prefix, loop = _random_word(rng, atoms)
        if rng.random() < 0.7:  # mostly words that avoid the obstacles
            prefix = [w - obstacles for w in prefix]
            loop = [w - obstacles for w in loop]
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (prefix, loop)


def _atoms(n: int) -> list[Formula]:
    return [ap(f"p{i}") for i in range(1, n + 1)]


@pytest.mark.parametrize("n", range(1, 11))
def test_and_gf_needs_n_plus_one_states(n: int) -> None:
    nba = translate(And(*(G(F(p)) for p in _atoms(n))))
    assert nba.num_states == n + 1
    assert len(nba.accepting) == 1


@pytest.mark.parametrize("n", [1, 2, 4, 8])
def test_and_f_needs_two_to_the_n_states(n: int) -> None:
    nba = translate(And(*(F(p) for p in _atoms(n))))
    assert nba.num_states == 2**n
    assert len(nba.accepting) == 1


@pytest.mark.parametrize(
    ("text", "states", "edges"),
    [
        ("G a", 1, 1),
        ("F a", 2, 3),
        ("a U b", 2, 3),
        ("G F a", 2, 4),
        ("F G a", 2, 3),
        ("G (a -> F b)", 2, 4),
        ("true", 1, 1),
        ("(X a U b) | !X(a U (a & b))", 1, 1),  # valid, found by the emptiness check
        ("F a | G b", 3, 6),
    ],
)
def test_known_sizes(text: str, states: int, edges: int) -> None:
    nba = translate(parse(text))
    assert (nba.num_states, nba.num_edges) == (states, edges)


def test_false_is_one_dead_state() -> None:
    nba = translate(FALSE)
    assert nba.num_states == 1
    assert nba.num_edges == 0
    assert not nba.accepting


def test_true_accepts_everything() -> None:
    nba = translate(TRUE)
    assert nba.accepting == nba.initial
    assert nba.edges[0][0].guard.is_true()


def test_atoms_in_natural_order() -> None:
    f = And(*(F(ap(f"p{i}")) for i in (10, 2, 1)))
    assert translate(f).atoms == ("p1", "p2", "p10")


def test_until_guards() -> None:
    nba = translate(U(ap("a"), ap("b")))
    (q0,) = nba.initial
    # from the start, b leads to acceptance; a & !b waits; !a & !b is a dead end
    assert nba.successors(q0, {"b"}) <= nba.accepting
    assert nba.successors(q0, {"a"}) == {q0}
    assert nba.successors(q0, set()) == frozenset()
