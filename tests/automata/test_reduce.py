"""Letter sets, degeneralization and simulation reductions preserve languages.

Random small TGBAs are checked on random lasso words against a direct decision
procedure for generalized Büchi acceptance written here (product with the lasso,
then an SCC that is reachable and carries every acceptance mark on its edges).
"""

from __future__ import annotations

import importlib

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlfleet.automata.degeneralize import degeneralize
from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.reduce import reduce_simulation, simulation
from ltlfleet.automata.tgba import Tgba, compress, letter_blocks, prune_useless, sccs, unpack

N_ATOMS = 2
SPACE = LetterSpace(N_ATOMS)
Word = tuple[list[int], list[int]]  # letters as integers 0 .. 2**N_ATOMS - 1


def accepts_tgba(aut: Tgba, prefix: list[int], loop: list[int]) -> bool:
    """Exact generalized Büchi acceptance of ``prefix . loop^omega``."""
    word = prefix + loop
    n = len(word)

    def nxt(i: int) -> int:
        return i + 1 if i + 1 < n else len(prefix)

    nodes: dict[tuple[int, int], int] = {}
    order: list[tuple[int, int]] = []
    succ: list[list[tuple[int, int]]] = []  # (node, marks)
    todo = [(aut.initial, 0)]
    nodes[todo[0]] = 0
    order.append(todo[0])
    while todo:
        q, i = todo.pop()
        out = []
        for letters, marks, d in aut.edges[q]:
            if letters >> word[i] & 1:
                key = (d, nxt(i))
                if key not in nodes:
                    nodes[key] = len(order)
                    order.append(key)
                    todo.append(key)
                out.append((nodes[key], marks))
        while len(succ) <= nodes[(q, i)]:
            succ.append([])
        succ[nodes[(q, i)]] = out
    while len(succ) < len(order):
        succ.append([])
    comp = sccs(len(order), [[d for d, _ in es] for es in succ])
    seen: dict[int, int] = {}
    for v, es in enumerate(succ):
        for d, marks in es:
            if comp[d] == comp[v]:
                seen[comp[v]] = seen.get(comp[v], 0) | marks | (1 << 30)
    need = aut.all_sets | (1 << 30)
    return any(m & need == need for m in seen.values())


@st.composite
def tgbas(draw: st.DrawFn, state_based: bool = False) -> Tgba:
    n = draw(st.integers(1, 4))
    k = 1 if state_based else draw(st.integers(0, 2))
    acc = frozenset(draw(st.sets(st.integers(0, n - 1)))) if state_based else frozenset()
    edges = []
    for q in range(n):
        es = []
        for _ in range(draw(st.integers(0, 3))):
            letters = draw(st.integers(1, SPACE.full))
            marks = (1 if q in acc else 0) if state_based else draw(st.integers(0, (1 << k) - 1))
            es.append((letters, marks, draw(st.integers(0, n - 1))))
        edges.append(tuple(es))
    return Tgba(N_ATOMS, k, 0, tuple(edges), state_based, acc)


words = st.tuples(
    st.lists(st.integers(0, SPACE.full.bit_length() - 1), max_size=3),
    st.lists(st.integers(0, SPACE.full.bit_length() - 1), min_size=1, max_size=4),
)


@settings(max_examples=300, deadline=None)
@given(tgbas(), st.lists(words, min_size=6, max_size=6))
def test_degeneralize_preserves_language(aut: Tgba, ws: list[Word]) -> None:
    for entry in ("top", "advance", "zero"):
        ba = degeneralize(aut, entry=entry)
        assert ba.state_based and ba.num_sets == 1
        for q, es in enumerate(ba.edges):
            assert all(m == (1 if q in ba.accepting else 0) for _, m, _ in es)
        for prefix, loop in ws:
            assert accepts_tgba(ba, prefix, loop) == accepts_tgba(aut, prefix, loop)


@settings(max_examples=300, deadline=None)
@given(tgbas(), st.lists(words, min_size=6, max_size=6))
def test_prune_and_simulation_preserve_language(aut: Tgba, ws: list[Word]) -> None:
    pruned = prune_useless(aut)
    reduced = reduce_simulation(pruned)
    assert reduced.num_states <= max(pruned.num_states, 1)
    for prefix, loop in ws:
        want = accepts_tgba(aut, prefix, loop)
        assert accepts_tgba(pruned, prefix, loop) == want
        assert accepts_tgba(reduced, prefix, loop) == want


@settings(max_examples=200, deadline=None)
@given(tgbas(state_based=True), st.lists(words, min_size=6, max_size=6))
def test_state_based_simulation_preserves_language(aut: Tgba, ws: list[Word]) -> None:
    reduced = reduce_simulation(prune_useless(aut))
    for prefix, loop in ws:
        assert accepts_tgba(reduced, prefix, loop) == accepts_tgba(aut, prefix, loop)


@settings(max_examples=200, deadline=None)
@given(st.lists(tgbas(), min_size=1, max_size=3))
def test_letter_blocks_compress_exactly(auts: list[Tgba]) -> None:
    blocks = letter_blocks(auts, 1 << 10)
    assert blocks is not None
    union = 0
    for b in blocks:
        assert b and not union & b  # a partition of the letters
        union |= b
    assert union == SPACE.full
    for aut in auts:
        packed = compress(aut, blocks)
        for es, ps in zip(aut.edges, packed.edges, strict=True):
            assert [(unpack(lt, blocks), m, d) for lt, m, d in ps] == list(es)


def test_simulation_is_reflexive_and_merges_copies() -> None:
    a = SPACE.atom(0)
    # states 0 and 1 are identical accepting a-loops reachable from each other
    aut = Tgba(N_ATOMS, 1, 0, (((a, 1, 1),), ((a, 1, 0),)))
    rel = simulation(aut)
    assert rel is not None
    assert all(rel[q] >> q & 1 for q in range(2))
    assert reduce_simulation(aut).num_states == 1


def test_little_brother_edge_removed() -> None:
    a = SPACE.atom(0)
    full = SPACE.full
    # 0 --a--> 1 (a-loop) and 0 --a--> 2 (true-loop): 2 simulates 1, so the edge to 1 goes
    aut = Tgba(N_ATOMS, 1, 0, (((a, 1, 1), (a, 1, 2)), ((a, 1, 1),), ((full, 1, 2),)))
    red = reduce_simulation(aut)
    assert red.num_states == 2
    assert sum(len(es) for es in red.edges) == 2


def test_prune_useless_drops_dead_ends() -> None:
    full = SPACE.full
    # 0 -> 1 (no accepting cycle), 0 -> 0 accepting loop
    aut = Tgba(N_ATOMS, 1, 0, (((full, 1, 0), (full, 0, 1)), ((full, 0, 1),)))
    assert prune_useless(aut).num_states == 1


def test_degeneralize_gf_a_and_gf_b() -> None:
    a, b = SPACE.atom(0), SPACE.atom(1)
    na, nb = SPACE.natom(0), SPACE.natom(1)
    edges = ((a & b, 3, 0), (a & nb, 1, 0), (na & b, 2, 0), (na & nb, 0, 0))
    aut = Tgba(N_ATOMS, 2, 0, (edges,))
    assert reduce_simulation(prune_useless(degeneralize(aut))).num_states == 3


def _space_and_set(n: int) -> st.SearchStrategy[tuple[int, int]]:
    return st.tuples(st.just(n), st.integers(0, (1 << (1 << n)) - 1))


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 4).flatmap(_space_and_set))
def test_to_cubes_is_exact_and_irredundant(arg: tuple[int, int]) -> None:
    n, s = arg
    sp = LetterSpace(n)
    cubes = sp.to_cubes(s)
    sets = [sp.cube(p, q) for p, q in cubes]
    union = 0
    for c in sets:
        assert c & ~s == 0
        union |= c
    assert union == s
    for i in range(len(sets)):  # no cube is covered by the others
        others = 0
        for j, c in enumerate(sets):
            if j != i:
                others |= c
        assert sets[i] & ~others


def test_single_cube_shortcut() -> None:
    sp = LetterSpace(3)
    assert sp.to_cubes(sp.atom(0) & sp.natom(2)) == ((1, 4),)
    assert sp.to_cubes(sp.full) == ((0, 0),)
    assert sp.to_cubes(0) == ()


def _largest_simulation_naive(aut: Tgba) -> list[int]:
    """Direct simulation by plain fixpoint iteration, letter by letter (for the test)."""
    n = aut.num_states
    letters = range(SPACE.full.bit_length())
    acc = aut.accepting if aut.state_based else frozenset()
    rel = {(q, r) for q in range(n) for r in range(n) if q not in acc or r in acc}

    def ok(q: int, r: int) -> bool:
        return all(
            any(l2 >> a & 1 and m & ~m2 == 0 and (d, d2) in rel for l2, m2, d2 in aut.edges[r])
            for lt, m, d in aut.edges[q]
            for a in letters
            if lt >> a & 1
        )

    while True:
        keep = {(q, r) for q, r in rel if ok(q, r)}
        if keep == rel:
            break
        rel = keep
    return [sum(1 << r for r in range(n) if (q, r) in rel) for q in range(n)]


@st.composite
def larger_tgbas(draw: st.DrawFn) -> Tgba:
    n = draw(st.integers(2, 8))
    k = draw(st.integers(0, 2))
    edges = tuple(
        tuple(
            (
                draw(st.integers(1, SPACE.full)),
                draw(st.integers(0, (1 << k) - 1)),
                draw(st.integers(0, n - 1)),
            )
            for _ in range(draw(st.integers(0, 3)))
        )
        for _ in range(n)
    )
    return Tgba(N_ATOMS, k, 0, edges)


@settings(max_examples=200, deadline=None)
@given(larger_tgbas())
def test_scc_ordered_refinement_finds_the_largest_simulation(aut: Tgba) -> None:
    assert simulation(aut) == _largest_simulation_naive(aut)


@settings(max_examples=100, deadline=None)
@given(larger_tgbas())
def test_row_refinement_finds_the_largest_simulation(aut: Tgba) -> None:
    reduce = importlib.import_module("ltlfleet.automata.reduce")
    old, reduce.ROWS_STATES = reduce.ROWS_STATES, 0  # every automaton a row at a time
    try:
        assert simulation(aut) == _largest_simulation_naive(aut)
    finally:
        reduce.ROWS_STATES = old
