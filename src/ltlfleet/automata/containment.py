"""Containment-based pruning of the top-level conjuncts (disjuncts) of a formula.

Step 2b of the translator (``docs/translation.md``): a conjunct implied by the other
conjuncts, or a disjunct implying the others, is dropped, each case decided exactly by
the emptiness of a small tableau (or settled by a constant witness word,
:mod:`ltlfleet.automata.witness`).
"""

from __future__ import annotations

from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.normal import mk_and, mk_or, nnf
from ltlfleet.automata.symbolic import SymbolicSpace
from ltlfleet.automata.tableau import Builder, build_tgba
from ltlfleet.automata.tgba import scc_info
from ltlfleet.automata.witness import constant_letters
from ltlfleet.limits import Budgets
from ltlfleet.logic.formula import FALSE, TRUE, Formula, Op

#: Subformulas up to this size are checked for validity / unsatisfiability.
TRIVIAL_CHECK_SIZE = 40


def _empty(h: Formula, atoms: tuple[str, ...], builder: Builder) -> bool:
    """Whether the NNF formula ``h`` is unsatisfiable (its tableau has no accepting cycle).

    ``builder`` may be shared by the checks of one formula: its promise numbering then
    spans them all, which renames acceptance sets but decides emptiness the same way.
    """
    if constant_letters(h, builder.space, builder.atom_index):
        return False  # satisfied by a constant word: no tableau needed
    tgba = build_tgba(h, atoms, or_states=False, max_states=64, builder=builder)
    if tgba is None:
        return False
    # every tableau state is reachable: empty iff no SCC is a cycle carrying every set
    _, marks, cyclic = scc_info(tgba)
    return not any(c and m == tgba.all_sets for c, m in zip(cyclic, marks, strict=True))


def drop_trivial(
    g: Formula, atoms: tuple[str, ...], space: LetterSpace | SymbolicSpace, budgets: Budgets
) -> Formula:
    """Remove conjuncts implied by the others and disjuncts implying the others.

    The syntactic simplifier misses some (``(X a U b) | !X(a U (a & b))`` is valid;
    ``(G F a & F b) | (G F !a & F c)`` is implied by ``F b & F c``); the tableau
    of ``rest & !c`` (resp. ``d & !rest``) decides each case exactly.
    """
    if g.size() > TRIVIAL_CHECK_SIZE or g.is_propositional():
        return g
    builder = Builder(atoms, space=space, budgets=budgets)
    if g.op is Op.OR and _empty(nnf(g, True), atoms, builder):
        return TRUE
    if g.op not in (Op.AND, Op.OR):
        return g
    conj = g.op is Op.AND
    kept = list(g.children)
    for c in g.children:
        if c.is_propositional():
            continue
        rest = [k for k in kept if k is not c]
        # a conjunct is redundant if rest & !c is unsatisfiable, a disjunct if c & !rest is
        negated = [nnf(c, True), *rest] if conj else [c, *(nnf(k, True) for k in rest)]
        if _empty(mk_and(*negated), atoms, builder):
            kept = rest
    if not kept:
        return TRUE if conj else FALSE
    return mk_and(*kept) if conj else mk_or(*kept)
