"""An ltlcross-style self-check of the translator, with a randltl-style generator.

For a formula ``f`` the check translates ``f`` and ``!f``, each with and without the
formula simplifier (four automata), and then

* every product of an automaton of ``f`` with one of ``!f`` must be empty (no word
  satisfies both), decided exactly on the product graph;
* on seeded random lasso words every automaton must agree with the exact lasso
  evaluator of :mod:`support.lasso` (so the automata with and without the simplifier
  accept the same words).

:func:`random_formula` draws trees in the style of Spot's ``randltl``: a tree size is
drawn, then operators with fixed priorities split it (weighted toward nested
``U``/``R``/``X``). :func:`shrink` minimises a failing formula greedily (replace a node
by a child, by ``true``/``false``, or drop an operand) while the check still fails;
the minimised failures are kept as regression tests in
``tests/automata/test_crosscheck.py``.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ltlfleet.automata import Buchi, translate
from ltlfleet.logic import (
    FALSE,
    TRUE,
    And,
    Equiv,
    F,
    Formula,
    G,
    Implies,
    M,
    Not,
    Op,
    Or,
    R,
    U,
    W,
    X,
    Xor,
    ap,
)
from support.lasso import Letter, _sccs, accepts, holds

Build = Callable[[tuple[Formula, ...]], Formula]

#: (arity, priority, constructor); priorities in the style of randltl's, U/R/X boosted.
OPERATORS: tuple[tuple[int, int, Build], ...] = (
    (1, 1, lambda c: Not(c[0])),
    (1, 3, lambda c: X(c[0])),
    (1, 1, lambda c: F(c[0])),
    (1, 1, lambda c: G(c[0])),
    (2, 1, lambda c: And(*c)),
    (2, 1, lambda c: Or(*c)),
    (2, 1, lambda c: Implies(*c)),
    (2, 1, lambda c: Equiv(*c)),
    (2, 1, lambda c: Xor(*c)),
    (2, 3, lambda c: U(*c)),
    (2, 3, lambda c: R(*c)),
    (2, 1, lambda c: W(*c)),
    (2, 1, lambda c: M(*c)),
)
_UNARY = [(w, b) for a, w, b in OPERATORS if a == 1]
_ANY = [(a, w, b) for a, w, b in OPERATORS]


def random_formula(rng: random.Random, atoms: Sequence[str], size: int) -> Formula:
    """A random formula with ``size`` nodes (randltl's tree-size model) over ``atoms``."""
    if size <= 1:
        r = rng.random()
        if r < 0.04:
            return TRUE
        if r < 0.08:
            return FALSE
        return ap(rng.choice(list(atoms)))
    if size == 2:
        ws, bs = zip(*_UNARY, strict=True)
        build = rng.choices(bs, weights=ws)[0]
        return build((random_formula(rng, atoms, 1),))
    arity, _, build = rng.choices(_ANY, weights=[w for _, w, _ in _ANY])[0]
    if arity == 1:
        return build((random_formula(rng, atoms, size - 1),))
    left = rng.randint(1, size - 2)
    return build((random_formula(rng, atoms, left), random_formula(rng, atoms, size - 1 - left)))


def formula_stream(seed: int, count: int, *, max_size: int = 30) -> list[Formula]:
    """``count`` seeded random formulas: tree sizes 1..max_size, 3 to 6 atoms each."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        atoms = [f"p{i}" for i in range(rng.randint(3, 6))]
        out.append(random_formula(rng, atoms, rng.randint(1, max_size)))
    return out


def many_atom_formula(
    rng: random.Random, *, slots: int = 4, atoms_per_slot: int = 5, skeleton_size: int = 8
) -> Formula:
    """A random temporal skeleton over ``slots`` places, each a random Boolean formula.

    Slot ``j`` reads atoms ``p(j*k) .. p(j*k+k-1)`` (``k = atoms_per_slot``) and the first
    atom of slot ``j+1``, each once, under random ``&``/``|`` and negations, so all
    ``slots * k`` atoms occur and no slot is a block of its own atoms (the abstraction of
    :mod:`ltlfleet.automata.abstract` does not apply). The alphabet is ``2**(slots*k)``
    letters while the automaton is that of the small skeleton.
    """
    names = [f"s{j}" for j in range(slots)]
    while True:
        skeleton = random_formula(rng, names, skeleton_size)
        if skeleton.atoms() == set(names):
            break
    props = {}
    for j in range(slots):
        local = [f"p{j * atoms_per_slot + i}" for i in range(atoms_per_slot)]
        local.append(f"p{(j + 1) % slots * atoms_per_slot}")
        rng.shuffle(local)
        leaves = [ap(a) if rng.random() < 0.6 else Not(ap(a)) for a in local]
        while len(leaves) > 1:
            k = rng.randrange(len(leaves) - 1)
            pair = (leaves[k], leaves[k + 1])
            leaves[k : k + 2] = [And(*pair) if rng.random() < 0.5 else Or(*pair)]
        props[names[j]] = leaves[0]
    return _substitute(skeleton, props)


def _substitute(f: Formula, table: dict[str, Formula]) -> Formula:
    if f.op is Op.AP:
        return table.get(f.name or "", f)
    if not f.children:
        return f
    return Formula(f.op, tuple(_substitute(c, table) for c in f.children), f.name)


# -- product emptiness ----------------------------------------------------------------


def _cubes(nba: Buchi, index: dict[str, int]) -> list[list[list[tuple[int, int]]]]:
    """Per state and edge, the guard's cubes re-indexed over a common atom list."""

    def remap(mask: int) -> int:
        out = 0
        for i, a in enumerate(nba.atoms):
            if mask >> i & 1:
                out |= 1 << index[a]
        return out

    return [[[(remap(c.pos), remap(c.neg)) for c in e.guard.cubes] for e in es] for es in nba.edges]


def _compatible(g1: list[tuple[int, int]], g2: list[tuple[int, int]]) -> bool:
    return any(not (p1 & n2 or p2 & n1) for p1, n1 in g1 for p2, n2 in g2)


def intersection_empty(a: Buchi, b: Buchi) -> bool:
    """Whether no word is accepted by both ``a`` and ``b`` (exact).

    The product graph has an edge when two guards share a letter; the intersection is
    non-empty iff some reachable non-trivial SCC holds an accepting state of ``a`` and
    one of ``b`` (each edge may read its own letter).
    """
    atoms = sorted(set(a.atoms) | set(b.atoms))
    index = {x: i for i, x in enumerate(atoms)}
    ca, cb = _cubes(a, index), _cubes(b, index)
    succ: dict[tuple[int, int], list[tuple[int, int]]] = {}
    stack = [(p, q) for p in a.initial for q in b.initial]
    seen = set(stack)
    while stack:
        p, q = node = stack.pop()
        out = []
        for i, ea in enumerate(a.edges[p]):
            for j, eb in enumerate(b.edges[q]):
                if _compatible(ca[p][i], cb[q][j]):
                    nxt = (ea.dst, eb.dst)
                    out.append(nxt)
                    if nxt not in seen:
                        seen.add(nxt)
                        stack.append(nxt)
        succ[node] = out
    starts = [(p, q) for p in a.initial for q in b.initial]
    for scc in _sccs(starts, lambda node: succ[node]):
        if len(scc) == 1:
            (only,) = scc
            if only not in succ[only]:
                continue
        if any(p in a.accepting for p, _ in scc) and any(q in b.accepting for _, q in scc):
            return False
    return True


# -- the check --------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Failure:
    """What the check found wrong about one formula."""

    formula: Formula
    reason: str


def random_word(rng: random.Random, atoms: Sequence[str]) -> tuple[list[Letter], list[Letter]]:
    """A random lasso ``u v^ω``: prefix of 0..4 letters, loop of 1..4."""

    def letter() -> Letter:
        return frozenset(a for a in atoms if rng.random() < 0.5)

    return [letter() for _ in range(rng.randint(0, 4))], [
        letter() for _ in range(rng.randint(1, 4))
    ]


def check_exclusive(
    f: Formula,
    group: Sequence[str],
    *,
    words: int = 20,
    seed: int = 0,
    symbolic: bool | None = None,
) -> Failure | None:
    """``translate(f, exclusive=[group])`` against the lasso evaluator on words where at
    most one atom of ``group`` holds at a time."""
    nba = translate(f, exclusive=[list(group)], symbolic=symbolic)
    rng = random.Random(seed)
    atoms = sorted(f.atoms() | set(group))
    for _ in range(words):
        prefix, loop = random_word(rng, atoms)
        prefix, loop = (
            [_one_of(rng, x, group) for x in prefix],
            [_one_of(rng, x, group) for x in loop],
        )
        if accepts(nba, prefix, loop) != holds(f, prefix, loop):
            word = f"{[sorted(x) for x in prefix]} cycle {[sorted(x) for x in loop]}"
            return Failure(f, f"exclusive {list(group)}: wrong on {word}")
    return None


def _one_of(rng: random.Random, letter: Letter, group: Sequence[str]) -> Letter:
    """``letter`` with at most one atom of ``group`` kept."""
    inside = sorted(letter.intersection(group))
    keep = {rng.choice(inside)} if inside and rng.random() < 0.8 else set()
    return frozenset((letter - set(group)) | keep)


def check(
    f: Formula, *, words: int = 20, seed: int = 0, symbolic: bool | None = None
) -> Failure | None:
    """Cross-check the translations of ``f``; None when all agree (see the module doc).

    ``symbolic`` is passed to :func:`translate` (True: BDD letter sets whatever the
    number of atoms).
    """
    nf = Not(f)
    auts = {
        "f": translate(f, symbolic=symbolic),
        "f(nosimp)": translate(f, simplify=False, symbolic=symbolic),
        "!f": translate(nf, symbolic=symbolic),
        "!f(nosimp)": translate(nf, simplify=False, symbolic=symbolic),
    }
    for pos in ("f", "f(nosimp)"):
        for neg in ("!f", "!f(nosimp)"):
            if not intersection_empty(auts[pos], auts[neg]):
                return Failure(f, f"product of {pos} and {neg} is not empty")
    rng = random.Random(seed)
    atoms = sorted(f.atoms()) or ["p0"]
    for _ in range(words):
        prefix, loop = random_word(rng, atoms)
        truth = holds(f, prefix, loop)
        for name, nba in auts.items():
            want = truth if name.startswith("f") else not truth
            if accepts(nba, prefix, loop) != want:
                word = f"{[sorted(x) for x in prefix]} cycle {[sorted(x) for x in loop]}"
                return Failure(f, f"{name} {'rejects' if want else 'accepts'} {word}")
    return None


# -- shrinking ---------------------------------------------------------------------------


def _rebuild(f: Formula, kids: tuple[Formula, ...]) -> Formula:
    op = f.op
    if op is Op.AND:
        return And(*kids)
    if op is Op.OR:
        return Or(*kids)
    for arity, _, build in OPERATORS:
        probe = build(tuple(ap("_") for _ in range(arity)))
        if probe.op is op and arity == len(kids):
            return build(kids)
    raise AssertionError(f"cannot rebuild {op}")  # pragma: no cover


def _candidates(f: Formula) -> list[Formula]:
    """Formulas one step simpler than ``f``: a child, a constant, or a child shrunk."""
    out: list[Formula] = list(f.children)
    if f.op not in (Op.TRUE, Op.FALSE):
        out += [TRUE, FALSE]
    if f.op in (Op.AND, Op.OR) and len(f.children) > 2:
        for i in range(len(f.children)):
            out.append(_rebuild(f, f.children[:i] + f.children[i + 1 :]))
    for i, c in enumerate(f.children):
        for smaller in _candidates(c):
            out.append(_rebuild(f, (*f.children[:i], smaller, *f.children[i + 1:])))
    return out


def shrink(f: Formula, fails: Callable[[Formula], bool]) -> Formula:
    """A locally minimal formula (by size) for which ``fails`` still holds."""
    current = f
    improved = True
    while improved:
        improved = False
        for g in sorted(set(_candidates(current)), key=lambda h: (h.size(), h.key)):
            if g.size() < current.size() and fails(g):
                current = g
                improved = True
                break
    return current
