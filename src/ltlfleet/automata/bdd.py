"""A small reduced ordered binary decision diagram (ROBDD) package.

Letter sets over many atoms are too large to enumerate as truth tables
(:mod:`ltlfleet.automata.letters` packs ``2**n`` bits), but the guards an LTL
translation builds are small Boolean functions: their ROBDDs have a few nodes
per atom. :class:`Bdd` holds one shared node table; a function is a node number
(``FALSE`` = 0, ``TRUE`` = 1), variables are the atom indices, tested in
increasing order. The unique table makes every node canonical, so two functions
are equal iff their node numbers are, and the memoised operations cost at most
the product of their operands' sizes.

>>> m = Bdd(3)
>>> a, b = m.var(0), m.var(1)
>>> f = m.or_(m.and_(a, m.not_(b)), b)      # a & !b | b  ==  a | b
>>> f == m.or_(a, b), m.count(f)
(True, 6)
>>> m.isop(f, f)[0]
((1, 0), (2, 0))
"""

from __future__ import annotations

from collections.abc import Sequence

FALSE = 0
TRUE = 1

Cubes = tuple[tuple[int, int], ...]  # (pos mask, neg mask) per cube


class Bdd:
    """A node table over variables ``0 .. n-1`` with memoised operations.

    Node ``k >= 2`` tests variable ``level[k]`` and goes to ``lo[k]`` when it is
    false, ``hi[k]`` when it is true; the terminals sit at level ``n``. The table
    only grows (one manager serves one translation and is then dropped).
    """

    __slots__ = ("_and", "_count", "_isop", "_not", "_or", "_unique", "hi", "level", "lo", "n")

    def __init__(self, n: int) -> None:
        self.n = n
        self.level: list[int] = [n, n]
        self.lo: list[int] = [FALSE, TRUE]
        self.hi: list[int] = [FALSE, TRUE]
        self._unique: dict[tuple[int, int, int], int] = {}
        self._and: dict[tuple[int, int], int] = {}
        self._or: dict[tuple[int, int], int] = {}
        self._not: dict[int, int] = {FALSE: TRUE, TRUE: FALSE}
        self._count: dict[int, int] = {FALSE: 0, TRUE: 1}
        self._isop: dict[tuple[int, int], tuple[Cubes, int]] = {}

    @property
    def size(self) -> int:
        """Number of nodes in the table (terminals included)."""
        return len(self.level)

    def mk(self, v: int, lo: int, hi: int) -> int:
        """The node testing ``v`` with the given cofactors (reduced and shared)."""
        if lo == hi:
            return lo
        key = (v, lo, hi)
        node = self._unique.get(key)
        if node is None:
            node = self._unique[key] = len(self.level)
            self.level.append(v)
            self.lo.append(lo)
            self.hi.append(hi)
        return node

    def var(self, i: int, positive: bool = True) -> int:
        """The function ``x_i`` (``!x_i`` when not ``positive``)."""
        if not 0 <= i < self.n:
            raise ValueError(f"variable {i} out of range 0..{self.n - 1}")
        return self.mk(i, FALSE, TRUE) if positive else self.mk(i, TRUE, FALSE)

    def cube(self, pos: int, neg: int) -> int:
        """The conjunction of ``x_i`` for bits of ``pos`` and ``!x_i`` for bits of ``neg``."""
        if pos & neg:
            return FALSE
        node = TRUE
        for i in range(self.n - 1, -1, -1):
            if pos >> i & 1:
                node = self.mk(i, FALSE, node)
            elif neg >> i & 1:
                node = self.mk(i, node, FALSE)
        return node

    def _cof(self, f: int, v: int) -> tuple[int, int]:
        if self.level[f] != v:
            return f, f
        return self.lo[f], self.hi[f]

    def not_(self, f: int) -> int:
        hit = self._not.get(f)
        if hit is None:
            hit = self.mk(self.level[f], self.not_(self.lo[f]), self.not_(self.hi[f]))
            self._not[f] = hit
            self._not[hit] = f
        return hit

    def and_(self, f: int, g: int) -> int:
        if f == g or g == TRUE:
            return f
        if f == TRUE:
            return g
        if f == FALSE or g == FALSE:
            return FALSE
        if f > g:
            f, g = g, f
        key = (f, g)
        hit = self._and.get(key)
        if hit is None:
            vf, vg = self.level[f], self.level[g]
            lo, hi = self.lo, self.hi
            if vf == vg:
                hit = self.mk(vf, self.and_(lo[f], lo[g]), self.and_(hi[f], hi[g]))
            elif vf < vg:
                hit = self.mk(vf, self.and_(lo[f], g), self.and_(hi[f], g))
            else:
                hit = self.mk(vg, self.and_(f, lo[g]), self.and_(f, hi[g]))
            self._and[key] = hit
        return hit

    def or_(self, f: int, g: int) -> int:
        if f == g or g == FALSE:
            return f
        if f == FALSE:
            return g
        if f == TRUE or g == TRUE:
            return TRUE
        if f > g:
            f, g = g, f
        key = (f, g)
        hit = self._or.get(key)
        if hit is None:
            vf, vg = self.level[f], self.level[g]
            lo, hi = self.lo, self.hi
            if vf == vg:
                hit = self.mk(vf, self.or_(lo[f], lo[g]), self.or_(hi[f], hi[g]))
            elif vf < vg:
                hit = self.mk(vf, self.or_(lo[f], g), self.or_(hi[f], g))
            else:
                hit = self.mk(vg, self.or_(f, lo[g]), self.or_(f, hi[g]))
            self._or[key] = hit
        return hit

    def diff(self, f: int, g: int) -> int:
        """``f & !g``."""
        return self.and_(f, self.not_(g))

    def count(self, f: int) -> int:
        """How many of the ``2**n`` assignments satisfy ``f``."""
        return self._count_below(f) << self.level[f]

    def _count_below(self, f: int) -> int:
        """Satisfying assignments of the variables ``level[f] .. n-1``."""
        hit = self._count.get(f)
        if hit is None:
            lv = self.level[f]
            lo, hi = self.lo[f], self.hi[f]
            hit = (self._count_below(lo) << (self.level[lo] - lv - 1)) + (
                self._count_below(hi) << (self.level[hi] - lv - 1)
            )
            self._count[f] = hit
        return hit

    def evaluate(self, f: int, assignment: int) -> bool:
        """``f`` at the assignment whose true variables are the bits of ``assignment``."""
        while f > TRUE:
            f = self.hi[f] if assignment >> self.level[f] & 1 else self.lo[f]
        return f == TRUE

    def isop(self, lower: int, upper: int) -> tuple[Cubes, int]:
        """Minato-Morreale irredundant sum of products between ``lower`` and ``upper``.

        Returns cubes ``(pos, neg)`` whose disjunction ``c`` has
        ``lower <= c <= upper``, and ``c``'s node. ``lower`` must imply ``upper``.
        """
        if lower == FALSE:
            return (), FALSE
        if upper == TRUE:
            return ((0, 0),), TRUE
        key = (lower, upper)
        hit = self._isop.get(key)
        if hit is not None:
            return hit
        v = min(self.level[lower], self.level[upper])
        l0, l1 = self._cof(lower, v)
        u0, u1 = self._cof(upper, v)
        c0, r0 = self.isop(self.diff(l0, u1), u0)
        c1, r1 = self.isop(self.diff(l1, u0), u1)
        rest = self.or_(self.diff(l0, r0), self.diff(l1, r1))
        cs, rs = self.isop(rest, self.and_(u0, u1))
        bit = 1 << v
        cubes = (
            tuple((p, q | bit) for p, q in c0) + tuple((p | bit, q) for p, q in c1) + cs
        )
        cover = self.mk(v, self.or_(r0, rs), self.or_(r1, rs))
        hit = self._isop[key] = (cubes, cover)
        return hit

    def partition(self, sets: Sequence[int], limit: int) -> list[tuple[int, int]] | None:
        """The coarsest partition of the assignments that every function of ``sets`` respects.

        Returns ``(block, signature)`` pairs sorted by signature: ``signature`` has
        bit ``k`` set when the block lies inside ``sets[k]``. Computed by one
        recursion over the cofactors of all the sets at once, on the distinct
        non-constant ones only (memoised), so the cost follows the number of blocks
        and of cofactor tuples, not ``2**n``. None when there are more than ``limit``.
        """
        memo: dict[tuple[int, ...], dict[int, int] | None] = {}
        found = self._lift(tuple(sets), memo, limit)
        if found is None:
            return None
        return sorted(((b, sig) for sig, b in found.items()), key=lambda x: x[1])

    def _lift(
        self, nodes: tuple[int, ...], memo: dict[tuple[int, ...], dict[int, int] | None], limit: int
    ) -> dict[int, int] | None:
        """Blocks by signature over ``nodes`` (any nodes), from those of the distinct ones."""
        distinct = tuple(sorted({x for x in nodes if x > TRUE}))
        where = {x: j for j, x in enumerate(distinct)}
        base = 0
        masks = [0] * len(distinct)
        for k, x in enumerate(nodes):
            if x == TRUE:
                base |= 1 << k
            elif x != FALSE:
                masks[where[x]] |= 1 << k
        if distinct in memo:
            inner = memo[distinct]
        else:
            inner = memo[distinct] = self._blocks(distinct, memo, limit)
        if inner is None:
            return None
        out: dict[int, int] = {}
        for sig, block in inner.items():
            lifted = base
            while sig:
                low = sig & -sig
                lifted |= masks[low.bit_length() - 1]
                sig ^= low
            out[lifted] = block
        return out

    def _blocks(
        self, nodes: tuple[int, ...], memo: dict[tuple[int, ...], dict[int, int] | None], limit: int
    ) -> dict[int, int] | None:
        """Blocks by signature over distinct non-constant ``nodes``: split on the top variable."""
        if not nodes:
            return {0: TRUE}
        v = min(self.level[x] for x in nodes)
        lo = self._lift(tuple(self.lo[x] if self.level[x] == v else x for x in nodes), memo, limit)
        if lo is None:
            return None
        hi = self._lift(tuple(self.hi[x] if self.level[x] == v else x for x in nodes), memo, limit)
        if hi is None:
            return None
        sigs = lo.keys() | hi.keys()
        if len(sigs) > limit:
            return None
        return {sig: self.mk(v, lo.get(sig, FALSE), hi.get(sig, FALSE)) for sig in sigs}
