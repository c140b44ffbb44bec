"""Disjunctive tableau states (Couvreur's construction): their edges from an expansion.

A disjunctive state is a set of conjunctions (each a frozenset of NNF formulas) read
as their disjunction. :func:`state_edges` turns the expansion of such a state (the
terms of all its disjuncts, see :mod:`ltlfleet.automata.tableau`) into edges to other
disjunctive states; :func:`split_state` and :func:`safety_loops` are the two optional
refinements the translator tries with and without.
"""

from __future__ import annotations

from collections.abc import Callable

from ltlfleet.automata.tgba import sccs
from ltlfleet.logic.formula import TRUE, Formula, Op

Term = tuple[int, int, frozenset[Formula]]  # (letters, promise mask, next obligations)

EMPTY: frozenset[Formula] = frozenset()


def conjuncts(f: Formula) -> frozenset[Formula]:
    """The state of a formula: the set of its top-level conjuncts (``true`` is empty)."""
    if f is TRUE:
        return EMPTY
    return frozenset(f.children) if f.op is Op.AND else frozenset((f,))


State = frozenset[frozenset[Formula]]  # a disjunction of conjunctions

#: Disjunctive states also get edges for unions of promise sets, up to this many sets.
MAX_PROMISE_SETS = 16


def antichain(sets: list[frozenset[Formula]]) -> State:
    """The disjunction of ``sets`` without disjuncts that imply another one (supersets)."""
    if len(sets) == 1:
        return frozenset(sets)
    uniq = sorted(set(sets), key=len)
    keep: list[frozenset[Formula]] = []
    for s in uniq:
        if not any(k <= s for k in keep):
            keep.append(s)
    return frozenset(keep)


def letter_classes(terms: list[Term]) -> list[tuple[int, list[int]]]:
    """Split the letters into classes on which the same terms apply."""
    total = 0
    union = 0
    for lt, _, _ in terms:
        total += lt.bit_count()
        union |= lt
    if total == union.bit_count():  # pairwise disjoint: one class per term
        return [(lt, [i]) for i, (lt, _, _) in enumerate(terms)]
    classes: list[tuple[int, list[int]]] = []
    for i, (lt, _, _) in enumerate(terms):
        nxt: list[tuple[int, list[int]]] = []
        rest = lt
        for c, idx in classes:
            inside = c & lt
            if inside:
                nxt.append((inside, [*idx, i]))
                outside = c & ~lt
                if outside:
                    nxt.append((outside, idx))
                rest &= ~c
            else:
                nxt.append((c, idx))
        if rest:
            nxt.append((rest, [i]))
        classes = nxt
    return classes


def split_state(state: State) -> State:
    """Disjuncts that are a lone disjunction become one disjunct per operand."""
    if not any(len(n) == 1 and next(iter(n)).op is Op.OR for n in state):
        return state
    parts: list[frozenset[Formula]] = []
    for n in state:
        if len(n) == 1 and (g := next(iter(n))).op is Op.OR:
            parts.extend(conjuncts(c) for c in g.children)
        else:
            parts.append(n)
    return antichain(parts)


def safety_loops(
    state: State, terms: list[Term], expand_state: Callable[[frozenset[Formula]], list[Term]]
) -> int:
    """Letters on which a disjunctive state may loop on itself with every mark.

    If a disjunct ``N`` of the state is a conjunction of ``G b`` (``b``
    propositional), its one term loops on ``N`` without promises, and no other term
    leads to ``N`` or a stronger conjunction, then a run that stays in the state
    forever keeps the ``N`` thread alive from the moment it entered, and that thread
    is accepting. On ``N``'s letters the state can therefore loop to itself,
    keeping all its disjuncts, as an accepting edge (``F a | G b`` is then 3 states).
    """
    if len(state) < 2:
        return 0
    loops = 0
    for n in state:
        if not n or not all(c.op is Op.G and c.children[0].is_propositional() for c in n):
            continue
        # The loop letters are those of N's OWN term: the merged term of the state
        # that leads to N may also carry letters of other disjuncts (F(X G b) leads
        # to G b on letters where b fails), on which the N thread is dead.
        own = expand_state(n)
        if len(own) != 1 or own[0][1] != 0 or own[0][2] != n:
            continue
        if any(n <= t[2] and not (t[2] == n and t[1] == 0) for t in terms):
            continue
        loops |= own[0][0]
    return loops


def state_edges(
    terms: list[Term], loops: int = 0, state: State | None = None
) -> list[tuple[int, int, State]]:
    """Edges ``(letters, promises, destination)`` of a state from its expansion.

    On each letter class, for each promise set ``P`` of an applicable term (and each
    union of such sets), one edge
    goes to the disjunction of the obligations of every applicable term whose promises
    are included in ``P`` (Couvreur's construction): the run keeps every alternative
    that is at least as good for acceptance, which merges states that a per-term
    construction would keep apart.
    """
    out: list[tuple[int, int, State]] = []
    dsts: dict[tuple[int, ...], State] = {}  # per set of chosen terms (classes share them)
    for letters, idx in letter_classes(terms):
        ps = {terms[i][1] for i in idx}
        if letters & loops:
            every = antichain([terms[i][2] for i in idx])
            if every == state and letters & ~loops == 0:
                out.append((letters, 0, every))
                continue
        # unions of promise sets: edges that keep more alternatives (sound for any set)
        closed = set(ps)
        for p in ps:
            for q in list(closed):
                closed.add(p | q)
        if len(closed) <= MAX_PROMISE_SETS:
            ps = closed
        for p in ps:
            chosen = tuple(i for i in idx if terms[i][1] & ~p == 0)
            dst = dsts.get(chosen)
            if dst is None:
                dst = dsts[chosen] = antichain([terms[i][2] for i in chosen])
            out.append((letters, p, dst))
    return out


RawEdges = list[list[tuple[int, int, int]]]  # per state: (letters, promises, target)


def unsound_loops(raw: RawEdges, looped: dict[int, tuple[State, int]]) -> frozenset[State]:
    """States whose accepting safety loops could be taken by a run that does not stay.

    The marks of a safety loop (see :func:`~ltlfleet.automata.or_states.safety_loops`) are
    justified only for a run that stays in the state forever reading loop letters. That
    is the only way to take the loop infinitely often when the state's SCC is the state
    alone and every edge from the state back to itself is a loop edge (no promises, loop
    letters only).
    """
    if not looped:
        return frozenset()
    succ = [[d for _, _, d in es] for es in raw]
    comp = sccs(len(raw), succ)
    size: dict[int, int] = {}
    for c in comp:
        size[c] = size.get(c, 0) + 1
    bad = []
    for s, (state, loops) in looped.items():
        alone = size[comp[s]] == 1
        clean = all(p == 0 and lt & ~loops == 0 for lt, p, d in raw[s] if d == s)
        if not (alone and clean):
            bad.append(state)
    return frozenset(bad)
