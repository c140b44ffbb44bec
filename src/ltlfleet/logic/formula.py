"""The LTL syntax tree: immutable, hash-consed nodes.

Every distinct formula exists once per process, so ``is`` and ``==`` agree and
hashing is O(1). Construct nodes only through the functions below; they flatten
nested ``And``/``Or``, drop duplicate operands and order operands canonically, so
``And(a, And(b, a))`` and ``And(b, a)`` are the same node. They do no other
rewriting: constant folding and the temporal laws live in :mod:`ltlfleet.logic.simplify`.
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Iterator
from typing import Any, ClassVar

from ltlfleet.logic.ops import BINARY, NARY, TEMPORAL, UNARY, Op

__all__ = [
    "BINARY",
    "FALSE",
    "NARY",
    "TEMPORAL",
    "TRUE",
    "UNARY",
    "And",
    "Equiv",
    "F",
    "Formula",
    "G",
    "Implies",
    "M",
    "Not",
    "Op",
    "Or",
    "R",
    "U",
    "W",
    "X",
    "Xor",
    "ap",
]


def _stable_hash(op: Op, children: tuple[Formula, ...], name: str | None) -> int:
    """A node's hash, the same in every process.

    Sets of formulas are iterated in the translator, so their order (hence which of
    several equally small automata comes out) follows the hashes; ``hash(None)`` (an
    address in CPython 3.11) and string hashes (``PYTHONHASHSEED``) differ from one
    process to the next, integers and tuples of integers do not.
    """
    label = zlib.crc32(f"{op.value}:{name or ''}".encode())
    return hash((label, *(c._hash for c in children)))


class Formula:
    """One LTL node. Compare with ``==`` (identity) and use as a dict key freely."""

    __slots__ = ("__weakref__", "_hash", "children", "key", "name", "op")
    _table: ClassVar[dict[tuple[Any, ...], Formula]] = {}

    op: Op
    children: tuple[Formula, ...]
    name: str | None
    key: str
    _hash: int

    def __new__(
        cls, op: Op, children: tuple[Formula, ...] = (), name: str | None = None
    ) -> Formula:
        ident = (op, children, name)
        node = cls._table.get(ident)
        if node is None:
            node = object.__new__(cls)
            object.__setattr__(node, "op", op)
            object.__setattr__(node, "children", children)
            object.__setattr__(node, "name", name)
            object.__setattr__(node, "key", _canonical_key(op, children, name))
            object.__setattr__(node, "_hash", _stable_hash(op, children, name))
            cls._table[ident] = node
        return node

    def __setattr__(self, attr: str, value: object) -> None:
        raise AttributeError("Formula is immutable")

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return self is other

    def __reduce__(self) -> tuple[Any, ...]:
        return (Formula, (self.op, self.children, self.name))

    def __repr__(self) -> str:
        return f"Formula({self.key})"

    def __str__(self) -> str:
        from ltlfleet.logic.printer import to_spot  # printer depends on this module

        return to_spot(self)

    @property
    def left(self) -> Formula:
        return self.children[0]

    @property
    def right(self) -> Formula:
        return self.children[-1]

    def is_propositional(self) -> bool:
        """True when no temporal operator occurs in the formula."""
        return self.op not in TEMPORAL and all(c.is_propositional() for c in self.children)

    def subformulas(self) -> Iterator[Formula]:
        """Every distinct subformula, children before parents."""
        seen: set[Formula] = set()
        stack: list[tuple[Formula, bool]] = [(self, False)]
        while stack:
            node, expanded = stack.pop()
            if expanded:
                yield node
                continue
            if node in seen:
                continue
            seen.add(node)
            stack.append((node, True))
            stack.extend((c, False) for c in node.children)

    def atoms(self) -> frozenset[str]:
        """The atomic propositions that occur in the formula."""
        return frozenset(f.name for f in self.subformulas() if f.op is Op.AP and f.name)

    def size(self) -> int:
        """Number of distinct subformulas (the DAG size)."""
        return sum(1 for _ in self.subformulas())


def _canonical_key(op: Op, children: tuple[Formula, ...], name: str | None) -> str:
    if op is Op.AP:
        return f'"{name}"'
    if not children:
        return str(op.value)
    return f"{op.value}(" + ",".join(c.key for c in children) + ")"


TRUE = Formula(Op.TRUE)
FALSE = Formula(Op.FALSE)


def ap(name: str) -> Formula:
    """An atomic proposition."""
    if not name:
        raise ValueError("an atomic proposition needs a non-empty name")
    return Formula(Op.AP, (), name)


def _nary(op: Op, operands: Iterable[Formula]) -> Formula:
    flat: dict[Formula, None] = {}
    for f in operands:
        for g in f.children if f.op is op else (f,):
            flat[g] = None
    if not flat:
        return TRUE if op is Op.AND else FALSE
    if len(flat) == 1:
        return next(iter(flat))
    return Formula(op, tuple(sorted(flat, key=_operand_order)))


def _operand_order(f: Formula) -> tuple[int, str, int]:
    """Literals first, by atom name, each atom before its negation; then by canonical key."""
    if f.op is Op.AP:
        return (0, f.name or "", 0)
    if f.op is Op.NOT and f.left.op is Op.AP:
        return (0, f.left.name or "", 1)
    return (1, f.key, 0)


def And(*operands: Formula) -> Formula:
    """Conjunction; ``And()`` is true."""
    return _nary(Op.AND, operands)


def Or(*operands: Formula) -> Formula:
    """Disjunction; ``Or()`` is false."""
    return _nary(Op.OR, operands)


def Not(f: Formula) -> Formula:
    return Formula(Op.NOT, (f,))


def Implies(a: Formula, b: Formula) -> Formula:
    return Formula(Op.IMPLIES, (a, b))


def Equiv(a: Formula, b: Formula) -> Formula:
    return Formula(Op.EQUIV, (a, b))


def Xor(a: Formula, b: Formula) -> Formula:
    return Formula(Op.XOR, (a, b))


def X(f: Formula) -> Formula:
    return Formula(Op.X, (f,))


def F(f: Formula) -> Formula:
    return Formula(Op.F, (f,))


def G(f: Formula) -> Formula:
    return Formula(Op.G, (f,))


def U(a: Formula, b: Formula) -> Formula:
    return Formula(Op.U, (a, b))


def R(a: Formula, b: Formula) -> Formula:
    return Formula(Op.R, (a, b))


def W(a: Formula, b: Formula) -> Formula:
    return Formula(Op.W, (a, b))


def M(a: Formula, b: Formula) -> Formula:
    return Formula(Op.M, (a, b))
