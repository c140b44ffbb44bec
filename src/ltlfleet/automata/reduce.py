"""Language-preserving reductions: direct simulation quotient and little brothers.

State ``r`` *directly simulates* ``q`` (``q <= r``) when every edge
``q --L,M--> q'`` is matched, letter by letter, by edges ``r --L',M'--> r'`` with
``M`` included in ``M'`` and ``q' <= r'``. (For a state-based automaton, whose
marks are the acceptance of the source state, this is the usual direct
simulation: ``q`` accepting implies ``r`` accepting.) The largest such relation
is computed by refining the full relation until it is stable.

Two reductions follow (Somenzi & Bloem, CAV'00; Etessami, Wilke & Schuller):

* states that simulate each other are merged (their edges are joined);
* an edge to ``q'`` with marks ``M`` is useless on the letters of another edge
  of the same state to ``r' >= q'`` with marks ``M' >= M`` ("little brothers").
"""

from __future__ import annotations

from ltlfleet.automata.refine import MAX_LETTERS, initial_relation, refine_rows
from ltlfleet.automata.tgba import EdgeT, Tgba, merge_parallel, prune_useless, sccs

#: Above this many (pair x edge x edge) checks per refinement round the
#: simulation is skipped; the automaton is then already far beyond what the
#: benchmark formulas produce and the tableau is left as built.
WORK_BUDGET = 4_000_000
#: Above this many states (over at most ``refine.MAX_LETTERS`` letters) the largest
#: simulation is computed a row at a time (:func:`ltlfleet.automata.refine.refine_rows`),
#: which is faster there; below, pair by pair.
ROWS_STATES = 32


def simulation(aut: Tgba) -> list[int] | None:
    """For each state ``q`` the bit set of states that directly simulate it (or None if too big)."""
    if _too_big(aut):
        return None
    return _refine(aut.edges, _forward_start(aut))


def _too_big(aut: Tgba) -> bool:
    total = sum(len(es) for es in aut.edges)
    return total * total > WORK_BUDGET * 4


def _forward_start(aut: Tgba) -> list[int]:
    """The relation the forward refinement starts from (enabled letters, acceptance)."""
    enabled = [0] * aut.num_states
    for q, es in enumerate(aut.edges):
        for letters, _, _ in es:
            enabled[q] |= letters
    return initial_relation(enabled, aut.accepting if aut.state_based else frozenset(), None)


def _backward_start(aut: Tgba) -> list[int]:
    """The relation the reverse refinement starts from (entering letters, acceptance,
    initial state)."""
    entering = [0] * aut.num_states
    for es in aut.edges:
        for letters, _, d in es:
            entering[d] |= letters
    acc = aut.accepting if aut.state_based else frozenset()
    return initial_relation(entering, acc, aut.initial)


def reverse_simulation(aut: Tgba) -> list[int] | None:
    """For each state ``q`` the states that simulate it backwards (towards the initial state).

    ``r`` reverse-simulates ``q`` when ``q`` initial implies ``r`` initial, ``q``
    accepting implies ``r`` accepting, and every edge ``p --L,M--> q`` is matched by
    edges ``p' --L',M'--> r`` with ``M`` included in ``M'`` and ``p'`` reverse-simulating
    ``p``. States that reverse-simulate each other can be merged.
    """
    if _too_big(aut):
        return None
    return _reverse(aut, _backward_start(aut))


def _reverse(aut: Tgba, start: list[int]) -> list[int]:
    incoming: list[list[EdgeT]] = [[] for _ in range(aut.num_states)]
    for p, es in enumerate(aut.edges):
        for letters, m, d in es:
            incoming[d].append((letters, m, p))
    return _refine(tuple(merge_parallel(es) for es in incoming), start)


def _inert(aut: Tgba, start: list[int], forward: bool) -> bool:
    """Whether the quotient of the pruned ``aut`` by its largest simulation of this kind
    changes nothing, decided on the relation the refinement starts from (which
    contains that simulation): no two states simulate each other there, and (forward)
    no edge loses letters to a big brother there."""
    for q, row in enumerate(start):
        others = row & ~(1 << q)
        while others:
            low = others & -others
            others ^= low
            if start[low.bit_length() - 1] >> q & 1:
                return False
    return not forward or all(_prune_brothers(es, start, aut.all_sets) is es for es in aut.edges)


def _refine(edges: tuple[tuple[EdgeT, ...], ...], rel: list[int]) -> list[int]:
    """Largest simulation contained in ``rel`` for the edges given (worklist refinement).

    The row of ``q`` depends only on the rows of its successors, which lie in its own
    SCC or in SCCs below it. SCCs are therefore refined bottom-up, each to its fixpoint
    before the next: a row is final once its SCC is done, and a broken pair re-queues
    only predecessors inside its SCC (most states of a translated automaton are
    transient, so most pairs are checked once, not again whenever a successor's row
    shrinks). Per state ``q`` the worklist holds two bit sets of candidates ``r``: pairs
    never checked (every edge of ``q`` is tested) and pairs to check again, for which
    only the edges to the targets whose rows shrank since (``dirty``) are tested: the
    other edges' covers are unchanged, so they still match.
    """
    n = len(edges)
    full = [rel[q] & ~(1 << q) for q in range(n)]
    if not any(full):
        return rel
    letters = max((lt for es in edges for lt, _, _ in es), default=0)
    if n > ROWS_STATES and letters.bit_length() <= MAX_LETTERS:
        return refine_rows(edges, rel)  # the same relation, a row at a time
    again = [0] * n
    dirty = [0] * n
    pred, pred_bits, by_dst = _graph(edges)
    comp = sccs(n, [list(g) for g in by_dst])
    buckets: list[list[int]] = [[] for _ in range(max(comp, default=-1) + 1)]
    for q in range(n):
        if full[q]:
            buckets[comp[q]].append(q)
    memo: dict[tuple[int, int, int], int] = {}
    for c, active in enumerate(buckets):  # successors' SCCs have smaller indices
        while active:
            q = active.pop()
            while full[q] or again[q]:
                todo = ((full[q], edges[q]), (again[q] & ~full[q], _edges_to(by_dst[q], dirty[q])))
                full[q] = again[q] = dirty[q] = 0
                for bits, checks in todo:
                    while bits:
                        low = bits & -bits
                        bits ^= low
                        r = low.bit_length() - 1
                        if not rel[q] & low or _matches(checks, r, edges[r], rel, memo):
                            continue
                        rel[q] &= ~low
                        # pairs whose check used (q, r) must be checked again on their
                        # edges to q; predecessors in SCCs above are not checked yet
                        for q0 in pred[q]:
                            hit = pred_bits[r] & rel[q0] & ~(1 << q0)
                            if hit and comp[q0] == c:
                                dirty[q0] |= 1 << q
                                if not (full[q0] or again[q0]) and q0 != q:
                                    active.append(q0)
                                again[q0] |= hit
    return rel


def _graph(
    edges: tuple[tuple[EdgeT, ...], ...],
) -> tuple[list[list[int]], list[int], list[dict[int, list[EdgeT]]]]:
    """Predecessor lists and bit sets, and each state's edges grouped by target."""
    n = len(edges)
    pred: list[list[int]] = [[] for _ in range(n)]
    pred_bits = [0] * n
    by_dst: list[dict[int, list[EdgeT]]] = []
    for q, es in enumerate(edges):
        groups: dict[int, list[EdgeT]] = {}
        for e in es:
            d = e[2]
            group = groups.get(d)
            if group is None:
                groups[d] = [e]
                pred[d].append(q)
                pred_bits[d] |= 1 << q
            else:
                group.append(e)
        by_dst.append(groups)
    return pred, pred_bits, by_dst


def _edges_to(groups: dict[int, list[EdgeT]], targets: int) -> list[EdgeT]:
    """The edges (grouped by target) whose target is in the bit set ``targets``."""
    out: list[EdgeT] = []
    while targets:
        low = targets & -targets
        targets ^= low
        out += groups[low.bit_length() - 1]
    return out


def _matches(
    qe: tuple[EdgeT, ...] | list[EdgeT],
    r: int,
    re: tuple[EdgeT, ...],
    rel: list[int],
    memo: dict[tuple[int, int, int], int],
) -> bool:
    """Whether every edge of ``qe`` (edges of some ``q``) is matched by the edges ``re`` of ``r``.

    ``memo`` caches, per (r, marks, simulators of the target), the letters on which
    ``r`` matches; a relation row only shrinks, so a changed row is a new key.
    """
    for letters, m, d in qe:
        dsim = rel[d]
        key = (r, m, dsim)
        cover = memo.get(key)
        if cover is None:
            cover = 0
            for l2, m2, d2 in re:
                if dsim >> d2 & 1 and not m & ~m2:
                    cover |= l2
            memo[key] = cover
        if letters & ~cover:
            return False
    return True


def quotient(aut: Tgba, rel: list[int], *, brothers: bool = True, pruned: bool = False) -> Tgba:
    """Merge simulation-equivalent states and (forward relation) drop edges to little brothers.

    ``pruned`` says that ``aut`` is its own :func:`prune_useless` with its parallel
    edges joined (as every automaton the translator reduces is); a quotient that merges
    and drops nothing then returns ``aut`` itself without pruning it again.
    """
    n = aut.num_states
    rep = list(range(n))
    for q in range(1, n):
        below = rel[q] & ((1 << q) - 1)  # the first r < q with q <= r <= q, if any
        while below:
            low = below & -below
            r = low.bit_length() - 1
            if rel[r] >> q & 1:
                rep[q] = rep[r]
                break
            below ^= low
    members: dict[int, list[int]] = {}
    for q in range(n):
        members.setdefault(rep[q], []).append(q)
    merging = len(members) < n
    new_edges: list[tuple[EdgeT, ...]] = []
    for q in range(n):
        if rep[q] != q:
            new_edges.append(())
            continue
        if merging:
            joined = [(lt, m, rep[d]) for p in members[q] for lt, m, d in aut.edges[p]]
            merged = merge_parallel(joined)
        else:
            merged = aut.edges[q] if pruned else merge_parallel(aut.edges[q])
        new_edges.append(_prune_brothers(merged, rel, aut.all_sets) if brothers else merged)
    if pruned and not merging and all(a is b for a, b in zip(new_edges, aut.edges, strict=True)):
        return aut
    keep_edges = tuple(new_edges)
    acc = frozenset(rep[q] for q in aut.accepting)
    out = Tgba(aut.num_atoms, aut.num_sets, rep[aut.initial], keep_edges, aut.state_based, acc)
    return prune_useless(out, merged=True)


def _prune_brothers(es: tuple[EdgeT, ...], rel: list[int], all_sets: int) -> tuple[EdgeT, ...]:
    """Remove from each edge the letters of edges to simulating targets with more marks.

    ``es`` has one edge per (target, marks), as :func:`merge_parallel` leaves them.
    Returns ``es`` itself when nothing is removed.
    """
    if len(es) < 2:
        return es
    dsts = multi = 0  # targets, and targets of several edges
    for _, _, d in es:
        if dsts >> d & 1:
            multi |= 1 << d
        dsts |= 1 << d
    out: list[EdgeT] | None = None  # built from the first edge that loses letters
    for i, e in enumerate(es):
        letters, m, d = e
        sim = rel[d] & dsts & ~(1 << d)  # the other targets that simulate d
        if sim or multi >> d & 1:
            cover = 0
            for l2, m2, d2 in es:
                if m & ~m2 or (m2 == m if d2 == d else not sim >> d2 & 1):
                    continue
                cover |= l2
            rest = letters & ~cover
            if rest != letters:
                if out is None:
                    out = list(es[:i])
                if rest:
                    out.append((rest, m, d))
                continue
        if out is not None:
            out.append(e)
    return es if out is None else tuple(out)


def reduce_simulation(
    aut: Tgba, rounds: int = 4, *, reverse: bool = True, pruned: bool = False
) -> Tgba:
    """Alternate direct-simulation quotients (with little brothers) and reverse-simulation
    quotients until one of them changes nothing.

    A quotient by the largest simulation of its own kind leaves nothing for that kind
    to merge (the largest simulation of the quotient is the one it inherits; pruned
    little brothers are matched by their big brothers), so a kind is computed again
    only after the other kind has changed the automaton: without ``reverse``, one
    forward quotient is the fixpoint. ``pruned`` says that ``aut`` is its own
    :func:`prune_useless`, edges joined (saves pruning it again when nothing changes).
    """
    kinds = (True, False) if reverse else (True,)
    still = 0  # consecutive quotients that changed nothing
    step = 0
    while still < len(kinds) and step < 2 * rounds:
        forward = kinds[step % len(kinds)]
        step += 1
        if _too_big(aut):
            return aut
        start = _forward_start(aut) if forward else _backward_start(aut)
        known = pruned or step > 1  # aut is its own prune_useless
        if known and _inert(aut, start, forward):
            still += 1  # the quotient would return aut itself
            continue
        rel = _refine(aut.edges, start) if forward else _reverse(aut, start)
        before = _size(aut)
        aut = quotient(aut, rel, brothers=forward, pruned=known)
        still = still + 1 if _size(aut) == before else 1
    return aut


def _size(aut: Tgba) -> tuple[int, int]:
    return aut.num_states, sum(len(es) for es in aut.edges)


def merge_initial(aut: Tgba) -> Tgba:
    """Merge the initial state into another state, for a prefix-independent language.

    Call it only when ``a·w`` is accepted iff ``w`` is, for every letter ``a`` (a
    formula both eventual and universal, such as ``(G F a | F G b) & ...``). Then a
    state-based ``aut`` whose initial state ``q0`` has no incoming edge loses ``q0``: a
    state ``s`` takes over its edges and becomes initial, provided every edge of ``q0``
    that ``s`` does not already have leads to a state from which ``s`` is unreachable.
    A run of the result takes at most one such new edge (it never comes back to ``s``):
    if it takes none it is a run from ``s``, whose words satisfy the formula (``s`` is
    reachable, and the language is prefix-independent); if it takes one at position
    ``k``, it is a run from ``q0`` from ``k`` on, so the word's suffix, hence the word,
    satisfies the formula. Every run from ``q0`` is one from ``s``, so nothing is lost.
    """
    q0 = aut.initial
    n = aut.num_states
    if not aut.state_based or n < 2 or any(d == q0 for es in aut.edges for _, _, d in es):
        return aut
    preds: list[list[int]] = [[] for _ in range(n)]
    for p, es in enumerate(aut.edges):
        for _, _, d in es:
            preds[d].append(p)
    best: tuple[int, int, list[tuple[int, int]]] | None = None
    for s in range(n):
        if s == q0:
            continue
        reaches_s = _backward_reach(preds, s)
        own: dict[int, int] = {}
        for lt, _, d in aut.edges[s]:
            own[d] = own.get(d, 0) | lt
        extra = [(lt & ~own.get(d, 0), d) for lt, _, d in aut.edges[q0]]
        extra = [(lt, d) for lt, d in extra if lt]
        if all(not reaches_s >> d & 1 for _, d in extra) and (best is None or len(extra) < best[0]):
            best = (len(extra), s, extra)
    if best is None:
        return aut
    _, s, extra = best
    mark = 1 if s in aut.accepting else 0
    edges = [list(es) for es in aut.edges]
    edges[s] = list(merge_parallel([*edges[s], *((lt, mark, d) for lt, d in extra)]))
    edges[q0] = []
    merged = Tgba(
        aut.num_atoms, aut.num_sets, s, tuple(tuple(es) for es in edges), True, aut.accepting - {q0}
    )
    return prune_useless(merged)


def _backward_reach(preds: list[list[int]], target: int) -> int:
    """Bit set of the states from which ``target`` is reachable (``target`` included)."""
    seen = 1 << target
    stack = [target]
    while stack:
        q = stack.pop()
        for p in preds[q]:
            if not seen >> p & 1:
                seen |= 1 << p
                stack.append(p)
    return seen
