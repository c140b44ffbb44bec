"""NNF and simplification preserve the semantics (checked exactly on lasso words)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.logic import Formula, Op, nnf, parse, simplify
from support.lasso import holds
from support.strategies import formulas, lasso_words

NNF_OPS = frozenset(
    {Op.TRUE, Op.FALSE, Op.AP, Op.AND, Op.OR, Op.X, Op.F, Op.G, Op.U, Op.R, Op.W, Op.M}
)
Word = tuple[list[frozenset[str]], list[frozenset[str]]]
WORDS = st.lists(lasso_words(("a", "b", "c")), min_size=6, max_size=6)


def _is_nnf(f: Formula) -> bool:
    for g in f.subformulas():
        if g.op is Op.NOT:
            if g.children[0].op is not Op.AP:
                return False
        elif g.op not in NNF_OPS:
            return False
    return True


def _tree_size(f: Formula) -> int:
    return 1 + sum(_tree_size(c) for c in f.children)


@settings(max_examples=200, deadline=None)
@given(formulas(max_depth=4), WORDS)
def test_nnf_is_equivalent_and_normal(f: Formula, words: list[Word]) -> None:
    g = nnf(f)
    assert _is_nnf(g)
    for prefix, loop in words:
        assert holds(g, prefix, loop) == holds(f, prefix, loop), (f, g, prefix, loop)


@settings(max_examples=200, deadline=None)
@given(formulas(max_depth=4), WORDS)
def test_simplify_is_equivalent_and_not_larger(f: Formula, words: list[Word]) -> None:
    g = simplify(f)
    assert _tree_size(g) <= _tree_size(f), (f, g)
    assert simplify(g) == g
    for prefix, loop in words:
        assert holds(g, prefix, loop) == holds(f, prefix, loop), (f, g, prefix, loop)


@settings(max_examples=200, deadline=None)
@given(formulas(max_depth=4), WORDS)
def test_simplify_of_nnf_is_equivalent(f: Formula, words: list[Word]) -> None:
    g = simplify(nnf(f))
    for prefix, loop in words:
        assert holds(g, prefix, loop) == holds(f, prefix, loop), (f, g, prefix, loop)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("F F a", "F a"),
        ("G G a", "G a"),
        ("X true", "true"),
        ("X false", "false"),
        ("G F G a", "F G a"),
        ("F G F a", "G F a"),
        ("a U (a U b)", "a U b"),
        ("(a U b) U b", "a U b"),
        ("a R (a R b)", "a R b"),
        ("G a & G b", "G(a & b)"),
        ("F a | F b", "F(a | b)"),
        ("X a & X b", "X(a & b)"),
        ("X a | X b", "X(a | b)"),
        ("G F a | G F b", "G F(a | b)"),
        ("F G a & F G b", "F G(a & b)"),
        ("(a U c) & (b U c)", "(a & b) U c"),
        ("(a U b) | (a U c)", "a U (b | c)"),
        ("(a R b) & (a R c)", "a R (b & c)"),
        ("!a & a", "false"),
        ("!a | a", "true"),
        ("a & (a | b)", "a"),
        ("a | (a & b)", "a"),
        ("F a | G F a", "F a"),
        ("G a & a", "G a"),
        ("true U b", "F b"),
        ("false R b", "G b"),
        ("a U true", "true"),
        ("a U false", "false"),
        ("a W false", "G a"),
        ("a M true", "F a"),
        ("false M a", "false"),
        ("true W a", "true"),
        ("!a U a", "F a"),
        ("!a R a", "G a"),
        ("a U F b", "F b"),
        ("a R G b", "G b"),
        ("X a U X b", "X(a U b)"),
        ("F(a U b)", "F b"),
        ("G(a R b)", "G b"),
        ("X G F a", "G F a"),
        ("!!a", "a"),
        ("true -> a", "a"),
        ("a -> false", "!a"),
        ("a <-> a", "true"),
        ("a xor true", "!a"),
        ("a & true & !false", "a"),
        ("G(a & F b) & G a", "G(a & F b)"),
        ("G a & F !a", "false"),
        ("(a U b) | G a", "a W b"),
        ("a U (b | G a)", "a W b"),
        ("(a M b) | G b", "a R b"),
        ("(a W b) & F b", "a U b"),
        ("(a R b) & F a", "a M b"),
        ("a R (b & F a)", "a M b"),
        ("c | (a U b) | G a", "c | a W b"),
        ("G a | F !a", "true"),
        ("a U b & G !b", "false"),
        ("F(a & G F b)", "F a & G F b"),
        ("G(a | F G b)", "G a | F G b"),
        ("F(a & b & G F c & F G d)", "F(a & b) & G F c & F G d"),
    ],
)
def test_named_rewrites(text: str, expected: str) -> None:
    assert simplify(parse(text)) == parse(expected)


def test_nnf_pushes_negations() -> None:
    assert nnf(parse("!(a U b)")) == parse("!a R !b")
    assert nnf(parse("!(a W b)")) == parse("!a M !b")
    assert nnf(parse("!(a M b)")) == parse("!a W !b")
    assert nnf(parse("!(a R b)")) == parse("!a U !b")
    assert nnf(parse("!X F a")) == parse("X G !a")
    assert nnf(parse("!G a")) == parse("F !a")
    assert nnf(parse("a -> b")) == parse("!a | b")
    assert nnf(parse("!(a -> b)")) == parse("a & !b")
    assert nnf(parse("a xor b")) == parse("a & !b | !a & b")
    assert nnf(parse("!true")) == parse("false")


def _bench_formulas() -> list[Formula]:
    from pathlib import Path

    bench = Path(__file__).resolve().parents[2] / "benchmarks" / "data" / "bench.ltl"
    lines = bench.read_text().splitlines()
    return [parse(s) for s in lines if s.strip() and not s.lstrip().startswith("#")]


def test_rewrites_on_the_benchmark_formulas() -> None:
    import random

    from ltlfleet.logic import to_spot

    rng = random.Random(2026)
    for f in _bench_formulas():
        assert parse(to_spot(f)) == f
        atoms = sorted(f.atoms())
        s, n = simplify(f), nnf(f)
        assert _tree_size(s) <= _tree_size(f)
        for _ in range(12):
            word = [
                frozenset(a for a in atoms if rng.random() < 0.4) for _ in range(rng.randint(1, 7))
            ]
            cut = rng.randint(0, len(word) - 1)
            prefix, loop = word[:cut], word[cut:]
            expected = holds(f, prefix, loop)
            assert holds(s, prefix, loop) == expected, (to_spot(f), to_spot(s))
            assert holds(n, prefix, loop) == expected, (to_spot(f), to_spot(n))


@settings(max_examples=200, deadline=None)
@given(formulas(max_depth=3), formulas(max_depth=3), WORDS)
def test_implication_and_classes_are_sound(f: Formula, g: Formula, words: list[Word]) -> None:
    from ltlfleet.logic.formula import F, G, Or, U
    from ltlfleet.logic.implication import implies, is_eventual, is_universal

    pairs = [(f, g), (g, f), (G(f), U(g, f)), (f, Or(g, F(f))), (U(f, g), F(Or(f, g)))]
    for prefix, loop in words:
        for x, y in pairs:
            if implies(x, y):
                assert not holds(x, prefix, loop) or holds(y, prefix, loop), (x, y)
        if is_eventual(f):
            assert holds(f, prefix, loop) == holds(F(f), prefix, loop), f
        if is_universal(f):
            assert holds(f, prefix, loop) == holds(G(f), prefix, loop), f


def test_implication_examples() -> None:
    from ltlfleet.logic.implication import implies, is_eventual, is_universal

    assert implies(parse("G a"), parse("a"))
    assert implies(parse("a U b"), parse("F b"))
    assert implies(parse("G F a"), parse("F a"))
    assert implies(parse("a & b"), parse("a | c"))
    assert implies(parse("X G a"), parse("X a"))
    assert implies(parse("G a"), parse("a W b"))
    assert not implies(parse("F a"), parse("a"))
    assert not implies(parse("a"), parse("X a"))
    assert is_eventual(parse("G F a")) and is_universal(parse("G F a"))
    assert is_eventual(parse("b U F a")) and not is_eventual(parse("F a U b"))
    assert is_universal(parse("F G a")) and not is_universal(parse("X a"))
