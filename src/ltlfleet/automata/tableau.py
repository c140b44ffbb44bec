"""LTL to TGBA by symbolic tableau expansion (after Couvreur, FM'99).

A state is a set of NNF formulas read as their conjunction. Its *expansion* is
a disjunction of terms ``(letters, promises, nexts)``: on a letter of
``letters`` the word may continue from the state ``nexts`` (what must hold from
the next position on), while the eventualities in ``promises`` stay pending.
``a U b`` expands to ``b | (a & X(a U b) & promise(b))``; an edge belongs to the
acceptance set of ``b`` when its term carries no ``promise(b)``, so an accepting
run cannot postpone ``b`` forever.

Two things keep the automaton small and the construction fast:

* ``G F b`` expands to ``(b | promise(b)) & X G F b``: the pending ``F b`` lives
  in the acceptance condition, not in the state, so ``GF p1 & ... & GF pn`` is
  one state whatever ``n``.
* Dominated terms are pruned letter by letter: a term with fewer promises and
  fewer obligations than another on the same letter makes the other useless
  there (any word the second accepts, the first accepts with a run at least as
  good).
"""

from __future__ import annotations

import sys
from collections import deque

from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.normal import is_gf, mk_and, mk_or
from ltlfleet.automata.or_states import EMPTY as _EMPTY
from ltlfleet.automata.or_states import (
    RawEdges,
    State,
    Term,
    conjuncts,
    safety_loops,
    split_state,
    state_edges,
    unsound_loops,
)
from ltlfleet.automata.symbolic import SymbolicSpace
from ltlfleet.automata.tgba import EdgeT, Tgba, merge_parallel
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets, check
from ltlfleet.logic.formula import FALSE, Formula, Op
from ltlfleet.logic.implication import is_universal

_TERMS_WHAT = (
    "LTL translation, pairs of terms in one tableau product on the symbolic path"
    " (declare atoms of which at most one holds with --exclusive-ap)"
)


class Builder:
    """Expansion memo tables for one translation (shared by calls of :func:`build_tgba`)."""

    def __init__(
        self,
        atoms: tuple[str, ...],
        *,
        suspend: bool = False,
        space: LetterSpace | SymbolicSpace | None = None,
        budgets: Budgets = DEFAULT_BUDGETS,
    ) -> None:
        self.suspend = suspend
        self.budgets = budgets
        self.space: LetterSpace | SymbolicSpace = space or LetterSpace(len(atoms))
        self.atom_index = {a: i for i, a in enumerate(atoms)}
        self.promise_ids: dict[Formula, int] = {}
        self.exp_memo: dict[Formula, list[Term]] = {}
        self.state_memo: dict[frozenset[Formula], list[Term]] = {}
        self.prefix_memo: dict[tuple[Formula, ...], list[Term]] = {}
        # per disjunctive state: its terms; per (state, or_states, split, loops): its edges.
        # Keyed by the state's disjuncts in iteration order: equal frozensets may iterate
        # differently, and the order of the terms (hence of the edges and the state
        # numbering) follows it.
        self.or_memo: dict[tuple[frozenset[Formula], ...], list[Term]] = {}
        self.edge_memo: dict[tuple[object, ...], list[tuple[int, int, State]]] = {}
        self.split_memo: dict[tuple[frozenset[Formula], ...], State] = {}
        self.full = self.space.full
        # BDD letter sets do not bound the terms of an expansion as 2**n letters do
        symbolic = isinstance(self.space, SymbolicSpace)
        self.max_terms = budgets.alphabet_letters if symbolic else sys.maxsize

    def promise(self, f: Formula) -> int:
        i = self.promise_ids.get(f)
        if i is None:
            i = self.promise_ids[f] = len(self.promise_ids)
        return 1 << i

    def expand(self, f: Formula) -> list[Term]:
        hit = self.exp_memo.get(f)
        if hit is None:
            hit = self.exp_memo[f] = self._expand(f)
        return hit

    def _next(self, g: Formula, promise: int = 0) -> list[Term]:
        if g is FALSE:
            return []
        return [(self.full, promise, conjuncts(g))]

    def _expand(self, f: Formula) -> list[Term]:
        op, ch = f.op, f.children
        sp = self.space
        if op is Op.TRUE:
            return [(self.full, 0, _EMPTY)]
        if op is Op.FALSE:
            return []
        if op is Op.AP:
            return [(sp.atom(self.atom_index[f.name or ""]), 0, _EMPTY)]
        if op is Op.NOT:
            return [(sp.natom(self.atom_index[ch[0].name or ""]), 0, _EMPTY)]
        if op is Op.AND:
            terms = [(self.full, 0, _EMPTY)]
            for c in sorted(ch, key=lambda g: g.key):
                terms = self.product(terms, self.expand(c))
            return terms
        if op is Op.OR:
            if self.suspend:
                susp = [c for c in ch if c.op is Op.F and is_universal(c.children[0])]
                if susp and len(susp) < len(ch):
                    return self._expand_suspended(f, susp[0])
            return simplify_terms([t for c in ch for t in self.expand(c)])
        if op is Op.X:
            return self._next(ch[0])
        me = self._next(f)
        if op is Op.F:
            later = self._next(f, self.promise(ch[0]))
            return simplify_terms(self.expand(ch[0]) + later)
        if op is Op.U:
            later = self.product(self.expand(ch[0]), self._next(f, self.promise(ch[1])))
            return simplify_terms(self.expand(ch[1]) + later)
        if op is Op.M:
            both = mk_and(ch[0], ch[1])
            later = self.product(self.expand(ch[1]), self._next(f, self.promise(both)))
            return simplify_terms(self.expand(both) + later)
        if op is Op.G:
            if is_gf(f):
                inner = ch[0].children[0]
                wait = (self.full, self.promise(inner), _EMPTY)
                now = simplify_terms([*self.expand(inner), wait])
                return self.product(now, me)
            return self.product(self.expand(ch[0]), me)
        if op is Op.R:
            now = self.product(self.expand(ch[0]), self.expand(ch[1]))
            return simplify_terms(now + self.product(self.expand(ch[1]), me))
        if op is Op.W:
            return simplify_terms(self.expand(ch[1]) + self.product(self.expand(ch[0]), me))
        raise ValueError(f"not in negation normal form: {f!r}")  # pragma: no cover

    def _expand_suspended(self, f: Formula, psi: Formula) -> list[Term]:
        """``phi | F u`` with ``u`` universal: ``F u`` rides along with ``phi``.

        ``F u`` holds at a position iff it holds at every other, so instead of
        waiting in its own state it is added to every successor of ``phi``; its own
        waiting edge survives only on letters where ``phi`` cannot move.
        """
        rest = mk_or(*(c for c in f.children if c is not psi))
        u = psi.children[0]
        terms: list[Term] = []
        cover = 0
        for lt, p, n in self.expand(rest):
            cover |= lt
            terms.append((lt, p, conjuncts(mk_or(mk_and(*n), psi))))
        terms += self.expand(u)
        wait = self.full & ~cover
        if wait:
            terms.append((wait, self.promise(u), frozenset((psi,))))
        return simplify_terms(terms)

    def product(self, xs: list[Term], ys: list[Term]) -> list[Term]:
        """The conjunction of two expansions (each already free of dominated letters)."""
        if len(xs) * len(ys) > self.max_terms:
            check(self.budgets, "alphabet_letters", len(xs) * len(ys), what=_TERMS_WHAT)
        out = []
        for l1, p1, n1 in xs:
            for l2, p2, n2 in ys:
                letters = l1 & l2
                if letters:
                    out.append((letters, p1 | p2, n1 | n2))
        # With disjoint promises and obligations, a pair dominates another only if both
        # of its halves do, and dominated halves share no letters: nothing to prune.
        px = py = 0
        for _, p, _ in xs:
            px |= p
        for _, p, _ in ys:
            py |= p
        if not px & py:
            ny: set[Formula] = set().union(*(n for _, _, n in ys))
            if all(ny.isdisjoint(n) for _, _, n in xs):
                return out
        return simplify_terms(out)

    def expand_state(self, state: frozenset[Formula]) -> list[Term]:
        hit = self.state_memo.get(state)
        if hit is None:
            hit = self.state_memo[state] = self._expand_state(state)
        return hit

    def state_terms(self, state: State) -> list[Term]:
        """The expansion of a disjunctive state (read-only, memoised)."""
        if len(state) == 1:
            return self.expand_state(next(iter(state)))
        order = tuple(state)
        hit = self.or_memo.get(order)
        if hit is None:
            hit = self.or_memo[order] = simplify_terms(
                [t for n in state for t in self.expand_state(n)]
            )
        return hit

    def state_edges(
        self, state: State, *, or_states: bool, split: bool, loops: int
    ) -> list[tuple[int, int, State]]:
        """The edges ``(letters, promises, destination)`` of ``state`` (read-only, memoised):
        the same state gets the same edges in every construction of this builder."""
        order = tuple(state)
        key = (order, or_states, split, loops)
        hit = self.edge_memo.get(key)
        if hit is None:
            if not or_states:
                hit = [(lt, p, frozenset((n,))) for lt, p, n in self.state_terms(state)]
            else:  # Couvreur's edges, shared by the split and unsplit constructions
                hit = self.edge_memo.get((order, True, False, loops))
                if hit is None:
                    hit = state_edges(self.state_terms(state), loops, state)
                    self.edge_memo[(order, True, False, loops)] = hit
                if split:
                    hit = [(lt, p, self.split(d)) for lt, p, d in hit]
            self.edge_memo[key] = hit
        return hit

    def split(self, state: State) -> State:
        """:func:`~ltlfleet.automata.or_states.split_state`, memoised."""
        order = tuple(state)
        hit = self.split_memo.get(order)
        if hit is None:
            hit = self.split_memo[order] = split_state(state)
        return hit

    def _expand_state(self, state: frozenset[Formula]) -> list[Term]:
        # states share conjuncts: the product of each sorted prefix is kept (read-only)
        terms = [(self.full, 0, _EMPTY)]
        prefix: tuple[Formula, ...] = ()
        for c in sorted(state, key=lambda g: g.key):
            prefix = (*prefix, c)
            hit = self.prefix_memo.get(prefix)
            if hit is None:
                hit = self.prefix_memo[prefix] = self.product(terms, self.expand(c))
            terms = hit
            if not terms:
                break
        return terms


def simplify_terms(terms: list[Term]) -> list[Term]:
    """Merge terms with equal (promises, nexts); remove letters of dominated terms.

    Term ``(l1, p1, n1)`` dominates ``(l2, p2, n2)`` when ``p1`` is included in ``p2``
    and ``n1`` in ``n2`` (fewer promises, fewer obligations): on the letters of
    ``l1`` the second term is useless. Dominance is a strict order once equal keys
    are merged, so removing dominated letters all at once keeps every letter on
    some maximal term.
    """
    if len(terms) <= 1:
        return terms
    groups: dict[frozenset[Formula], dict[int, int]] = {}
    for letters, p, n in terms:
        g = groups.setdefault(n, {})
        g[p] = g.get(p, 0) | letters
    # a proper subset is shorter: scan only the keys before the first of n2's length
    keys = sorted(groups, key=len)
    shorter = [0] * len(keys)
    for i in range(1, len(keys)):
        same = len(keys[i]) == len(keys[i - 1])
        shorter[i] = shorter[i - 1] if same else i
    out: list[Term] = []
    for i, n2 in enumerate(keys):
        g2 = groups[n2]
        below = [groups[n1] for n1 in keys[: shorter[i]] if n1 <= n2]
        for p2, l2 in g2.items():
            cover = 0
            for g1 in (g2, *below):
                if len(g1) > (1 << p2.bit_count()):
                    q = p2  # enumerate the submasks of p2 instead of the group
                    while True:
                        hit = g1.get(q)
                        if hit is not None and (q != p2 or g1 is not g2):
                            cover |= hit
                        if q == 0:
                            break
                        q = (q - 1) & p2
                else:
                    for q, l1 in g1.items():
                        if q & ~p2 == 0 and (q != p2 or g1 is not g2):
                            cover |= l1
            rest = l2 & ~cover
            if rest:
                out.append((rest, p2, n2))
    return out


def build_tgba(
    f: Formula,
    atoms: tuple[str, ...],
    *,
    or_states: bool = True,
    split: bool = True,
    max_states: int = 0,
    builder: Builder | None = None,
) -> Tgba | None:
    """The TGBA of an NNF formula ``f`` over ``atoms`` (every atom of ``f`` must be listed).

    With ``or_states`` (the default) states are disjunctions of conjunctions, built
    by :func:`state_edges`; without, every term is its own edge to a conjunction.
    ``split`` (disjunctive states only) distributes lone disjunctions into disjuncts and
    adds the accepting self-loops of :func:`~ltlfleet.automata.or_states.safety_loops`;
    it helps some formulas and hurts others, so the translator tries both.
    With ``max_states > 0`` the construction gives up (returns None) beyond that size.
    ``builder`` shares the expansion tables between constructions over the same atoms.
    """
    b = Builder(atoms) if builder is None else builder
    if f is FALSE:
        return Tgba(len(atoms), 0, 0, ((),))
    no_loops: frozenset[State] = frozenset()
    while True:
        built = _construct(
            f, b, or_states=or_states, split=split, max_states=max_states, no_loops=no_loops
        )
        if built is None:
            return None
        raw, looped = built
        bad = unsound_loops(raw, looped)
        if not bad:
            break
        no_loops |= bad
    k = len(b.promise_ids)
    full_sets = (1 << k) - 1
    edges_t: tuple[tuple[EdgeT, ...], ...] = tuple(
        merge_parallel([(lt, full_sets & ~p, d) for lt, p, d in es]) for es in raw
    )
    return Tgba(len(atoms), k, 0, edges_t)




def _construct(
    f: Formula,
    b: Builder,
    *,
    or_states: bool,
    split: bool,
    max_states: int,
    no_loops: frozenset[State],
) -> tuple[RawEdges, dict[int, tuple[State, int]]] | None:
    """The raw edges ``(letters, promises, dst)`` and the states given safety loops."""
    start: State = frozenset((conjuncts(f),))
    if or_states:
        start = split_state(start) if split else start
    ids: dict[State, int] = {start: 0}
    raw: RawEdges = []
    looped: dict[int, tuple[State, int]] = {}
    queue: deque[State] = deque([start])
    while queue:
        state = queue.popleft()
        loops = 0
        if or_states and split and state not in no_loops:
            loops = safety_loops(state, b.state_terms(state), b.expand_state)
            if loops:
                looped[len(raw)] = (state, loops)
        edges = b.state_edges(state, or_states=or_states, split=split, loops=loops)
        out = []
        for letters, p, nexts in edges:
            d = ids.get(nexts)
            if d is None:
                d = ids[nexts] = len(ids)
                if max_states and d >= max_states:
                    return None
                check(b.budgets, "automaton_states", d + 1, what="LTL translation (tableau)")
                queue.append(nexts)
            out.append((letters, p, d))
        raw.append(out)
    return raw, looped
