"""Letter sets as BDDs, for alphabets too large to enumerate.

:class:`~ltlfleet.automata.letters.LetterSpace` packs a letter set into an integer of
``2**n`` bits (one bit per letter), which is fast for a few atoms and impossible for
twenty. :class:`SymbolicSpace` offers the same interface (``full``, ``atom``,
``natom``, ``to_guard``) with letter sets that are ROBDD nodes
(:mod:`ltlfleet.automata.bdd`), wrapped in :class:`SymLetters` values that implement
exactly the integer operators the tableau applies to letter sets (``&``, ``|``,
``~`` inside ``a & ~b``, truth value, ``==``, ``hash`` and ``bit_count``). The tableau's
code therefore serves both representations unchanged; it is typed for ``int`` and
this module is the one place that casts (see :func:`as_letters`).

After the tableau, :meth:`SymbolicSpace.blocks` partitions the letters into the
blocks that no edge guard tells apart (their number follows the automaton, not
``2**n``), and the reductions run on integer bit sets over blocks, as the
enumerated path does for nine atoms or more.

Exclusive groups are a *care set*: ``full`` is the set of letters with at most one
atom of each group true, every letter set stays inside it, and guards are written
back with the other letters as don't-cares (so ``R1`` rather than ``R1 & !R2 & ...``).

>>> sp = SymbolicSpace(3)
>>> a, b = as_sym(sp.atom(0)), as_sym(sp.atom(1))
>>> sp.to_cubes(as_letters(a | b)), (a & ~b).bit_count()
(((1, 0), (2, 0)), 2)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import cast

from ltlfleet.automata.bdd import FALSE, TRUE, Bdd
from ltlfleet.automata.buchi import Cube, Guard
from ltlfleet.automata.tgba import Tgba
from ltlfleet.limits import Budgets, check


@dataclass(frozen=True, slots=True, eq=False)
class SymLetters:
    """A letter set: node ``node`` of the manager ``bdd``.

    The integer ``0`` stands for the empty set and ``-1`` (``~0``) for all letters,
    as in the enumerated representation, so ``cover = 0; cover |= lt`` and
    ``lt & ~cover`` work as they do on integers.
    """

    bdd: Bdd
    node: int

    def _node_of(self, other: object) -> int:
        if isinstance(other, SymLetters):
            if other.bdd is not self.bdd:
                raise ValueError("letter sets of two different symbolic spaces")
            return other.node
        if other == 0:
            return FALSE
        if other == -1:
            return TRUE
        raise TypeError(f"cannot combine a symbolic letter set with {other!r}")

    def __and__(self, other: object) -> SymLetters:
        return SymLetters(self.bdd, self.bdd.and_(self.node, self._node_of(other)))

    __rand__ = __and__

    def __or__(self, other: object) -> SymLetters:
        return SymLetters(self.bdd, self.bdd.or_(self.node, self._node_of(other)))

    __ror__ = __or__

    def __invert__(self) -> SymLetters:
        return SymLetters(self.bdd, self.bdd.not_(self.node))

    def __bool__(self) -> bool:
        return self.node != FALSE

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SymLetters) or other in (0, -1):
            return self.node == self._node_of(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self.node)

    def bit_count(self) -> int:
        """The number of letters in the set (as ``int.bit_count`` of a truth table)."""
        return self.bdd.count(self.node)


def as_letters(s: SymLetters) -> int:
    """``s`` typed as the translator's letter-set type (an ``int`` on the enumerated path).

    The cast is the seam between the two representations: code that only applies
    the operators :class:`SymLetters` implements runs on either.
    """
    return cast(int, s)


def as_sym(letters: int) -> SymLetters:
    """A letter set of a symbolic space back as :class:`SymLetters` (checked)."""
    obj: object = letters
    if not isinstance(obj, SymLetters):
        raise TypeError(f"expected a symbolic letter set, got {type(obj).__name__}")
    return obj


class SymbolicSpace:
    """The letters over ``n`` atoms as BDDs, optionally restricted by exclusive groups."""

    __slots__ = ("_blocks", "_groups", "_known", "bdd", "care", "full", "letters", "n")

    def __init__(self, n: int, groups: tuple[tuple[int, ...], ...] = ()) -> None:
        self.n = n
        self.bdd = Bdd(n)
        self._groups = tuple(g for g in groups if len(g) >= 2)
        self.letters: tuple[int, ...] | None = None  # never enumerated
        care = TRUE
        for g in self._groups:
            care = self.bdd.and_(care, self._at_most_one(g))
        self.care = care
        self.full = self.wrap(care)
        # the last compression's blocks and the guards it packed (block set -> node)
        self._blocks: tuple[int, ...] = ()
        self._known: dict[int, int] = {}

    def _at_most_one(self, group: tuple[int, ...]) -> int:
        m = self.bdd
        none = m.cube(0, sum(1 << i for i in group))
        out = none
        for i in group:
            out = m.or_(out, m.cube(1 << i, sum(1 << j for j in group if j != i)))
        return out

    def wrap(self, node: int) -> int:
        """The node as a letter set (see :func:`as_letters`)."""
        return as_letters(SymLetters(self.bdd, node))

    def atom(self, i: int) -> int:
        """Letters in which atom ``i`` is true."""
        return self.wrap(self.bdd.and_(self.care, self.bdd.var(i)))

    def natom(self, i: int) -> int:
        """Letters in which atom ``i`` is false."""
        return self.wrap(self.bdd.and_(self.care, self.bdd.var(i, False)))

    def cube(self, pos: int, neg: int) -> int:
        """Letters satisfying a cube given as bit masks of atoms."""
        return self.wrap(self.bdd.and_(self.care, self.bdd.cube(pos, neg)))

    def letters_of(self, guard: Guard) -> int:
        """The letter set of a :class:`Guard`."""
        node = FALSE
        for c in guard.cubes:
            node = self.bdd.or_(node, self.bdd.cube(c.pos, c.neg))
        return self.wrap(self.bdd.and_(self.care, node))

    def to_cubes(self, s: int) -> tuple[tuple[int, int], ...]:
        """An irredundant disjunction of cubes ``(pos, neg)`` exact on the care letters."""
        node = as_sym(s).node
        upper = self.bdd.or_(node, self.bdd.not_(self.care))
        cubes, _ = self.bdd.isop(node, upper)
        return tuple(sorted(cubes, key=lambda c: (bin(c[0] | c[1]).count("1"), c)))

    def to_guard(self, s: int) -> Guard:
        """The letter set as a :class:`Guard` (DNF of bit-mask cubes)."""
        return Guard(tuple(Cube(p, n) for p, n in self.to_cubes(s)))

    def blocks(self, auts: list[Tgba], limit: int) -> tuple[tuple[int, ...], dict[int, int]] | None:
        """The letter blocks of ``auts``' guards and each guard's set of blocks.

        Returns ``(blocks, packed)``: ``blocks[j]`` is a BDD node, and ``packed[g]``
        the block set (bit ``j`` for ``blocks[j]``) of every guard node ``g`` of the
        automata. Blocks outside the care set are dropped. None beyond ``limit`` blocks.
        """
        guards = {self.care: None}
        for aut in auts:
            for es in aut.edges:
                for lt, _, _ in es:
                    guards[as_sym(lt).node] = None
        sets = list(guards)
        found = self.bdd.partition(sets, limit + 1)
        if found is None:
            return None
        kept = [(b, sig) for b, sig in found if sig & 1]  # inside the care set
        if len(kept) > limit:
            return None
        packed = dict.fromkeys(sets, 0)
        for j, (_, sig) in enumerate(kept):
            while sig:
                low = sig & -sig
                packed[sets[low.bit_length() - 1]] |= 1 << j
                sig ^= low
        return tuple(b for b, _ in kept), packed

    def compressed(
        self, auts: list[Tgba], budgets: Budgets
    ) -> tuple[tuple[int, ...], list[Tgba]]:
        """The letter blocks of ``auts``' guards and the automata over block sets.

        The number of blocks is checked against ``budgets.alphabet_letters``: it is
        what the reductions enumerate.
        """
        limit = budgets.alphabet_letters
        found = self.blocks(auts, limit)
        if found is None:
            check(
                budgets,
                "alphabet_letters",
                limit + 1,
                what=f"LTL translation over {self.n} atoms, letter blocks told apart by guards",
            )
            raise AssertionError("unreachable: the check raises")  # pragma: no cover
        blocks, packed = found
        self._blocks = blocks
        self._known = {bits: node for node, bits in packed.items()}
        out = []
        for aut in auts:
            edges = tuple(
                tuple((packed[as_sym(lt).node], m, d) for lt, m, d in es) for es in aut.edges
            )
            out.append(replace(aut, edges=edges))
        return blocks, out

    def unpack(self, packed: int, blocks: tuple[int, ...]) -> int:
        """The letter set of a block set."""
        if blocks is self._blocks and packed in self._known:
            return self.wrap(self._known[packed])
        nodes = []
        while packed:
            low = packed & -packed
            nodes.append(blocks[low.bit_length() - 1])
            packed ^= low
        # pairwise, so that the operands of each `or` stay small
        while len(nodes) > 1:
            pairs = [self.bdd.or_(a, b) for a, b in zip(nodes[::2], nodes[1::2], strict=False)]
            nodes = pairs + nodes[len(pairs) * 2 :]
        return self.wrap(nodes[0] if nodes else FALSE)

    def unpacked(self, aut: Tgba, blocks: tuple[int, ...]) -> Tgba:
        """``aut`` over block sets back over letter sets (BDDs)."""
        cache: dict[int, int] = {}
        edges = []
        for es in aut.edges:
            row = []
            for lt, m, d in es:
                hit = cache.get(lt)
                if hit is None:
                    hit = cache[lt] = self.unpack(lt, blocks)
                row.append((hit, m, d))
            edges.append(tuple(row))
        return replace(aut, edges=tuple(edges))
