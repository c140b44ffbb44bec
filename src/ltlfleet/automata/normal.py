"""Negation normal form for the translator, with the cheap rewrites it relies on.

The tableau of :mod:`ltlfleet.automata.tableau` reads formulas built from
``true false p !p & | X U R W M F G`` only (negation on atoms). :func:`nnf`
pushes negations down, expands ``-> <-> xor`` and folds constants and a few
idempotence laws on the way (``F F a = F a``, ``G F G a = F G a``,
``X G F a = G F a``...), because every rewrite here merges tableau states.
The general simplifier of :mod:`ltlfleet.logic` runs before this one when
available; this module keeps the translator correct without it.
"""

from __future__ import annotations

from ltlfleet.logic.formula import (
    FALSE,
    TRUE,
    And,
    F,
    Formula,
    G,
    M,
    Not,
    Op,
    Or,
    R,
    U,
    W,
    X,
)
from ltlfleet.logic.implication import is_eventual


def mk_and(*ops: Formula) -> Formula:
    """Conjunction with constant folding and ``a & !a = false`` on literals."""
    flat = [g for f in ops for g in (f.children if f.op is Op.AND else (f,))]
    if any(f is FALSE for f in flat):
        return FALSE
    out = And(*(f for f in flat if f is not TRUE))
    if out.op is Op.AND:
        lits = set(out.children)
        if any(c.op is Op.NOT and c.children[0] in lits for c in out.children):
            return FALSE
    return out


def mk_or(*ops: Formula) -> Formula:
    """Disjunction with constant folding and ``a | !a = true`` on literals."""
    flat = [g for f in ops for g in (f.children if f.op is Op.OR else (f,))]
    if any(f is TRUE for f in flat):
        return TRUE
    out = Or(*(f for f in flat if f is not FALSE))
    if out.op is Op.OR:
        lits = set(out.children)
        if any(c.op is Op.NOT and c.children[0] in lits for c in out.children):
            return TRUE
    return out


def _weaken(f: Formula, a: Formula, strict: bool) -> Formula:
    """``f`` with its untils whose left side implies ``a`` turned into weak untils.

    Used for ``G a | phi U !a``: ``phi`` only matters at positions up to the first
    ``!a``, where ``!a`` is still to come, so ``x U y`` with ``x`` implying ``a``
    cannot wait forever and equals ``x W y``. ``strict`` says the position is
    before the first ``!a`` (so one step later is still at most there).
    """
    op = f.op
    if op is Op.AND:
        inner = strict or a in f.children
        return mk_and(*(_weaken(c, a, inner) for c in f.children))
    if op is Op.OR:
        return mk_or(*(_weaken(c, a, strict) for c in f.children))
    if op is Op.U:
        x, y = f.children
        if x is a or (x.op is Op.AND and a in x.children):
            return mk_w(_weaken(x, a, True), _weaken(y, a, False))
        return f
    if op is Op.X and strict:
        return mk_x(_weaken(f.children[0], a, False))
    return f


def _holds_under_g(f: Formula, a: Formula) -> bool:
    """Whether ``G a`` implies ``G f`` (syntactically)."""
    if f is a or f is TRUE:
        return True
    op = f.op
    if op is Op.W:
        return _holds_under_g(f.children[0], a) or _holds_under_g(f.children[1], a)
    if op in (Op.U, Op.R, Op.M):
        return _holds_under_g(f.children[1], a) and (
            op is not Op.M or _holds_under_g(f.children[0], a)
        )
    if op in (Op.X, Op.F, Op.G):
        return _holds_under_g(f.children[0], a)
    if op is Op.OR:
        return any(_holds_under_g(c, a) for c in f.children)
    if op is Op.AND:
        return all(_holds_under_g(c, a) for c in f.children)
    return False


def _weak_untils(ops: list[Formula]) -> list[Formula]:
    """Fold ``G a | a U b`` into ``a W b`` and ``G a | F(!a & e)`` (``e`` eventual) too.

    Both are the definition of ``W`` (for the second: the first position where
    ``a`` fails satisfies ``!a`` and, ``e`` being eventual, ``e``). A weak until is
    a safety-like state where the disjunction would be two states.
    """
    gs = [g for g in ops if g.op is Op.G and g.children[0].is_propositional()]
    if not gs or len(ops) < 2:
        return ops
    out = list(ops)
    for g in gs:
        a = g.children[0]
        na = nnf(a, True)
        for h in out:
            if h is g:
                continue
            b: Formula | None = None
            if h.op is Op.U and h.children[0] is a:
                b = h.children[1]
            elif h.op is Op.U and h.children[1] is na and na.op in (Op.AP, Op.NOT):
                weak = _weaken(h.children[0], a, True)
                if _holds_under_g(weak, a):
                    out.remove(g)
                    out.remove(h)
                    out.append(mk_w(weak, na))
                    break
            elif h.op is Op.F:
                y = h.children[0]
                parts = y.children if y.op is Op.AND else (y,)
                rest = [c for c in parts if c is not na]
                if len(rest) < len(parts) and all(is_eventual(c) for c in rest):
                    b = y
            if b is not None and g in out:
                out.remove(g)
                out.remove(h)
                out.append(mk_w(a, b))
                break
    return out


def is_gf(f: Formula) -> bool:
    return f.op is Op.G and f.children[0].op is Op.F


def is_fg(f: Formula) -> bool:
    return f.op is Op.F and f.children[0].op is Op.G


def mk_x(a: Formula) -> Formula:
    if a is TRUE or a is FALSE or is_gf(a) or is_fg(a):
        return a  # X of a suffix-closed-and-prefix-independent formula is itself
    return X(a)


def mk_f(a: Formula) -> Formula:
    if a is TRUE or a is FALSE or a.op is Op.F or is_gf(a):
        return a
    if a.op is Op.X:  # F X a = X F a keeps the X outermost, states merge better
        return mk_x(mk_f(a.children[0]))
    if a.op is Op.U:  # F (b U c) = F c
        return mk_f(a.children[1])
    if a.op is Op.M:  # F (b M c) = F (b & c)
        return mk_f(mk_and(a.children[0], a.children[1]))
    if a.op is Op.G and a.children[0].op is Op.F:  # pragma: no cover - is_gf above
        return a
    if a.op is Op.G and is_fg(a.children[0]):
        return a.children[0]
    return F(a)


def mk_g(a: Formula) -> Formula:
    if a is TRUE or a is FALSE or a.op is Op.G or is_fg(a):
        return a
    if a.op is Op.X:
        return mk_x(mk_g(a.children[0]))
    if a.op is Op.AND:  # G (b & c) = G b & G c: lets G F b expand without a pending F b
        return mk_and(*(mk_g(c) for c in a.children))
    if a.op is Op.R:  # G (b R c) = G c
        return mk_g(a.children[1])
    if a.op is Op.W:  # G (b W c) = G (b | c)
        return mk_g(mk_or(a.children[0], a.children[1]))
    if a.op is Op.F and a.children[0].op is Op.G:  # pragma: no cover - is_fg above
        return a
    if a.op is Op.F and is_gf(a.children[0]):
        return a.children[0]
    return G(a)


def mk_u(a: Formula, b: Formula) -> Formula:
    if b is TRUE or b is FALSE or a is FALSE:
        return b
    if a is TRUE:
        return mk_f(b)
    if a is b:
        return a
    if b.op is Op.F or is_gf(b):  # a U F b = F b
        return b
    return U(a, b)


def mk_r(a: Formula, b: Formula) -> Formula:
    if b is TRUE or b is FALSE or a is TRUE:
        return b
    if a is FALSE:
        return mk_g(b)
    if a is b:
        return a
    if b.op is Op.G or is_fg(b):  # a R G b = G b
        return b
    return R(a, b)


def mk_w(a: Formula, b: Formula) -> Formula:
    if b is TRUE or a is TRUE:
        return TRUE
    if a is FALSE:
        return b
    if b is FALSE:
        return mk_g(a)
    if a is b:
        return a
    return W(a, b)


def mk_m(a: Formula, b: Formula) -> Formula:
    if a is FALSE or b is FALSE:
        return FALSE
    if a is TRUE:
        return b
    if b is TRUE:
        return mk_f(a)
    if a is b:
        return a
    return M(a, b)


# Both rewrites are functions of the formula alone, and formulas are immortal
# (hash-consed), so their results are kept across calls (and translations), as
# ``logic.simplify`` keeps its own.
_FOLDED: dict[Formula, Formula] = {}
_NNF: dict[tuple[Formula, bool], Formula] = {}


def fold_weak_untils(f: Formula, _memo: dict[Formula, Formula] | None = None) -> Formula:
    """``f`` (NNF) with the weak-until folds of :func:`_weak_untils` applied everywhere.

    Kept apart from :func:`nnf` because the folded formula is usually, not always,
    the smaller automaton: the translator tries both.
    """
    memo = _FOLDED if _memo is None else _memo
    hit = memo.get(f)
    if hit is not None:
        return hit
    out = f
    if f.children and not f.is_propositional():
        kids = [fold_weak_untils(c, memo) for c in f.children]
        op = f.op
        if op is Op.OR:
            joined = mk_or(*kids)
            out = mk_or(*_weak_untils(list(joined.children))) if joined.op is Op.OR else joined
        elif op is Op.AND:
            out = mk_and(*kids)
        elif op is Op.X:
            out = mk_x(kids[0])
        elif op is Op.F:
            out = mk_f(kids[0])
        elif op is Op.G:
            out = mk_g(kids[0])
        elif op is Op.U:
            out = mk_u(kids[0], kids[1])
        elif op is Op.R:
            out = mk_r(kids[0], kids[1])
        elif op is Op.W:
            out = mk_w(kids[0], kids[1])
        elif op is Op.M:
            out = mk_m(kids[0], kids[1])
    memo[f] = out
    return out


def nnf(
    f: Formula, negate: bool = False, _memo: dict[tuple[Formula, bool], Formula] | None = None
) -> Formula:
    """``f`` (or ``!f`` when ``negate``) in negation normal form, lightly simplified."""
    memo = _NNF if _memo is None else _memo
    key = (f, negate)
    hit = memo.get(key)
    if hit is not None:
        return hit
    out = _nnf(f, negate, memo)
    memo[key] = out
    return out


def _nnf(f: Formula, neg: bool, memo: dict[tuple[Formula, bool], Formula]) -> Formula:
    op = f.op
    ch = f.children

    def sub(g: Formula, n: bool = neg) -> Formula:
        return nnf(g, n, memo)

    if op is Op.TRUE:
        return FALSE if neg else TRUE
    if op is Op.FALSE:
        return TRUE if neg else FALSE
    if op is Op.AP:
        return Not(f) if neg else f
    if op is Op.NOT:
        return sub(ch[0], not neg)
    if op is Op.AND:
        parts = [sub(c) for c in ch]
        return mk_or(*parts) if neg else mk_and(*parts)
    if op is Op.OR:
        parts = [sub(c) for c in ch]
        return mk_and(*parts) if neg else mk_or(*parts)
    if op is Op.IMPLIES:
        a, b = ch
        return mk_and(sub(a, False), sub(b, True)) if neg else mk_or(sub(a, True), sub(b, False))
    if op in (Op.EQUIV, Op.XOR):
        a, b = ch
        same = (op is Op.EQUIV) != neg
        pa, na, pb, nb = sub(a, False), sub(a, True), sub(b, False), sub(b, True)
        if same:
            return mk_or(mk_and(pa, pb), mk_and(na, nb))
        return mk_or(mk_and(pa, nb), mk_and(na, pb))
    if op is Op.X:
        return mk_x(sub(ch[0]))
    if op is Op.F:
        return mk_g(sub(ch[0])) if neg else mk_f(sub(ch[0]))
    if op is Op.G:
        return mk_f(sub(ch[0])) if neg else mk_g(sub(ch[0]))
    a, b = sub(ch[0]), sub(ch[1])
    if op is Op.U:
        return mk_r(a, b) if neg else mk_u(a, b)
    if op is Op.R:
        return mk_u(a, b) if neg else mk_r(a, b)
    if op is Op.W:
        return mk_m(a, b) if neg else mk_w(a, b)
    if op is Op.M:
        return mk_w(a, b) if neg else mk_m(a, b)
    raise ValueError(f"unknown operator {op}")  # pragma: no cover
