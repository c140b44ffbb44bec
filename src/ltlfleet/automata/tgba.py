"""The translator's working automaton: transition-based generalized Büchi.

``edges[s]`` holds ``(letters, marks, dst)`` triples: the letter set (see
:mod:`ltlfleet.automata.letters`), a bit mask of the acceptance sets the edge
belongs to, and the target. A run is accepting when, for every set
``i < num_sets``, it takes edges marked ``i`` infinitely often.

A state-based Büchi automaton is represented in the same type with
``state_based=True`` and ``num_sets == 1``: every edge leaving an accepting
state carries mark 1, every other edge carries 0, so the reductions written for
marks on edges serve both kinds.
"""

from __future__ import annotations

from dataclasses import dataclass

EdgeT = tuple[int, int, int]  # (letters, marks, dst)


@dataclass(frozen=True, slots=True)
class Tgba:
    """A TGBA (or, with ``state_based``, a state-based BA) over letter sets."""

    num_atoms: int
    num_sets: int
    initial: int
    edges: tuple[tuple[EdgeT, ...], ...]
    state_based: bool = False
    accepting: frozenset[int] = frozenset()

    @property
    def num_states(self) -> int:
        return len(self.edges)

    @property
    def all_sets(self) -> int:
        return (1 << self.num_sets) - 1


def merge_parallel(edges: list[EdgeT] | tuple[EdgeT, ...]) -> tuple[EdgeT, ...]:
    """Join edges with the same (marks, dst) by or-ing their letters; drop empty ones."""
    acc: dict[tuple[int, int], int] = {}
    for letters, marks, dst in edges:
        if letters:
            key = (dst, marks)
            old = acc.get(key)
            acc[key] = letters if old is None else old | letters
    if len(acc) == len(edges):  # nothing empty, nothing parallel: the edges as given
        return edges if isinstance(edges, tuple) else tuple(edges)
    return tuple((lt, m, d) for (d, m), lt in acc.items())


def sccs(n: int, succ: list[list[int]]) -> list[int]:
    """Tarjan's algorithm, iterative: the SCC index of every state.

    SCCs are numbered in the order they complete, so an SCC's successors have
    smaller indices (reverse topological order).
    """
    index = [-1] * n
    low = [0] * n
    comp = [-1] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    ncomp = 0
    for root in range(n):
        if index[root] != -1:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        work = [(root, iter(succ[root]))]
        while work:
            v, it = work[-1]
            for w in it:
                if index[w] == -1:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, iter(succ[w])))
                    break
                if on_stack[w] and index[w] < low[v]:
                    low[v] = index[w]
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    if low[v] < low[u]:
                        low[u] = low[v]
                if low[v] == index[v]:
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp[w] = ncomp
                        if w == v:
                            break
                    ncomp += 1
    return comp


def scc_info(aut: Tgba) -> tuple[list[int], list[int], list[bool]]:
    """(scc of each state, union of marks on internal edges per SCC, non-trivial per SCC)."""
    n = aut.num_states
    succ = [[d for _, _, d in es] for es in aut.edges]
    comp = sccs(n, succ)
    ncomp = max(comp, default=-1) + 1
    marks = [0] * ncomp
    cyclic = [False] * ncomp
    for s, es in enumerate(aut.edges):
        c = comp[s]
        for _, m, d in es:
            if comp[d] == c:
                cyclic[c] = True
                marks[c] |= m
    return comp, marks, cyclic


def restrict(aut: Tgba, keep: list[bool], *, merged: bool = False) -> Tgba:
    """The sub-automaton on states with ``keep[s]``, renumbered from the initial state (BFS).

    Parallel edges are joined (:func:`merge_parallel`) unless ``merged`` says that every
    state's edges already are (renumbering and dropping states cannot make new ones).
    """
    if not keep[aut.initial]:
        return Tgba(aut.num_atoms, aut.num_sets, 0, ((),), aut.state_based, frozenset())
    order = [aut.initial]
    new = {aut.initial: 0}
    i = 0
    while i < len(order):
        s = order[i]
        i += 1
        for _, _, d in aut.edges[s]:
            if keep[d] and d not in new:
                new[d] = len(order)
                order.append(d)
    if len(order) == aut.num_states and all(s == i for i, s in enumerate(order)):
        if merged:
            return aut
        edges = tuple(merge_parallel(es) for es in aut.edges)  # numbering unchanged
        if aut.initial == 0 and all(a is b for a, b in zip(edges, aut.edges, strict=True)):
            return aut
    elif merged:
        edges = tuple(
            tuple((lt, m, new[d]) for lt, m, d in aut.edges[s] if d in new) for s in order
        )
    else:
        edges = tuple(
            merge_parallel([(lt, m, new[d]) for lt, m, d in aut.edges[s] if d in new])
            for s in order
        )
    acc = frozenset(new[s] for s in aut.accepting if s in new)
    return Tgba(aut.num_atoms, aut.num_sets, 0, edges, aut.state_based, acc)


def prune_useless(aut: Tgba, *, merged: bool = False) -> Tgba:
    """Drop unreachable states and states from which no accepting cycle is reachable.

    ``merged``: the edges are already joined by (target, marks) (see :func:`restrict`).
    """
    comp, marks, cyclic = scc_info(aut)
    ncomp = len(marks)
    good = [cyclic[c] and marks[c] == aut.all_sets for c in range(ncomp)]
    # SCC indices are reverse topological: successors have smaller indices.
    live = list(good)
    succ_comp: list[set[int]] = [set() for _ in range(ncomp)]
    for s, es in enumerate(aut.edges):
        for _, _, d in es:
            if comp[d] != comp[s]:
                succ_comp[comp[s]].add(comp[d])
    for c in range(ncomp):
        if not live[c] and any(live[d] for d in succ_comp[c]):
            live[c] = True
    keep = [live[comp[s]] for s in range(aut.num_states)]
    return restrict(aut, keep, merged=merged)


def letter_blocks(auts: list[Tgba], limit: int) -> tuple[int, ...] | None:
    """The coarsest partition of the letters that every edge guard of ``auts`` respects.

    Letters in one block are told apart by no guard, so the automata can work on
    block sets instead of letter sets (far smaller integers when many atoms only
    occur together, e.g. ``G !(o1 | ... | o10)``). None when more than ``limit``
    blocks would be needed.
    """
    if not auts:
        return None
    full = (1 << (1 << auts[0].num_atoms)) - 1
    blocks = [full]
    seen: set[int] = set()
    for aut in auts:
        for es in aut.edges:
            for letters, _, _ in es:
                if letters in seen or letters == full:
                    continue
                seen.add(letters)
                nxt = []
                for b in blocks:
                    inside = b & letters
                    if inside and inside != b:
                        nxt += [inside, b & ~letters]
                    else:
                        nxt.append(b)
                blocks = nxt
                if len(blocks) > limit:
                    return None
    return tuple(blocks)


def compress(aut: Tgba, blocks: tuple[int, ...]) -> Tgba:
    """``aut`` over block sets: bit ``j`` stands for ``blocks[j]`` (see :func:`letter_blocks`)."""

    # a letter set is a union of blocks: test each block at one representative letter
    reps = [(b & -b).bit_length() - 1 for b in blocks]
    size = ((1 << aut.num_atoms) + 7) // 8
    cache: dict[int, int] = {}

    def pack(letters: int) -> int:
        hit = cache.get(letters)
        if hit is None:
            raw = letters.to_bytes(size, "little")
            hit = 0
            for j, r in enumerate(reps):
                if raw[r >> 3] >> (r & 7) & 1:
                    hit |= 1 << j
            cache[letters] = hit
        return hit

    edges = tuple(tuple((pack(lt), m, d) for lt, m, d in es) for es in aut.edges)
    return Tgba(aut.num_atoms, aut.num_sets, aut.initial, edges, aut.state_based, aut.accepting)


def unpack(packed: int, blocks: tuple[int, ...]) -> int:
    """The letter set of a block set."""
    out = 0
    while packed:
        low = packed & -packed
        out |= blocks[low.bit_length() - 1]
        packed ^= low
    return out
