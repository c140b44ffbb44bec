"""The LTL parser: every accepted spelling, Spot's precedences, and located errors."""

from __future__ import annotations

import pytest

from ltlfleet.errors import LtlSyntaxError
from ltlfleet.logic import (
    FALSE,
    TRUE,
    And,
    Equiv,
    F,
    G,
    Implies,
    M,
    Not,
    Or,
    R,
    U,
    W,
    X,
    Xor,
    ap,
    parse,
    to_spot,
)

a, b, c = ap("a"), ap("b"), ap("c")


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("true", TRUE),
        ("1", TRUE),
        ("false", FALSE),
        ("0", FALSE),
        ("!a", Not(a)),
        ("~a", Not(a)),
        ("a & b", And(a, b)),
        ("a && b", And(a, b)),
        ("a /\\ b", And(a, b)),
        ("a | b", Or(a, b)),
        ("a || b", Or(a, b)),
        ("a \\/ b", Or(a, b)),
        ("a -> b", Implies(a, b)),
        ("a => b", Implies(a, b)),
        ("a <-> b", Equiv(a, b)),
        ("a <=> b", Equiv(a, b)),
        ("a xor b", Xor(a, b)),
        ("a ^ b", Xor(a, b)),
        ("X a", X(a)),
        ("F a", F(a)),
        ("<> a", F(a)),
        ("<>a", F(a)),
        ("G a", G(a)),
        ("[] a", G(a)),
        ("[]a", G(a)),
        ("a U b", U(a, b)),
        ("a R b", R(a, b)),
        ("a V b", R(a, b)),
        ("a W b", W(a, b)),
        ("a M b", M(a, b)),
        ("(a)", a),
        ("((a))", a),
    ],
)
def test_every_spelling(text: str, expected: object) -> None:
    assert parse(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # unary binds tighter than U; U tighter than &; & tighter than |
        ("!a U b", U(Not(a), b)),
        ("G a U b", U(G(a), b)),
        ("a U b & c", And(U(a, b), c)),
        ("a & b | c", Or(And(a, b), c)),
        ("a | b & c", Or(a, And(b, c))),
        # | tighter than xor, xor tighter than -> and <->
        ("a | b xor c", Xor(Or(a, b), c)),
        ("a xor b -> c", Implies(Xor(a, b), c)),
        ("a xor b xor c", Xor(Xor(a, b), c)),
        # right associativity
        ("a -> b -> c", Implies(a, Implies(b, c))),
        ("a <-> b -> c", Equiv(a, Implies(b, c))),
        ("a -> b <-> c", Implies(a, Equiv(b, c))),
        ("a U b U c", U(a, U(b, c))),
        ("a U b R c", U(a, R(b, c))),
        ("(a U b) U c", U(U(a, b), c)),
        ("X X a", X(X(a))),
        ("[]<>a", G(F(a))),
        ("!X!a", Not(X(Not(a)))),
        ("F G !a -> G(a -> F b)", Implies(F(G(Not(a))), G(Implies(a, F(b))))),
    ],
)
def test_precedence_and_associativity(text: str, expected: object) -> None:
    assert parse(text) == expected


def test_atoms() -> None:
    assert parse("R8") == ap("R8")
    assert parse("r8 & charger_2") == And(ap("r8"), ap("charger_2"))
    assert parse("_x1") == ap("_x1")
    assert parse('"my region"') == ap("my region")
    assert parse('"X"') == ap("X")
    assert parse('"a\\"b\\\\c"') == ap('a"b\\c')
    # Spot's lexical rule: F, G, X not followed by a digit are operators
    assert parse("GFa") == G(F(a))
    assert parse("Fa") == F(a)
    assert parse("Xor") == X(ap("or"))
    assert parse("truex") == ap("truex")
    assert parse("G F a") == G(F(a))
    assert parse('"GFa"') == ap("GFa")


def test_ltl2ba_style_bench_line() -> None:
    f = parse("[]((p1 && !p2) -> (p2 V (p2 || !p0)))")
    p0, p1, p2 = ap("p0"), ap("p1"), ap("p2")
    assert f == G(Implies(And(p1, Not(p2)), R(p2, Or(p2, Not(p0)))))


def test_whole_benchmark_file_parses() -> None:
    from pathlib import Path

    bench = Path(__file__).resolve().parents[2] / "benchmarks" / "data" / "bench.ltl"
    lines = [s for s in bench.read_text().splitlines() if s.strip() and not s.startswith("#")]
    assert len(lines) >= 200
    for line in lines:
        parse(line)


@pytest.mark.parametrize(
    ("text", "column", "needle"),
    [
        ("a &&", 5, "end of formula"),
        ("G (a", 5, "missing ')'"),
        ("a U", 4, "end of formula"),
        ("a $ b", 3, "unexpected character '$'"),
        ("", 1, "empty"),
        ("   ", 1, "empty"),
        ("a)", 2, "unbalanced ')'"),
        ("(a))", 4, "unbalanced ')'"),
        ("()", 2, "expected an operand"),
        ("a b", 3, "expected an operator"),
        ("& a", 1, "expected an operand"),
        ("a & | b", 5, "expected an operand"),
        ("2", 1, "only 0 and 1"),
        ('"abc', 1, "unterminated"),
        ('""', 1, "empty quoted"),
        ("G (a & (b U c)", 15, "column 3"),
        ("a é b", 3, "unexpected character"),
    ],
)
def test_errors_name_the_column(text: str, column: int, needle: str) -> None:
    with pytest.raises(LtlSyntaxError) as info:
        parse(text)
    err = info.value
    assert err.column == column
    assert needle in err.reason
    assert err.text == text
    shown = str(err).splitlines()
    assert shown[0].startswith(f"column {column}: ")
    assert shown[2].index("^") - 2 == column - 1


def test_deep_and_long_formulas_do_not_overflow() -> None:
    from ltlfleet.logic import nnf, simplify, to_spot

    deep = parse("X " * 5000 + "a")
    assert to_spot(deep) == "X " * 5000 + "a"
    assert nnf(Not(deep)).op is X(a).op
    assert simplify(deep) == deep
    chain = parse(" U ".join(f"p{i}" for i in range(3000)))
    assert chain.op is U(a, b).op and chain.left == ap("p0")
    assert parse(to_spot(chain)) == chain
    implications = parse(" -> ".join(f"p{i}" for i in range(3000)))
    assert implications.right.left == ap("p1")
    negs = parse("!" * 4000 + "a")
    assert simplify(negs) == a


def test_too_many_parentheses_is_a_syntax_error() -> None:
    with pytest.raises(LtlSyntaxError) as info:
        parse("(" * 5000 + "a" + ")" * 5000)
    assert "nested too deeply" in info.value.reason


def test_words_of_unary_operator_letters_are_operator_chains() -> None:
    from ltlfleet.logic import parse as parse_text

    assert parse_text("GF R8") == parse_text("G F R8")
    assert parse_text("XX a & FG b") == parse_text("X X a & F G b")
    assert parse_text("GFa") == parse_text("G F a")
    assert parse_text('"FG"').name == "FG"
    assert str(parse_text('"FG" U a')) == '"FG" U a'


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("GFp1", "G F p1"),
        ("FGp2", "F G p2"),
        ("F1", '"F1"'),
        ("X2b", '"X2b"'),
        ("GF1", 'G "F1"'),
        ("FGX1", 'F G "X1"'),
        ("Xa U b", "(X a) U b"),
        ("Goal", "G oal"),
        ("(GFp1 | FGp2) & (GFp2 | FGp3)", "(G F p1 | F G p2) & (G F p2 | F G p3)"),
    ],
)
def test_spot_lexical_rule(text: str, expected: str) -> None:
    assert parse(text) == parse(expected)


def test_spot_rule_atoms_print_back() -> None:
    for name in ("F1", "X2b", "Goal", "Fridge", "GFa", "xGa"):
        f = F(ap(name))
        assert parse(to_spot(f)) == f, to_spot(f)


def test_declared_atoms_win_over_operators() -> None:
    declared = {"Goal", "Fridge", "R1"}
    assert parse("[]<> Goal && <> Fridge", atoms=declared) == And(
        G(F(ap("Goal"))), F(ap("Fridge"))
    )
    # words that are not declared still follow Spot's rule
    assert parse("GFR1", atoms=declared) == G(F(ap("R1")))


def test_declared_atom_ambiguous_with_operators() -> None:
    with pytest.raises(LtlSyntaxError, match=r"'GFa' is ambiguous.*quotes.*G F a"):
        parse("GFa", atoms={"a", "GFa"})
    assert parse('"GFa" & G F a', atoms={"a", "GFa"}) == And(ap("GFa"), G(F(a)))


@pytest.mark.parametrize("name", ["U", "R", "X", "G", "true", "xor"])
def test_keyword_named_atom_must_be_quoted(name: str) -> None:
    with pytest.raises(LtlSyntaxError, match=f"'{name}' is a declared region or label"):
        parse(f"F {name}", atoms={name, "a"})
    assert parse(f'F "{name}"', atoms={name, "a"}) == F(ap(name))
