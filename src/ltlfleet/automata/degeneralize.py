"""TGBA to state-based Büchi automaton, SCC by SCC.

The classic construction pairs each state with a *level*: the index of the next
acceptance set the run waits for; a state is accepting at the top level, which
is entered when the last set has been seen, and levels jump over every set the
edge already carries. Three refinements keep the result small:

* Only accepting SCCs get levels. States of an SCC whose internal edges miss
  some acceptance set can never lie on an accepting cycle and get one copy;
  SCCs whose internal edges carry every set get one, accepting, copy.
* Inside an accepting SCC only the *relevant* sets count: a set carried by every
  internal edge is seen on every step and is dropped from the level order.
* Entering an SCC (from outside, or initially) reuses any copy of the target
  state that exists already instead of creating a new level (any entry level is
  correct, since an accepting run must cycle through all levels anyway).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from ltlfleet.automata.tgba import EdgeT, Tgba, scc_info


def _order(relevant: int, rank: tuple[int, ...] | None) -> list[int]:
    sets = [i for i in range(relevant.bit_length()) if relevant >> i & 1]
    if rank is not None:
        sets.sort(key=lambda i: rank[i])
    return sets


def _drop_implied(relevant: int, carriers: list[int]) -> int:
    """Drop set ``i`` when some other relevant set's edges all carry ``i`` too.

    A cycle that sees set ``j`` infinitely often then sees ``i`` as often, so only
    ``j`` needs a level (of two sets with the same edges, the first is kept).
    """
    sets = [i for i in range(len(carriers)) if relevant >> i & 1]
    for i in sets:
        for j in sets:
            if i == j or not relevant >> j & 1:
                continue
            cj, ci = carriers[j], carriers[i]
            if cj & ~ci == 0 and (cj != ci or j < i):
                relevant &= ~(1 << i)
                break
    return relevant


def _drop_unavoidable(aut: Tgba, comp: list[int], c: int, relevant: int) -> int:
    """Drop set ``i`` when every cycle of SCC ``c`` takes an edge carrying ``i``.

    That is the case when the SCC without its ``i``-edges is acyclic; then any run
    staying in the SCC sees ``i`` infinitely often and needs no level for it.
    """
    states = [q for q in range(aut.num_states) if comp[q] == c]
    for i in range(aut.num_sets):
        if not relevant >> i & 1:
            continue
        bit = 1 << i
        indeg = dict.fromkeys(states, 0)
        succ: dict[int, list[int]] = {q: [] for q in states}
        for q in states:
            for _, m, d in aut.edges[q]:
                if comp[d] == c and not m & bit:
                    succ[q].append(d)
                    indeg[d] += 1
        stack = [q for q in states if indeg[q] == 0]
        removed = 0
        while stack:
            q = stack.pop()
            removed += 1
            for d in succ[q]:
                indeg[d] -= 1
                if indeg[d] == 0:
                    stack.append(d)
        if removed == len(states):
            relevant &= ~bit
    return relevant


@dataclass(frozen=True, slots=True)
class Levels:
    """What degeneralization needs of a TGBA's SCCs, independent of entry mode and order.

    ``relevant[c]`` is None for an SCC that is not accepting, else the bit set of the
    acceptance sets that need a level in it (0: every state accepting); ``needs_levels``
    is whether some accepting SCC's internal edges miss a set (else the entry level
    cannot matter).
    """

    comp: tuple[int, ...]
    relevant: tuple[int | None, ...]
    needs_levels: bool

    def orders(self, rank: tuple[int, ...] | None) -> tuple[tuple[int, ...] | None, ...]:
        """Per SCC, the level order for ``rank`` (None: not accepting)."""
        return tuple(None if r is None else tuple(_order(r, rank)) for r in self.relevant)


def levels(aut: Tgba) -> Levels:
    """The SCC analysis of :func:`degeneralize`, to share between its variants."""
    comp, marks, cyclic = scc_info(aut)
    ncomp = len(marks)
    inter = [aut.all_sets] * ncomp
    # per SCC and set: bit mask of the internal edges carrying the set
    carriers = [[0] * aut.num_sets for _ in range(ncomp)]
    index = 0
    for s, es in enumerate(aut.edges):
        for _, m, d in es:
            if comp[d] == comp[s]:
                c = comp[s]
                inter[c] &= m
                for i in range(aut.num_sets):
                    if m >> i & 1:
                        carriers[c][i] |= 1 << index
            index += 1
    relevant: list[int | None] = []
    needs = False
    for c in range(ncomp):
        if not cyclic[c] or marks[c] != aut.all_sets:
            relevant.append(None)
            continue
        needs = needs or inter[c] != aut.all_sets
        rel = _drop_implied(aut.all_sets & ~inter[c], carriers[c])
        relevant.append(_drop_unavoidable(aut, comp, c, rel))
    return Levels(tuple(comp), tuple(relevant), needs)


def has_levels(aut: Tgba) -> bool:
    """Whether some accepting SCC needs levels (else the entry level does not matter)."""
    return levels(aut).needs_levels


def degeneralize(
    aut: Tgba,
    *,
    entry: str = "top",
    rank: tuple[int, ...] | None = None,
    prepared: Levels | None = None,
) -> Tgba:
    """A state-based Büchi automaton with the language of ``aut`` (one acceptance mark).

    ``entry`` picks the level at which a run enters an accepting SCC the first time:
    ``"top"`` (the accepting copy), ``"advance"`` (level 0 advanced over the marks of
    the entering edge) or ``"zero"``. All are correct; which is smallest varies.
    ``rank`` orders the acceptance sets in the levels (default: by index).
    ``prepared`` is ``levels(aut)`` when the caller has it already.
    """
    lv = levels(aut) if prepared is None else prepared
    comp = lv.comp
    orders = lv.orders(rank)
    ids: dict[tuple[int, int], int] = {}
    first_copy: dict[int, int] = {}
    pairs: list[tuple[int, int]] = []
    queue: deque[tuple[int, int]] = deque()

    def top(q: int) -> int:
        o = orders[comp[q]]
        return 0 if o is None else len(o)

    def get(q: int, lvl: int) -> int:
        key = (q, lvl)
        i = ids.get(key)
        if i is None:
            i = ids[key] = len(pairs)
            pairs.append(key)
            queue.append(key)
            first_copy.setdefault(q, lvl)
        return i

    def enter(q: int, m: int) -> int:
        lvl = first_copy.get(q)
        if lvl is not None:
            return lvl
        o = orders[comp[q]]
        if not o:
            return 0
        if entry == "top":
            return len(o)
        j = 0
        while entry == "advance" and j < len(o) and m >> o[j] & 1:
            j += 1
        return j

    get(aut.initial, enter(aut.initial, 0))
    out_edges: list[tuple[EdgeT, ...]] = []
    accepting: set[int] = set()
    while queue:
        q, lvl = queue.popleft()
        src = ids[(q, lvl)]  # states are numbered in queue order: src == len(out_edges)
        o = orders[comp[q]]
        acc = o is not None and lvl == len(o)
        if acc:
            accepting.add(src)
        # edges to the same copy are joined as they come (what merge_parallel would do:
        # first-seen order, empty letter sets dropped; a state's edges share one mark)
        row: dict[int, int] = {}
        for letters, m, d in aut.edges[q]:
            if comp[d] != comp[q] or o is None or not o:
                dl = enter(d, m) if comp[d] != comp[q] else (0 if o is None else top(d))
            else:
                j = 0 if lvl == len(o) else lvl
                while j < len(o) and m >> o[j] & 1:
                    j += 1
                dl = j
            t = get(d, dl)
            if letters:
                row[t] = row.get(t, 0) | letters
        mark = 1 if acc else 0
        out_edges.append(tuple((lt, mark, t) for t, lt in row.items()))
    return Tgba(aut.num_atoms, 1, 0, tuple(out_edges), True, frozenset(accepting))
