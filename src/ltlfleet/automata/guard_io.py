"""Guards to and from text: HOA labels, Spot-syntax formulas, and DNF conversion.

A :class:`~ltlfleet.automata.buchi.Guard` is a disjunction of cubes over the
automaton's atoms (atom ``i`` is bit ``i``). The file formats write guards as
text, so they need the two directions: :func:`hoa_label` (``[0&!1 | 2]``),
:func:`spot_label` (``a & !b | c``), and :func:`guard_from_formula`, which turns
any propositional :class:`~ltlfleet.logic.Formula` into DNF cubes. The helpers
:func:`is_complete` and :func:`is_deterministic` give the HOA property flags.

>>> from ltlfleet.logic import parse
>>> g = guard_from_formula(parse("a -> b"), ("a", "b"))
>>> hoa_label(g), spot_label(g, ("a", "b"))
('!0 | 1', '!a | b')
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ltlfleet.automata.buchi import Buchi, Cube, Guard
from ltlfleet.automata.letters import _atom_masks
from ltlfleet.logic import Formula, Op, nnf, to_spot
from ltlfleet.logic.printer import quote_atom

_Cube = tuple[int, int]  # (positive mask, negative mask)


def hoa_label(guard: Guard) -> str:
    """The guard as an HOA label expression over atom indices (``t``, ``f``, ``0&!1 | 2``)."""
    if not guard.cubes:
        return "f"
    terms = []
    for c in guard.cubes:
        lits = []
        for i in range(max(c.pos | c.neg, 1).bit_length()):
            if c.pos >> i & 1:
                lits.append(str(i))
            elif c.neg >> i & 1:
                lits.append(f"!{i}")
        terms.append("&".join(lits) if lits else "t")
    return " | ".join(terms)


def spot_label(guard: Guard, atoms: Sequence[str]) -> str:
    """The guard as a propositional formula in Spot syntax over ``atoms`` (``true``, ``a & !b``)."""
    terms = []
    for c in guard.cubes:
        lits = []
        for i, name in enumerate(atoms):
            if c.pos >> i & 1:
                lits.append(quote_atom(name))
            elif c.neg >> i & 1:
                lits.append("!" + quote_atom(name))
        terms.append(" & ".join(lits) if lits else "true")
    return " | ".join(terms) if terms else "false"


def guard_from_formula(f: Formula, atoms: Sequence[str]) -> Guard:
    """DNF cubes of a propositional formula over ``atoms``.

    Raises ``ValueError`` if ``f`` is temporal or mentions an atom not in ``atoms``.
    Contradictory, duplicate and subsumed cubes are dropped; the order of the
    remaining cubes follows the formula.
    """
    if not f.is_propositional():
        raise ValueError(f"a guard must be propositional, got {to_spot(f)}")
    index = {a: i for i, a in enumerate(atoms)}
    unknown = sorted(f.atoms() - index.keys())
    if unknown:
        raise ValueError(f"unknown atom {unknown[0]!r} (atoms: {', '.join(atoms) or 'none'})")
    cubes = _dnf(nnf(f), index)
    return Guard(tuple(Cube(p, n) for p, n in cubes))


def _dnf(f: Formula, index: dict[str, int]) -> list[_Cube]:
    op = f.op
    if op is Op.TRUE:
        return [(0, 0)]
    if op is Op.FALSE:
        return []
    if op is Op.AP:
        return [(1 << index[f.name or ""], 0)]
    if op is Op.NOT:  # in NNF the operand is an atom
        return [(0, 1 << index[f.children[0].name or ""])]
    parts = [_dnf(c, index) for c in f.children]
    acc: list[_Cube] = [] if op is Op.OR else [(0, 0)]
    for p in parts:
        acc = dnf_or(acc, p) if op is Op.OR else dnf_and(acc, p)
    if op in (Op.OR, Op.AND):
        return acc
    raise AssertionError(f"not in NNF: {op}")


def reduce_cubes(cubes: Iterable[_Cube]) -> list[_Cube]:
    """Drop contradictory, duplicate and subsumed cubes, keeping first-seen order."""
    seen: list[_Cube] = []
    for c in cubes:
        if c[0] & c[1] or c in seen:
            continue
        seen.append(c)
    return [
        c
        for c in seen
        if not any(d != c and d[0] & c[0] == d[0] and d[1] & c[1] == d[1] for d in seen)
    ]


def dnf_or(a: list[_Cube], b: list[_Cube]) -> list[_Cube]:
    """Disjunction of two cube lists."""
    return reduce_cubes([*a, *b])


def dnf_and(a: list[_Cube], b: list[_Cube]) -> list[_Cube]:
    """Conjunction of two cube lists (pairwise products)."""
    return reduce_cubes((x[0] | y[0], x[1] | y[1]) for x in a for y in b)


def dnf_not(a: list[_Cube]) -> list[_Cube]:
    """Complement of a cube list, by De Morgan: a conjunction of negated cubes."""
    acc: list[_Cube] = [(0, 0)]
    for p, n in a:
        negated: list[_Cube] = []
        for i in range((p | n).bit_length()):
            if p >> i & 1:
                negated.append((0, 1 << i))
            elif n >> i & 1:
                negated.append((1 << i, 0))
        acc = dnf_and(acc, negated)
    return acc


def _covers(cubes: list[_Cube]) -> bool:
    """Whether the disjunction of ``cubes`` is valid (Shannon expansion on a used variable)."""
    if any(p == 0 and n == 0 for p, n in cubes):
        return True
    if not cubes:
        return False
    used = cubes[0][0] | cubes[0][1]
    bit = used & -used
    pos = [(p & ~bit, n) for p, n in cubes if not n & bit]
    neg = [(p, n & ~bit) for p, n in cubes if not p & bit]
    return _covers(pos) and _covers(neg)


#: Up to this many atoms the property flags are decided on truth tables (letter sets).
_TABLE_ATOMS = 12


_LAST: list[tuple[Buchi, list[list[tuple[int, int]]] | None]] = []  # to_hoa asks twice


def _tables(nba: Buchi) -> list[list[tuple[int, int]]] | None:
    """Per state, ``(dst, letter set)`` of each edge, or None beyond ``_TABLE_ATOMS`` atoms."""
    if _LAST and _LAST[0][0] is nba:
        return _LAST[0][1]
    out = _build_tables(nba)
    _LAST[:] = [(nba, out)]
    return out


def _build_tables(nba: Buchi) -> list[list[tuple[int, int]]] | None:
    n = len(nba.atoms)
    if n > _TABLE_ATOMS:
        return None
    masks = _atom_masks(n)
    full = (1 << (1 << n)) - 1
    known: dict[Cube, int] = {}
    out = []
    for edges in nba.edges:
        row = []
        for e in edges:
            letters = 0
            for c in e.guard.cubes:
                s = known.get(c)
                if s is None:
                    if (c.pos | c.neg) >> n:
                        return None  # a literal on no atom: leave it to the cube test
                    s = full
                    for i in range(n):
                        if c.pos >> i & 1:
                            s &= masks[i]
                        elif c.neg >> i & 1:
                            s &= ~masks[i]
                    known[c] = s
                letters |= s
            row.append((e.dst, letters))
        out.append(row)
    return out


def is_complete(nba: Buchi) -> bool:
    """Every state has a successor on every letter (and there is an initial state)."""
    if not nba.initial:
        return False
    tables = _tables(nba)
    if tables is not None:
        full = (1 << (1 << len(nba.atoms))) - 1
        return all(_union(row) == full for row in tables)
    return all(
        _covers([(c.pos, c.neg) for e in edges for c in e.guard.cubes]) for edges in nba.edges
    )


def _union(row: list[tuple[int, int]]) -> int:
    out = 0
    for _, letters in row:
        out |= letters
    return out


def is_deterministic(nba: Buchi) -> bool:
    """At most one initial state and at most one successor per state and letter."""
    if len(nba.initial) > 1:
        return False
    tables = _tables(nba)
    if tables is not None:
        for row in tables:
            by_dst: dict[int, int] = {}
            for d, letters in row:
                by_dst[d] = by_dst.get(d, 0) | letters
            seen = 0
            for letters in by_dst.values():
                if letters & seen:
                    return False
                seen |= letters
        return True
    for edges in nba.edges:
        items = [(e.dst, c.pos, c.neg) for e in edges for c in e.guard.cubes]
        for i, (d1, p1, n1) in enumerate(items):
            for d2, p2, n2 in items[i + 1 :]:
                if d1 != d2 and not (p1 & n2 or n1 & p2):
                    return False
    return True
