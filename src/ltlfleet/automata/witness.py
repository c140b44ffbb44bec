"""Cheap satisfiability witnesses: constant words ``l l l ...``.

On a constant word every position sees the same suffix, so every subformula has one
truth value for the whole word: ``X f``, ``F f`` and ``G f`` are ``f``; ``f U g`` and
``f R g`` are ``g``; ``f W g`` is ``f | g`` and ``f M g`` is ``f & g``. The letters ``l``
whose constant word satisfies a formula are therefore one letter set, computed bottom-up
with the letter-set operations of :mod:`ltlfleet.automata.letters` (one integer
operation per node). A formula with such a letter is satisfiable, which settles most of
the emptiness checks of the translator's conjunct pruning (those that find nothing to
drop) without building a tableau; one without may still be satisfiable, and the caller
then decides exactly.

>>> from ltlfleet.automata.letters import LetterSpace
>>> from ltlfleet.logic import And, F, G, Not, U, ap
>>> sp, index = LetterSpace(2), {"a": 0, "b": 1}
>>> constant_letters(And(F(ap("a")), G(Not(ap("b")))), sp, index) == sp.atom(0) & sp.natom(1)
True
>>> constant_letters(And(ap("a"), U(ap("a"), Not(ap("a")))), sp, index)
0
"""

from __future__ import annotations

from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.symbolic import SymbolicSpace
from ltlfleet.logic.formula import Formula, Op


def constant_letters(
    f: Formula, space: LetterSpace | SymbolicSpace, index: dict[str, int]
) -> int | None:
    """The letters ``l`` of ``space`` with ``l^ω`` satisfying the NNF formula ``f`` (atom
    ``a`` is atom number ``index[a]``); None for an operator outside NNF."""
    memo: dict[Formula, int | None] = {}

    def value(g: Formula) -> int | None:
        hit = memo.get(g, -1)
        if hit != -1:
            return hit
        op, ch = g.op, g.children
        out: int | None = None
        if op is Op.TRUE or op is Op.FALSE:
            out = space.full if op is Op.TRUE else 0
        elif op is Op.AP:
            out = space.atom(index[g.name or ""])
        elif op is Op.NOT and ch[0].op is Op.AP:
            out = space.natom(index[ch[0].name or ""])
        elif op in _JOIN:
            parts = [value(c) for c in ch]
            if all(p is not None for p in parts):
                out = _join(op, [p for p in parts if p is not None], space.full)
        elif op is Op.X or op is Op.F or op is Op.G:
            out = value(ch[0])
        elif op is Op.U or op is Op.R:
            out = value(ch[1])
        memo[g] = out
        return out

    return value(f)


_JOIN = frozenset({Op.AND, Op.OR, Op.W, Op.M})


def _join(op: Op, parts: list[int], full: int) -> int:
    if op is Op.OR or op is Op.W:  # f W g = f | g on a constant word
        out = 0
        for p in parts:
            out |= p
        return out
    out = full  # AND, and f M g = f & g
    for p in parts:
        out &= p
    return out
