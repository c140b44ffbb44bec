"""Sets of letters as truth tables packed in Python integers.

Inside the translator a guard is the *set of letters* it accepts: with ``n``
atoms there are ``2**n`` letters (letter ``l`` makes atom ``i`` true when bit
``i`` of ``l`` is set), and a set of letters is an integer whose bit ``l`` is
set when letter ``l`` is in the set. Conjunction, disjunction, complement and
implication of guards are then single integer operations, which is what the
inner loops of the translation and of the simulation reductions need.

:func:`to_cubes` turns a set back into a small disjunction of cubes (the
Minato-Morreale irredundant sum-of-products), which is how guards leave the
translator as :class:`~ltlfleet.automata.buchi.Guard`.

>>> sp = LetterSpace(2)
>>> a, b = sp.atom(0), sp.atom(1)
>>> sp.to_cubes(a | b)
((1, 0), (2, 0))
>>> sp.to_cubes(a & ~b & sp.full)
((1, 2),)
"""

from __future__ import annotations

from functools import lru_cache

from ltlfleet.automata.buchi import Cube, Guard


@lru_cache(maxsize=64)
def _atom_masks(n: int) -> tuple[int, ...]:
    full_bits = 1 << n
    masks = []
    for i in range(n):
        half = 1 << i
        period = half << 1
        block = ((1 << half) - 1) << half
        reps = full_bits // period
        # block repeated `reps` times with stride `period`
        rep = ((1 << (period * reps)) - 1) // ((1 << period) - 1)
        masks.append(block * rep)
    return tuple(masks)


def exclusive_letters(n: int, groups: tuple[tuple[int, ...], ...]) -> int:
    """How many letters over ``n`` atoms have at most one atom of each group true."""
    grouped = sum(len(g) for g in groups)
    count = 1 << (n - grouped)
    for g in groups:
        count *= len(g) + 1
    return count


class LetterSpace:
    """The letters over ``n`` atoms, with helpers to build and read letter sets.

    With exclusive ``groups`` (tuples of atom indices, pairwise disjoint, of which at
    most one atom holds at a time) only the letters that respect the groups exist:
    ``[]<> R1 && ... && []<> R30`` over 30 exclusive regions has 31 letters, not
    ``2**30``. Letter ``j`` is then ``self.letters[j]`` (a mask of true atoms), and a
    guard read back by :meth:`to_cubes` is exact on those letters only (on a letter
    with two atoms of one group true it may hold or not).
    """

    __slots__ = ("_free", "_groups", "_masks", "full", "letters", "n")

    def __init__(self, n: int, groups: tuple[tuple[int, ...], ...] = ()) -> None:
        self.n = n
        self._groups = tuple(g for g in groups if len(g) >= 2)
        if not self._groups:
            self.letters: tuple[int, ...] | None = None
            self._free: tuple[int, ...] = tuple(range(n))
            self.full = (1 << (1 << n)) - 1
            self._masks = _atom_masks(n)
            return
        grouped = {i for g in self._groups for i in g}
        self._free = tuple(i for i in range(n) if i not in grouped)
        letters = [0]
        for g in self._groups:
            letters = [x | c for x in letters for c in (0, *(1 << i for i in g))]
        for i in self._free:
            letters = [x | c for x in letters for c in (0, 1 << i)]
        self.letters = tuple(sorted(letters))
        self.full = (1 << len(self.letters)) - 1
        masks = [0] * n
        for j, word in enumerate(self.letters):
            for i in range(n):
                if word >> i & 1:
                    masks[i] |= 1 << j
        self._masks = tuple(masks)

    def atom(self, i: int) -> int:
        """Letters in which atom ``i`` is true."""
        return self._masks[i]

    def natom(self, i: int) -> int:
        """Letters in which atom ``i`` is false."""
        return self.full ^ self._masks[i]

    def cube(self, pos: int, neg: int) -> int:
        """Letters satisfying a cube given as bit masks of atoms."""
        s = self.full
        for i in range(self.n):
            if pos >> i & 1:
                s &= self._masks[i]
            elif neg >> i & 1:
                s &= self.full ^ self._masks[i]
        return s

    def letters_of(self, guard: Guard) -> int:
        """The letter set of a :class:`Guard`."""
        s = 0
        for c in guard.cubes:
            s |= self.cube(c.pos, c.neg)
        return s

    def _cofactors(self, f: int, i: int) -> tuple[int, int]:
        """(f with atom i false, f with atom i true), both spread over the whole space."""
        m = self._masks[i]
        sh = 1 << i
        f0 = f & ~m & self.full
        f1 = f & m
        return f0 | (f0 << sh), f1 | (f1 >> sh)

    def to_cubes(self, s: int) -> tuple[tuple[int, int], ...]:
        """An irredundant disjunction of cubes ``(pos, neg)`` covering exactly ``s``."""
        if s == 0:
            return ()
        if self.letters is not None:
            return self._exclusive_cubes(s)
        pos = neg = 0
        for i, m in enumerate(self._masks):
            if s & m == s:
                pos |= 1 << i
            elif s & m == 0:
                neg |= 1 << i
        if self.cube(pos, neg) == s:  # the common case: the set is a single cube
            return ((pos, neg),)
        cubes, _ = self._isop(s, s, self.n - 1)
        return tuple(sorted(cubes, key=lambda c: (bin(c[0] | c[1]).count("1"), c)))

    def _exclusive_cubes(self, s: int) -> tuple[tuple[int, int], ...]:
        """Cubes of a letter set over exclusive groups: group choices times free-atom cubes.

        Letters are split into the choice made in each group and the free atoms; choice
        tuples with the same set of free-atom letters share the free atoms' ISOP. With
        one group, a set of choices that includes "none" is one cube of negated atoms
        (the excluded ones); otherwise each choice is a cube of its positive atom.
        """
        assert self.letters is not None
        free = self._free
        by_choice: dict[tuple[int, ...], int] = {}
        bits = s
        while bits:
            low = bits & -bits
            bits ^= low
            word = self.letters[low.bit_length() - 1]
            choice = tuple(next((i for i in g if word >> i & 1), -1) for g in self._groups)
            local = sum(1 << k for k, i in enumerate(free) if word >> i & 1)
            by_choice[choice] = by_choice.get(choice, 0) | 1 << local
        by_free: dict[int, list[tuple[int, ...]]] = {}
        for choice, local_set in by_choice.items():
            by_free.setdefault(local_set, []).append(choice)
        sub = LetterSpace(len(free))
        out: list[tuple[int, int]] = []
        for local_set, choices in by_free.items():
            fcubes = []
            for p, q in sub.to_cubes(local_set):
                rp = sum(1 << i for k, i in enumerate(free) if p >> k & 1)
                rq = sum(1 << i for k, i in enumerate(free) if q >> k & 1)
                fcubes.append((rp, rq))
            for cp, cn in self._choice_cubes(choices):
                out += [(cp | fp, cn | fn) for fp, fn in fcubes]
        return tuple(sorted(set(out), key=lambda c: (bin(c[0] | c[1]).count("1"), c)))

    def _choice_cubes(self, choices: list[tuple[int, ...]]) -> list[tuple[int, int]]:
        if len(self._groups) == 1:
            group = self._groups[0]
            taken = {c[0] for c in choices}
            if len(taken) == len(group) + 1:
                return [(0, 0)]
            if -1 in taken:
                return [(0, sum(1 << i for i in group if i not in taken))]
            return [(1 << i, 0) for i in sorted(taken)]
        out = []
        for choice in choices:
            pos = neg = 0
            for g, i in zip(self._groups, choice, strict=True):
                if i < 0:
                    neg |= sum(1 << a for a in g)
                else:
                    pos |= 1 << i
            out.append((pos, neg))
        return out

    def _isop(self, lo: int, up: int, var: int) -> tuple[list[tuple[int, int]], int]:
        if lo == 0:
            return [], 0
        if up == self.full:
            return [(0, 0)], self.full
        while var >= 0:
            lo0, lo1 = self._cofactors(lo, var)
            up0, up1 = self._cofactors(up, var)
            if lo0 != lo1 or up0 != up1:
                break
            var -= 1
        else:  # pragma: no cover - lo != 0 and up != full imply a dependency
            return [(0, 0)], self.full
        bit = 1 << var
        c0, r0 = self._isop(lo0 & ~up1, up0, var - 1)
        c1, r1 = self._isop(lo1 & ~up0, up1, var - 1)
        lstar = (lo0 & ~r0) | (lo1 & ~r1)
        cs, rs = self._isop(lstar, up0 & up1, var - 1)
        m = self._masks[var]
        cover = (r0 & ~m & self.full) | (r1 & m) | rs
        out = [(p, n | bit) for p, n in c0] + [(p | bit, n) for p, n in c1] + cs
        return out, cover

    def to_guard(self, s: int) -> Guard:
        """The letter set as a :class:`Guard` (DNF of bit-mask cubes)."""
        return Guard(tuple(Cube(p, n) for p, n in self.to_cubes(s)))
