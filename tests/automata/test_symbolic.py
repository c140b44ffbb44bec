"""BDD letter sets (automata.bdd, automata.symbolic) and the symbolic translation path.

The BDD operations are checked against truth tables (the enumerated
``LetterSpace``) on seeded random Boolean functions; the symbolic translation is
cross-checked exactly as the enumerated one (``support.crosscheck``), forced onto the
BDD path for small formulas, and run on formulas with many intertwined atoms.
"""

from __future__ import annotations

import random

import pytest

from ltlfleet.automata import translate
from ltlfleet.automata.bdd import FALSE, TRUE, Bdd
from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.symbolic import SymbolicSpace, as_letters, as_sym
from ltlfleet.automata.translate import SYMBOLIC_LETTERS, alphabet
from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets
from ltlfleet.logic import parse
from support.crosscheck import check, check_exclusive, formula_stream, many_atom_formula

N = 5


def _random_pair(rng: random.Random, depth: int, m: Bdd, sp: LetterSpace) -> tuple[int, int]:
    """A random Boolean function as (BDD node, truth table), built the same way in both."""
    if depth == 0 or rng.random() < 0.2:
        i = rng.randrange(N)
        if rng.random() < 0.5:
            return m.var(i), sp.atom(i)
        return m.var(i, False), sp.natom(i)
    op = rng.choice(["and", "or", "not", "diff"])
    a, ta = _random_pair(rng, depth - 1, m, sp)
    if op == "not":
        return m.not_(a), sp.full & ~ta
    b, tb = _random_pair(rng, depth - 1, m, sp)
    if op == "and":
        return m.and_(a, b), ta & tb
    if op == "or":
        return m.or_(a, b), ta | tb
    return m.diff(a, b), ta & ~tb


def _table(m: Bdd, f: int) -> int:
    return sum(1 << x for x in range(1 << N) if m.evaluate(f, x))


def _cover(m: Bdd, cubes: tuple[tuple[int, int], ...]) -> int:
    node = FALSE
    for p, q in cubes:
        node = m.or_(node, m.cube(p, q))
    return node


def test_bdd_operations_match_truth_tables() -> None:
    rng = random.Random(13)
    m, sp = Bdd(N), LetterSpace(N)
    by_table: dict[int, int] = {}
    for _ in range(400):
        f, table = _random_pair(rng, 4, m, sp)
        assert _table(m, f) == table
        assert m.count(f) == table.bit_count()
        # canonical: one node per function, however it was built
        assert by_table.setdefault(table, f) == f
    assert by_table[0] == FALSE and by_table[sp.full] == TRUE


def test_isop_is_exact_and_irredundant_between_bounds() -> None:
    rng = random.Random(14)
    m, sp = Bdd(N), LetterSpace(N)
    for _ in range(200):
        lower, _ = _random_pair(rng, 4, m, sp)
        extra, _ = _random_pair(rng, 3, m, sp)
        upper = m.or_(lower, extra) if rng.random() < 0.5 else lower
        cubes, node = m.isop(lower, upper)
        assert node == _cover(m, cubes)
        assert m.diff(lower, node) == FALSE and m.diff(node, upper) == FALSE
        for k in range(len(cubes)):  # no cube can go: each covers a letter of `lower`
            rest = _cover(m, cubes[:k] + cubes[k + 1 :])
            assert m.diff(lower, rest) != FALSE


def test_partition_is_the_coarsest_one_the_sets_respect() -> None:
    rng = random.Random(15)
    m, sp = Bdd(N), LetterSpace(N)
    for _ in range(40):
        sets = [_random_pair(rng, 3, m, sp)[0] for _ in range(rng.randint(1, 6))]
        found = m.partition(sets, 1 << N)
        assert found is not None
        union = FALSE
        for b, sig in found:
            assert b != FALSE and m.and_(union, b) == FALSE  # non-empty, disjoint
            union = m.or_(union, b)
            for k, s in enumerate(sets):  # inside sets[k] iff bit k, else outside it
                assert m.and_(b, s) == (b if sig >> k & 1 else FALSE)
        assert union == TRUE
        assert len({sig for _, sig in found}) == len(found)  # coarsest: signatures differ
        assert m.partition(sets, len(found) - 1) is None or len(found) == 1


def test_symbolic_letter_sets_behave_as_integers_do() -> None:
    sp = SymbolicSpace(3, ((0, 1),))  # at most one of atoms 0 and 1
    a, b = as_sym(sp.atom(0)), as_sym(sp.atom(1))
    assert not (a & b) and (a & b) == 0
    cover = 0
    cover |= a  # type: ignore[assignment]  # int 0 | letters, as the tableau does
    assert cover == a and (a & ~0) == a and (a & -1) == a
    assert as_sym(sp.full).bit_count() == 6  # 3 choices in the group times 2 for atom 2
    assert sp.to_cubes(as_letters(a | b)) == ((1, 0), (2, 0))  # outside the care set: free
    with pytest.raises(TypeError):
        _ = a & 5
    with pytest.raises(ValueError, match="two different"):
        _ = a & as_sym(SymbolicSpace(3).atom(0))


def test_alphabet_chooses_bdds_above_the_threshold_instead_of_refusing() -> None:
    f18 = parse(" & ".join(f"GF(a{i} & !b{i}) & G(a{i} -> X b{i % 9 + 1})" for i in range(1, 10)))
    assert alphabet(f18).symbolic  # 2**18 letters: no longer refused up front
    with pytest.raises(BudgetExceededError, match="alphabet_letters"):
        alphabet(f18, symbolic=False)
    small = parse("p1 U p2")
    assert not alphabet(small).symbolic and alphabet(small, symbolic=True).symbolic
    at_threshold = parse(" & ".join(f"F p{i}" for i in range(SYMBOLIC_LETTERS.bit_length() - 1)))
    assert not alphabet(at_threshold).symbolic
    assert alphabet(parse(f"{at_threshold} & F q")).symbolic


def test_symbolic_path_budgets_its_letter_blocks() -> None:
    f = parse("X(p1 & !p2) U X(p3 U (p4 & X(p5 | p6)))")  # products of 2 terms, 13+ blocks
    assert translate(f, symbolic=True, budgets=Budgets(alphabet_letters=16)).num_states == 5
    with pytest.raises(BudgetExceededError, match=r"alphabet_letters.*letter blocks"):
        translate(f, symbolic=True, budgets=Budgets(alphabet_letters=12))


def test_symbolic_path_budgets_the_terms_of_a_tableau_product() -> None:
    f = parse(" & ".join(f"G F p{i}" for i in range(1, 11)) + " & G !p0")  # 2**10 terms
    with pytest.raises(BudgetExceededError, match=r"alphabet_letters.*pairs of terms"):
        translate(f, symbolic=True, budgets=Budgets(alphabet_letters=256))


SEED = 20261217
COUNT, CHUNK = 300, 50
#: Tree sizes up to 15 (the enumerated path's suite draws up to 25) keep the added
#: time small; the benchmark (``benchmarks/crosscheck.py --symbolic``) draws up to 30.
FORMULAS = formula_stream(SEED, COUNT, max_size=15)


@pytest.mark.parametrize("start", range(0, COUNT, CHUNK))
def test_forced_symbolic_cross_check(start: int) -> None:
    failures = []
    for i in range(start, start + CHUNK):
        f = FORMULAS[i]
        found = check(f, words=4, seed=i, symbolic=True)
        if found is None and i % 5 == 0 and len(f.atoms()) >= 2:
            found = check_exclusive(f, sorted(f.atoms())[:3], words=8, seed=i, symbolic=True)
        if found is not None:
            failures.append(f"#{i} {f}: {found.reason}")
    assert not failures, failures


def test_many_intertwined_atoms_are_translated_exactly() -> None:
    """20-atom formulas (2**20 letters, over the enumerated path's budget), cross-checked."""
    rng = random.Random(5)
    for i in range(20):
        f = many_atom_formula(rng)
        assert len(f.atoms()) == 20 and alphabet(f).symbolic
        found = check(f, words=30, seed=i)
        assert found is None, f"{f}: {found.reason}"
