"""The transition system of a workspace: regions as states, moves between neighbours.

A move ``i -> j`` exists when regions ``i`` and ``j`` are adjacent and both are free;
its weight is the distance between their centres, metres. Grids are 4-connected (the
default) or 8-connected; a diagonal move is allowed only when both cells it would cut
past are free, so it never cuts the corner of a blocked cell. Polygon regions are
adjacent to any region they share an edge with. There are no self-loops: a plan is a
sequence of moves, each to a different region.

A polygon move ``i -> j`` also has two *via points* (:meth:`TransitionSystem.via_points`):
the midpoint of the boundary the two regions share, moved into ``i`` and into ``j``
along the edge's normal by half the distance of that region's centre to the edge (at
most ``_VIA_DEPTH_M``). The straight line between two polygon centroids can cut a third
region (a corridor's centroid far from the door of a bay); the route centre -> via ->
via -> centre crosses the shared edge head-on at its middle, well off other regions.

Every move also knows its *side regions* (:meth:`TransitionSystem.side_regions`): the
other regions its route (the centre-to-centre segment, through the via point if there
is one) touches. A grid diagonal passes the corner point of its two orthogonal cells,
so a robot tracking it with any heading error may enter one of them.
The task-aware filter :mod:`ltlfleet.planning.drivable` keeps a move only where
entering its side regions is harmless for the task.

The adjacency is a ``scipy.sparse.csr_matrix`` (rows are sources), read-only.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar, cast

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from ltlfleet.geometry import Point, distance_segment_shape
from ltlfleet.world.polygons import adjacent_pairs, shared_edge
from ltlfleet.world.regions import Workspace

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

T = TypeVar("T")

_TOUCH_M = 1e-9  # a segment this close to a region touches it (shared corners and edges)
_VIA_DEPTH_M = 0.5  # how far before the shared edge a polygon move's route turns to cross it


def _readonly(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, slots=True, eq=False)
class TransitionSystem:
    """Regions, their labels and centres, and the weighted moves between free regions."""

    names: tuple[str, ...]
    labels: tuple[frozenset[str], ...]
    centres: FloatArray
    adjacency: sp.csr_matrix
    blocked: frozenset[int] = frozenset()
    connectivity: int = 4
    sides: dict[tuple[int, int], tuple[int, ...]] = field(default_factory=dict)
    vias: dict[tuple[int, int], tuple[tuple[float, float], ...]] = field(default_factory=dict)
    _index: dict[str, int] = field(default_factory=dict, repr=False)
    _carriers: dict[str, IntArray] = field(default_factory=dict, repr=False)
    _derived: dict[Callable[..., Any], Any] = field(default_factory=dict, repr=False, init=False)

    def __post_init__(self) -> None:
        n = len(self.names)
        if len(self.labels) != n or self.centres.shape != (n, 2) or self.adjacency.shape != (n, n):
            raise ValueError("names, labels, centres and adjacency disagree on the region count")
        self._index.update({name: i for i, name in enumerate(self.names)})

    @property
    def num_regions(self) -> int:
        return len(self.names)

    @property
    def num_moves(self) -> int:
        return int(self.adjacency.nnz)

    @property
    def atoms(self) -> frozenset[str]:
        out: set[str] = set()
        for lab in self.labels:
            out |= lab
        return frozenset(out)

    def index_of(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"no region named {name!r}") from None

    def neighbours(self, i: int) -> IntArray:
        """Regions reachable from ``i`` in one move."""
        a = self.adjacency
        return np.asarray(a.indices[a.indptr[i] : a.indptr[i + 1]], dtype=np.int64)

    def move_cost(self, i: int, j: int) -> float:
        """Centre distance of the move ``i -> j``; inf if there is no such move."""
        a = self.adjacency
        row = a.indices[a.indptr[i] : a.indptr[i + 1]]
        hit = np.nonzero(row == j)[0]
        return float(a.data[a.indptr[i] + hit[0]]) if hit.size else float("inf")

    def is_free(self, i: int) -> bool:
        return i not in self.blocked

    def regions_with(self, atom: str) -> tuple[int, ...]:
        return tuple(int(i) for i in self.carriers(atom))

    def carriers(self, atom: str) -> IntArray:
        """Indices of the regions whose label contains ``atom`` (an index built once)."""
        hit = self._carriers.get(atom)
        if hit is None:
            idx = [i for i, lab in enumerate(self.labels) if atom in lab]
            hit = self._carriers[atom] = _readonly(np.array(idx, dtype=np.int64))
        return hit

    def derived(self, compute: Callable[[TransitionSystem], T]) -> T:
        """``compute(self)``, computed once per transition system and then kept.

        For facts another layer derives from the (immutable) graph, such as its cut
        vertices: a run that changes its map installs a new transition system, so a
        fact kept here can never go stale. ``compute`` must be a pure function of the
        transition system and return an immutable value.
        """
        if compute not in self._derived:
            self._derived[compute] = compute(self)
        return cast(T, self._derived[compute])

    def label_masks(self, atoms: Sequence[str]) -> IntArray:
        """Per region, the bit mask of its label over ``atoms`` (bit k = atoms[k])."""
        bit = {a: 1 << k for k, a in enumerate(atoms)}
        wanted = frozenset(bit)
        masks = np.zeros(self.num_regions, dtype=np.int64)
        for i, lab in enumerate(self.labels):
            if not wanted.isdisjoint(lab):
                masks[i] = sum(bit[a] for a in lab & wanted)
        return masks

    def side_regions(self, i: int, j: int) -> tuple[int, ...]:
        """The regions other than ``i`` and ``j`` that the move ``i -> j`` passes (touches)."""
        return self.sides.get((i, j), ())

    def via_points(self, i: int, j: int) -> tuple[tuple[float, float], ...]:
        """The route of the move ``i -> j`` between the centres (polygons; else empty)."""
        return self.vias.get((i, j), ())

    def with_moves_removed(self, moves: Iterable[tuple[int, int]]) -> TransitionSystem:
        """A copy without the moves ``(i, j)`` listed (the regions stay)."""
        drop = {(int(i), int(j)) for i, j in moves}
        if not drop:
            return self
        coo = self.adjacency.tocoo()
        keep = np.array(
            [(int(r), int(c)) not in drop for r, c in zip(coo.row, coo.col, strict=True)],
            dtype=bool,
        )
        adj = sp.csr_matrix(
            (coo.data[keep], (coo.row[keep], coo.col[keep])), shape=self.adjacency.shape
        )
        _freeze(adj)
        sides = {m: s for m, s in self.sides.items() if m not in drop}
        return TransitionSystem(
            self.names, self.labels, self.centres, adj, self.blocked, self.connectivity, sides,
            {m: v for m, v in self.vias.items() if m not in drop},
        )  # fmt: skip

    def path_cost(self, path: Sequence[int]) -> float:
        return float(sum(self.move_cost(a, b) for a, b in itertools.pairwise(path)))

    def with_blocked(self, regions: Iterable[int]) -> TransitionSystem:
        """A copy where ``regions`` are blocked too: their moves are removed, and so are the
        moves whose route passes them (a diagonal past a newly blocked corner)."""
        extra = frozenset(int(r) for r in regions) - self.blocked
        if not extra:
            return self
        masked = TransitionSystem(
            self.names,
            self.labels,
            self.centres,
            _mask_adjacency(self.adjacency, extra),
            self.blocked | extra,
            self.connectivity,
            {m: s for m, s in self.sides.items() if extra.isdisjoint(m)},
            {m: v for m, v in self.vias.items() if extra.isdisjoint(m)},
        )
        passing = [m for m, s in masked.sides.items() if not extra.isdisjoint(s)]
        return masked.with_moves_removed(passing)


def _mask_adjacency(adj: sp.csr_matrix, blocked: Iterable[int]) -> sp.csr_matrix:
    keep = np.ones(adj.shape[0], dtype=bool)
    keep[list(blocked)] = False
    coo = adj.tocoo()
    m = keep[coo.row] & keep[coo.col]
    out = sp.csr_matrix((coo.data[m], (coo.row[m], coo.col[m])), shape=adj.shape)
    _freeze(out)
    return out


def _freeze(m: sp.csr_matrix) -> None:
    for arr in (m.data, m.indices, m.indptr):
        arr.setflags(write=False)


def _grid_sides(
    src: IntArray, dst: IntArray, first: int, cols: int
) -> dict[tuple[int, int], tuple[int, ...]]:
    """The two orthogonal cells of every diagonal grid move (the cells its corner touches)."""
    out: dict[tuple[int, int], tuple[int, ...]] = {}
    for a, b in zip(src.tolist(), dst.tolist(), strict=True):
        ra, ca = divmod(a - first, cols)
        rb, cb = divmod(b - first, cols)
        if ra != rb and ca != cb:
            out[(a, b)] = (ra * cols + cb + first, rb * cols + ca + first)
    return out


def _via(a: Point, b: Point, edge: tuple[Point, Point]) -> tuple[Point, Point]:
    """The via points of the move from centre ``a`` to centre ``b`` across ``edge``."""
    p, q = edge
    mx, my = (p.x_m + q.x_m) / 2.0, (p.y_m + q.y_m) / 2.0
    ex, ey = q.x_m - p.x_m, q.y_m - p.y_m
    norm = math.hypot(ex, ey)
    nx, ny = -ey / norm, ex / norm  # unit normal of the edge
    if (b.x_m - mx) * nx + (b.y_m - my) * ny < 0:
        nx, ny = -nx, -ny  # pointing from a's side to b's
    da = min(_VIA_DEPTH_M, 0.5 * abs((a.x_m - mx) * nx + (a.y_m - my) * ny))
    db = min(_VIA_DEPTH_M, 0.5 * abs((b.x_m - mx) * nx + (b.y_m - my) * ny))
    return Point(mx - da * nx, my - da * ny), Point(mx + db * nx, my + db * ny)


def _polygon_routes(
    ws: Workspace, centres: FloatArray, pairs: Iterable[tuple[int, int]]
) -> tuple[
    dict[tuple[int, int], tuple[int, ...]], dict[tuple[int, int], tuple[tuple[float, float], ...]]
]:
    """Per polygon move, the other regions its route touches, and its via points."""
    sides: dict[tuple[int, int], tuple[int, ...]] = {}
    vias: dict[tuple[int, int], tuple[tuple[float, float], ...]] = {}
    for i, j in {(i, j) for i, j in pairs} | {(j, i) for i, j in pairs}:
        a = Point(float(centres[i, 0]), float(centres[i, 1]))
        b = Point(float(centres[j, 0]), float(centres[j, 1]))
        edge = shared_edge(ws.regions[i].shape, ws.regions[j].shape)
        route = [a, b]
        if edge is not None:
            va, vb = _via(a, b, edge)
            vias[(i, j)] = ((va.x_m, va.y_m), (vb.x_m, vb.y_m))
            route = [a, va, vb, b]
        hit = tuple(
            k
            for k, r in enumerate(ws.regions)
            if k not in (i, j)
            and any(
                distance_segment_shape(p, q, r.shape) <= _TOUCH_M
                for p, q in itertools.pairwise(route)
            )
        )
        if hit:
            sides[(i, j)] = hit
    return sides, vias


def _grid_moves(ws: Workspace, connectivity: int) -> tuple[IntArray, IntArray]:
    g = ws.grid
    assert g is not None
    rows, cols = g.rows, g.cols
    free = np.ones((rows, cols), dtype=bool)
    for i in ws.blocked:
        k = i - g.first
        if 0 <= k < rows * cols:
            free[k // cols, k % cols] = False
    rr, cc = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    steps = [(0, 1), (1, 0), (0, -1), (-1, 0)]
    if connectivity == 8:
        steps += [(1, 1), (1, -1), (-1, 1), (-1, -1)]
    src: list[IntArray] = []
    dst: list[IntArray] = []
    for dr, dc in steps:
        r2, c2 = rr + dr, cc + dc
        ok = (r2 >= 0) & (r2 < rows) & (c2 >= 0) & (c2 < cols) & free
        r2c, c2c = np.clip(r2, 0, rows - 1), np.clip(c2, 0, cols - 1)
        ok &= free[r2c, c2c]
        if dr and dc:  # no corner cutting: both orthogonal cells must be free
            ok &= free[r2c, cc] & free[rr, c2c]
        src.append((rr[ok] * cols + cc[ok] + g.first).astype(np.int64))
        dst.append((r2[ok] * cols + c2[ok] + g.first).astype(np.int64))
    return np.concatenate(src), np.concatenate(dst)


def transition_system(workspace: Workspace, *, connectivity: Literal[4, 8] = 4) -> TransitionSystem:
    """The transition system of ``workspace`` (see the module docstring for the rules)."""
    if connectivity not in (4, 8):
        raise ValueError("connectivity must be 4 or 8")
    n = len(workspace.regions)
    centres = np.array([[r.centre.x_m, r.centre.y_m] for r in workspace.regions], dtype=np.float64)
    src_parts: list[IntArray] = []
    dst_parts: list[IntArray] = []
    grid_cells: range = range(0)
    sides: dict[tuple[int, int], tuple[int, ...]] = {}
    vias: dict[tuple[int, int], tuple[tuple[float, float], ...]] = {}
    if workspace.grid is not None:
        g = workspace.grid
        grid_cells = range(g.first, g.first + g.rows * g.cols)
        s, d = _grid_moves(workspace, connectivity)
        src_parts.append(s)
        dst_parts.append(d)
        sides.update(_grid_sides(s, d, g.first, g.cols))
    others = [i for i in range(n) if i not in grid_cells]
    pairs = adjacent_pairs(workspace.regions, others)
    pairs = [(i, j) for i, j in pairs if i not in workspace.blocked and j not in workspace.blocked]
    if pairs:
        poly_sides, vias = _polygon_routes(workspace, centres, pairs)
        sides.update(poly_sides)
        both = {(i, j) for i, j in pairs} | {(j, i) for i, j in pairs}
        arr = np.array(sorted(both), dtype=np.int64)
        src_parts.append(arr[:, 0])
        dst_parts.append(arr[:, 1])
    src = np.concatenate(src_parts) if src_parts else np.zeros(0, dtype=np.int64)
    dst = np.concatenate(dst_parts) if dst_parts else np.zeros(0, dtype=np.int64)
    w = np.hypot(centres[src, 0] - centres[dst, 0], centres[src, 1] - centres[dst, 1])
    w = np.maximum(w, 1e-9)  # a zero weight would read as "no edge" to scipy.sparse
    adj = sp.csr_matrix((w, (src, dst)), shape=(n, n))
    adj.sum_duplicates()
    _freeze(adj)
    _readonly(centres)
    return TransitionSystem(
        tuple(r.name for r in workspace.regions),
        tuple(r.labels for r in workspace.regions),
        centres,
        adj,
        workspace.blocked,
        connectivity,
        sides,
        vias,
    )
