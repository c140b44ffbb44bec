"""The product of a transition system with a Büchi automaton, compiled once per task.

Product state ``s = region * nb + b`` pairs a region with a Büchi state (``nb`` Büchi
states). There is an edge ``(r, b) -> (r', b')`` iff ``r -> r'`` is a move of the
transition system and ``b'`` is a successor of ``b`` on the label of the region
ENTERED, ``r'`` (DESIGN.md); its weight is the move's centre distance. A robot starting
in region ``r0`` reads ``r0``'s label first, so its first Büchi set is
``initial_buchi(r0)`` = the successors of the initial states on ``L(r0)``.

:class:`Task` holds the product as read-only arrays plus the potentials (see
:mod:`ltlfleet.planning.potentials`), and answers the controllers' questions
(``advance``, ``potential``, ``trap_regions``) in microseconds, caching per Büchi set.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from ltlfleet.automata import Buchi
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets, check
from ltlfleet.planning.potentials import potentials
from ltlfleet.planning.search import BoolArray, FloatArray, IntArray, nontrivial_scc
from ltlfleet.world.transition_system import TransitionSystem

_CACHE_LIMIT = 4096


def _frozen(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
    a.setflags(write=False)
    return a


def _freeze_csr(m: sp.csr_matrix) -> sp.csr_matrix:
    for arr in (m.data, m.indices, m.indptr):
        arr.setflags(write=False)
    return m


@dataclass(frozen=True, slots=True, eq=False)
class ProductGraph:
    """The product's edges as arrays and CSR matrices (forward and reversed)."""

    src: IntArray
    dst: IntArray
    weight: FloatArray
    forward: sp.csr_matrix
    reverse: sp.csr_matrix

    @staticmethod
    def build(src: IntArray, dst: IntArray, weight: FloatArray, n: int) -> ProductGraph:
        fwd = sp.csr_matrix((weight, (src, dst)), shape=(n, n))
        rev = sp.csr_matrix((weight, (dst, src)), shape=(n, n))
        return ProductGraph(
            _frozen(src), _frozen(dst), _frozen(weight), _freeze_csr(fwd), _freeze_csr(rev)
        )

    def without_regions(self, blocked: BoolArray, nb: int) -> ProductGraph:
        """The same graph without edges into or out of product states of blocked regions."""
        keep = ~(blocked[self.src // nb] | blocked[self.dst // nb])
        return ProductGraph.build(
            self.src[keep], self.dst[keep], self.weight[keep], self.forward.shape[0]
        )


@dataclass(frozen=True, slots=True, eq=False)
class Task:
    """A robot's task compiled against its transition system (product, potentials).

    ``values`` are the potentials V_P per product state; see :meth:`potential`.
    """

    ts: TransitionSystem
    nba: Buchi
    mask_id: IntArray  # per region, index of its distinct label mask
    succ: tuple[tuple[frozenset[int], ...], ...]  # succ[mask_id][b]
    graph: ProductGraph
    accepting: BoolArray  # per product state
    self_reachable: BoolArray  # per product state: accepting and on a cycle
    values: FloatArray  # V_P per product state
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)
    _tables: dict[tuple[float, frozenset[int]], Any] = field(default_factory=dict, repr=False)
    _value_list: list[float] = field(default_factory=list, repr=False)  # values, as Python floats

    def __post_init__(self) -> None:
        if not self._value_list:
            self._value_list.extend(self.values.tolist())

    @property
    def num_buchi(self) -> int:
        return self.nba.num_states

    @property
    def num_states(self) -> int:
        return self.ts.num_regions * self.nba.num_states

    @property
    def num_edges(self) -> int:
        return int(self.graph.src.size)

    def state(self, region: int, b: int) -> int:
        return region * self.nba.num_states + b

    def _remember(self, key: Any, value: Any) -> Any:
        if len(self._cache) >= _CACHE_LIMIT:
            self._cache.clear()
        self._cache[key] = value
        return value

    def initial_buchi(self, region: int) -> frozenset[int]:
        """The Büchi set after reading the start region's label from the initial states."""
        return self.advance(self.nba.initial, region)

    def advance(self, buchi: frozenset[int], region: int) -> frozenset[int]:
        """The Büchi set after entering ``region`` from Büchi set ``buchi`` (trackBuchiStates)."""
        m = int(self.mask_id[region])
        key = ("adv", buchi, m)
        hit = self._cache.get(key)
        if hit is None:
            row = self.succ[m]
            out: set[int] = set()
            for b in buchi:
                out |= row[b]
            hit = self._remember(key, frozenset(out))
        return hit  # type: ignore[no-any-return]

    def potential(self, region: int, buchi: frozenset[int]) -> float:
        """V_P(region, B) = min over b in B of V_P((region, b)); inf for an empty B.

        V_P((r, b)) is the length (metres, sum of centre distances) of a shortest product
        path from (r, b) to a self-reachable accepting product state (an accepting state
        on a product cycle); 0 at such a state, inf when none can be reached.
        """
        base = region * self.nba.num_states
        vals = self._value_list
        return min([vals[base + b] for b in buchi], default=float("inf"))

    def trap_regions(self, buchi: frozenset[int]) -> frozenset[int]:
        """Free regions r with advance(B, r) empty or potential(r, advance(B, r)) infinite.

        These are the regions a robot whose current Büchi set is ``B`` must never enter:
        once inside, no accepting run remains. Blocked regions are not listed (they are
        obstacles, not traps). Cached per Büchi set.
        """
        from ltlfleet.planning.traps import compute_trap_regions

        key = ("trap", buchi)
        hit = self._cache.get(key)
        if hit is None:
            hit = self._remember(key, compute_trap_regions(self, buchi))
        return hit  # type: ignore[no-any-return]

    def keeps_task(self, buchi: frozenset[int], route: tuple[int, ...]) -> bool:
        """Whether entering the regions of ``route`` in turn, from Büchi set ``buchi``,
        never leaves a Büchi set from which no accepting run remains."""
        for region in route:
            buchi = self.advance(buchi, region)
            if not self.potential(region, buchi) < float("inf"):
                return False
        return True

    def is_trap(self, region: int, buchi: frozenset[int]) -> bool:
        """Whether entering ``region`` from Büchi set ``buchi`` loses the task."""
        return self.potential(region, self.advance(buchi, region)) == float("inf")

    def region_values(self) -> FloatArray:
        """V_P as a (regions, Büchi states) read-only view."""
        return self.values.reshape(self.ts.num_regions, self.nba.num_states)


def _succ_tables(nba: Buchi, masks: IntArray) -> tuple[IntArray, list[int]]:
    distinct, inverse = np.unique(masks, return_inverse=True)
    return np.asarray(inverse, dtype=np.int64).reshape(-1), [int(m) for m in distinct]


SuccTable = tuple[tuple[frozenset[int], ...], ...]


def build_product(ts: TransitionSystem, nba: Buchi) -> tuple[IntArray, SuccTable, ProductGraph]:
    """Mask ids per region, Büchi successor tables per mask, and the product graph."""
    nb = nba.num_states
    masks = ts.label_masks(nba.atoms)
    mask_id, distinct = _succ_tables(nba, masks)
    succ = tuple(tuple(nba.successors_mask(b, m) for b in range(nb)) for m in distinct)
    coo = ts.adjacency.tocoo()
    t_src = np.asarray(coo.row, dtype=np.int64)
    t_dst = np.asarray(coo.col, dtype=np.int64)
    t_w = np.asarray(coo.data, dtype=np.float64)
    dst_mask = mask_id[t_dst]
    src_parts: list[IntArray] = []
    dst_parts: list[IntArray] = []
    w_parts: list[FloatArray] = []
    for k, row in enumerate(succ):
        pairs = np.array([(b, b2) for b in range(nb) for b2 in sorted(row[b])], dtype=np.int64)
        if pairs.size == 0:
            continue
        sel = np.nonzero(dst_mask == k)[0]
        if sel.size == 0:
            continue
        src_parts.append((t_src[sel, None] * nb + pairs[None, :, 0]).ravel())
        dst_parts.append((t_dst[sel, None] * nb + pairs[None, :, 1]).ravel())
        w_parts.append(np.repeat(t_w[sel], pairs.shape[0]))
    empty_i = np.zeros(0, dtype=np.int64)
    src = np.concatenate(src_parts) if src_parts else empty_i
    dst = np.concatenate(dst_parts) if dst_parts else empty_i
    w = np.concatenate(w_parts) if w_parts else np.zeros(0)
    graph = ProductGraph.build(src, dst, w, ts.num_regions * nb)
    return _frozen(mask_id), succ, graph


def _analyse(
    ts: TransitionSystem, nba: Buchi, mask_id: IntArray, succ: SuccTable, graph: ProductGraph
) -> Task:
    nb = nba.num_states
    acc_b = np.zeros(nb, dtype=bool)
    acc_b[list(nba.accepting)] = True
    accepting = np.tile(acc_b, ts.num_regions)
    self_reachable = accepting & nontrivial_scc(graph.forward)
    values = potentials(graph.reverse, np.nonzero(self_reachable)[0])
    return Task(
        ts, nba, mask_id, succ, graph, _frozen(accepting), _frozen(self_reachable), _frozen(values)
    )


def exclusive_regions(ts: TransitionSystem) -> tuple[str, ...]:
    """The region names that hold in their own region only: one exclusive atom group.

    Regions do not overlap, so at most one of these atoms is true in any label; the
    translator uses that to work over ``n + 1`` letters instead of ``2**n``. Extra
    labels (``charger``) are never in the group, nor a region name that some other
    region also carries as a label.
    """
    where: dict[str, list[int]] = {}
    for i, lab in enumerate(ts.labels):
        for a in lab:
            where.setdefault(a, []).append(i)
    return tuple(n for i, n in enumerate(ts.names) if where.get(n) == [i])


def compile_task(
    ts: TransitionSystem, nba: Buchi, *, budgets: Budgets = DEFAULT_BUDGETS, what: str = ""
) -> Task:
    """Build the product of ``ts`` and ``nba`` once, with its potentials.

    Each region's label is read against the guards once (no letter is enumerated); a
    product larger than ``budgets.product_states`` raises BudgetExceededError first.
    """
    check(
        budgets,
        "product_states",
        ts.num_regions * nba.num_states,
        what=what or f"product of {ts.num_regions} regions and {nba.num_states} Büchi states",
    )
    mask_id, succ, graph = build_product(ts, nba)
    return _analyse(ts, nba, mask_id, succ, graph)


def with_obstacles(task: Task, regions: frozenset[int] | set[int] | list[int]) -> Task:
    """The task after ``regions`` became permanent obstacles.

    The Büchi tables and label masks are reused and the product edges are masked, not
    rebuilt; the cycle structure and potentials are recomputed (they depend on all of it).
    """
    extra = frozenset(int(r) for r in regions) - task.ts.blocked
    if not extra:
        return task
    ts = task.ts.with_blocked(extra)
    blocked = np.zeros(ts.num_regions, dtype=bool)
    blocked[list(ts.blocked)] = True
    graph = task.graph.without_regions(blocked, task.nba.num_states)
    return _analyse(ts, task.nba, task.mask_id, task.succ, graph)
