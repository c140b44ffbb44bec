"""LTL to state-based Büchi automaton, in-process.

The pipeline (see ``docs/translation.md``):

1. simplify the formula (:func:`ltlfleet.logic.simplify.simplify`) and put it in
   negation normal form (:func:`ltlfleet.automata.normal.nnf`);
2. build a transition-based generalized Büchi automaton by tableau expansion
   (:mod:`ltlfleet.automata.tableau`), one acceptance set per eventuality;
3. reduce it by direct simulation (:mod:`ltlfleet.automata.reduce`);
4. degeneralize SCC by SCC to state-based acceptance
   (:mod:`ltlfleet.automata.degeneralize`);
5. reduce again by direct simulation, drop useless states, and write every guard
   as an irredundant DNF over the atoms.

>>> from ltlfleet.logic import F, G, ap
>>> nba = translate(G(F(ap("a"))))
>>> nba.num_states, sorted(nba.accepting)
(2, [0])
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable
from dataclasses import dataclass

from ltlfleet.automata.abstract import abstract, concretize
from ltlfleet.automata.buchi import Buchi, Edge, Guard
from ltlfleet.automata.containment import drop_trivial
from ltlfleet.automata.degeneralize import degeneralize, levels
from ltlfleet.automata.fairness import gf_conjunction, gf_small
from ltlfleet.automata.letters import LetterSpace, exclusive_letters
from ltlfleet.automata.normal import fold_weak_untils, nnf
from ltlfleet.automata.reduce import merge_initial, reduce_simulation
from ltlfleet.automata.symbolic import SymbolicSpace
from ltlfleet.automata.tableau import Builder, build_tgba
from ltlfleet.automata.tgba import Tgba, compress, letter_blocks, prune_useless, unpack
from ltlfleet.limits import DEFAULT_BUDGETS, Budgets, check
from ltlfleet.logic.formula import Formula, Op
from ltlfleet.logic.implication import is_eventual, is_universal

#: Disjunctive states are tried only below this many per-term states (time bound).
OR_STATES_LIMIT = 128
#: Every order of the acceptance sets is tried in degeneralization up to this many sets.
MAX_ORDERS_SETS = 3
#: Per TGBA, how many of the smallest degeneralizations with a non-default set order
#: go through the simulation reductions (the default order always does).
FINALISTS = 3
TGBA_REVERSE = False


def _natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    parts = re.split(r"(\d+)", name)
    return tuple((1, int(p)) if p.isdigit() else (0, p) for p in parts if p)


def atom_order(f: Formula) -> tuple[str, ...]:
    """The atoms of ``f`` in natural order (``p2`` before ``p10``): atom ``i`` is bit ``i``."""
    return tuple(sorted(f.atoms(), key=lambda a: (_natural_key(a), a)))


def _simplify(f: Formula) -> Formula:
    try:
        from ltlfleet.logic.simplify import simplify
    except ImportError:  # pragma: no cover - the simplifier ships with ltlfleet.logic
        return f
    return simplify(f)


@dataclass(frozen=True, slots=True)
class Alphabet:
    """What one translation works over: the atoms (bit order), letters and budgets."""

    atoms: tuple[str, ...]
    space: LetterSpace | SymbolicSpace
    budgets: Budgets = DEFAULT_BUDGETS

    @property
    def exclusive(self) -> bool:
        return self.space.letters is not None

    @property
    def symbolic(self) -> bool:
        return isinstance(self.space, SymbolicSpace)


#: Above this many letters a translation works on BDD letter sets
#: (:mod:`ltlfleet.automata.symbolic`) instead of enumerating them; every formula of
#: bench.ltl (at most 10 atoms) and of the cross-check (3-6 atoms) stays enumerated.
SYMBOLIC_LETTERS = 1 << 12


def alphabet(
    f: Formula,
    exclusive: Iterable[Iterable[str]] = (),
    budgets: Budgets = DEFAULT_BUDGETS,
    *,
    symbolic: bool | None = None,
) -> Alphabet:
    """The alphabet of ``f``: its atoms, with the exclusive groups restricted to them.

    ``symbolic`` chooses BDD letter sets (True), enumerated ones (False), or, by
    default, BDDs above ``SYMBOLIC_LETTERS`` letters. Raises
    :class:`~ltlfleet.errors.BudgetExceededError` when the enumerated path would
    enumerate more letters than ``budgets.alphabet_letters`` (the symbolic path
    checks its letter blocks against that budget after the tableau instead).
    """
    atoms = atom_order(f)
    index = {a: i for i, a in enumerate(atoms)}
    groups: list[tuple[int, ...]] = []
    used: set[str] = set()
    for group in exclusive:
        members = tuple(dict.fromkeys(a for a in group if a in index))
        overlap = used.intersection(members)
        if overlap:
            raise ValueError(f"atom {sorted(overlap)[0]!r} is in two exclusive groups")
        used.update(members)
        if len(members) >= 2:
            groups.append(tuple(sorted(index[a] for a in members)))
    letters = exclusive_letters(len(atoms), tuple(groups))
    if symbolic or (symbolic is None and letters > SYMBOLIC_LETTERS):
        return Alphabet(atoms, SymbolicSpace(len(atoms), tuple(groups)), budgets)
    check(
        budgets,
        "alphabet_letters",
        letters,
        what=f"LTL translation over {len(atoms)} atoms"
        + ("" if groups else " (declare atoms of which at most one holds with --exclusive-ap)"),
    )
    return Alphabet(atoms, LetterSpace(len(atoms), tuple(groups)), budgets)


def translate_tgbas(
    f: Formula, *, simplify: bool = True, symbolic: bool | None = None
) -> list[Tgba]:
    """Reduced TGBAs of ``f`` (over letter sets) from every construction variant tried."""
    ab = alphabet(f, symbolic=symbolic)
    tgbas, blocks = _reduced_tgbas(f, ab, simplify=simplify)
    if blocks is None:
        return tgbas
    return [_unpacked(t, blocks, ab.space) for t in tgbas]


def _unpacked(
    aut: Tgba, blocks: tuple[int, ...], space: LetterSpace | SymbolicSpace
) -> Tgba:
    if isinstance(space, SymbolicSpace):
        return space.unpacked(aut, blocks)
    edges = tuple(tuple((unpack(lt, blocks), m, d) for lt, m, d in es) for es in aut.edges)
    return Tgba(aut.num_atoms, aut.num_sets, aut.initial, edges, aut.state_based, aut.accepting)


def _reduced_tgbas(
    f: Formula, ab: Alphabet, *, simplify: bool
) -> tuple[list[Tgba], tuple[int, ...] | None]:
    """Reduced TGBAs of every variant, over block sets when that compresses the letters.

    The formula is taken as simplified and, when that changes it, with weak untils
    folded in too; each goes through the per-term, disjunctive-state and suspension
    constructions (see :func:`_variants`).
    """
    atoms = ab.atoms
    g = drop_trivial(nnf(_simplify(f) if simplify else f), ab.atoms, ab.space, ab.budgets)
    raw: list[Tgba] = []
    for h in dict.fromkeys((fold_weak_untils(g), g)):
        raw += _variants(h, ab)
    blocks = None
    if isinstance(ab.space, SymbolicSpace):
        blocks, raw = ab.space.compressed(raw, ab.budgets)
    elif len(atoms) >= COMPRESS_ATOMS and not ab.exclusive:
        blocks = letter_blocks(raw, (1 << len(atoms)) // 8)
        if blocks is not None:
            raw = [compress(t, blocks) for t in raw]
    out: list[Tgba] = []
    # the tableau joins parallel edges (block sets of BDD guards are joined again)
    pruned = [prune_useless(t, merged=not ab.symbolic) for t in raw]
    for reduced in _reduce_within_budget(pruned, reverse=TGBA_REVERSE):
        if all(reduced != o for o in out):
            out.append(reduced)
    return out, blocks


#: Simulation work (edges squared, summed over candidates) one stage of a translation
#: spends on its candidates after the smallest: at least this much, and at least
#: ``CANDIDATE_WORK_FACTOR`` times the smallest candidate's work. Every formula of
#: bench.ltl needs under 0.2 million to reach its smallest automaton; random formulas
#: of size 26-30 have candidates of thousands of edges whose reduction (seconds each)
#: was most of the translator's time, and almost never the smallest result.
CANDIDATE_WORK = 2_000_000
CANDIDATE_WORK_FACTOR = 4


def _reduce_within_budget(candidates: list[Tgba], *, reverse: bool = True) -> list[Tgba]:
    """Simulation-reduced candidates, smallest first, while the stage's work budget lasts.

    Every candidate must be its own :func:`prune_useless` (both stages pass pruned ones).

    The smallest candidate (by states, then edges) is always reduced; a later one is
    skipped when its work would exceed what is left of the budget.
    """
    out: list[Tgba] = []
    done: dict[Tgba, Tgba] = {}  # variants often build the same automaton
    budget = spent = 0
    for c in sorted(candidates, key=_size):
        work = _size(c)[1] ** 2
        if not out:
            budget = max(CANDIDATE_WORK, CANDIDATE_WORK_FACTOR * work)
        elif spent + work > budget:
            continue
        spent += work if out else 0
        reduced = done.get(c)
        if reduced is None:
            reduced = done[c] = reduce_simulation(c, reverse=reverse, pruned=True)
        out.append(reduced)
    return out


def _variants(g: Formula, ab: Alphabet) -> list[Tgba]:
    """Per-term states, plus disjunctive states and suspension when not much larger."""
    atoms = ab.atoms
    builder = Builder(atoms, space=ab.space, budgets=ab.budgets)
    plain = build_tgba(g, atoms, or_states=False, builder=builder)
    assert plain is not None
    out = [plain]
    if plain.num_states > OR_STATES_LIMIT:
        return out
    cap = 2 * plain.num_states + 2
    others = [
        build_tgba(g, atoms, or_states=True, split=split, max_states=cap, builder=builder)
        for split in (True, False)
    ]
    if _has_suspendable_or(g):
        susp_builder = Builder(atoms, suspend=True, space=ab.space, budgets=ab.budgets)
        others.append(build_tgba(g, atoms, or_states=False, max_states=cap, builder=susp_builder))
    out += [t for t in others if t is not None]
    return out


#: From this many atoms on, letter sets are compressed to the blocks the guards use.
COMPRESS_ATOMS = 9

def _has_suspendable_or(g: Formula) -> bool:
    return any(
        h.op is Op.OR and any(c.op is Op.F and is_universal(c.children[0]) for c in h.children)
        for h in g.subformulas()
    )


def translate_tgba(f: Formula, *, simplify: bool = True) -> Tgba:
    """The smallest reduced transition-based generalized Büchi automaton of ``f`` we build."""
    return min(translate_tgbas(f, simplify=simplify), key=_size)


def translate(
    f: Formula,
    *,
    simplify: bool = True,
    exclusive: Iterable[Iterable[str]] = (),
    budgets: Budgets = DEFAULT_BUDGETS,
    symbolic: bool | None = None,
) -> Buchi:
    """A state-based Büchi automaton accepting exactly the words that satisfy ``f``.

    ``simplify=False`` skips the formula simplifier (the automaton reductions still
    run); it exists to test the translation and the simplifier separately.
    ``exclusive`` lists groups of atoms of which at most one holds at any time (the
    regions of a workspace): the translation then works over the letters that respect
    the groups only, and the automaton is exact on such words (on a word where two
    atoms of one group hold together its behaviour is unspecified).
    The automaton's atoms are those of ``f``, in natural order. An unsatisfiable
    formula gives one non-accepting state without edges. Formulas with many atoms
    are translated with independent Boolean blocks abstracted (see
    :mod:`ltlfleet.automata.abstract`). Work beyond ``budgets`` (letters enumerated,
    automaton states) raises :class:`~ltlfleet.errors.BudgetExceededError`.
    ``symbolic`` forces BDD letter sets (True) or enumerated ones (False); by default
    formulas over more than ``SYMBOLIC_LETTERS`` letters are translated symbolically.
    """
    groups = tuple(tuple(g) for g in exclusive)
    fair = gf_conjunction(f, groups)
    if fair is not None:
        return fair
    small = None if symbolic else gf_small(f)
    if small is not None:  # what the pipeline below builds for it, built directly
        ab = alphabet(f, groups, budgets, symbolic=symbolic)  # the same budget check
        if not ab.exclusive:
            return small
    body, blocks = abstract(f)
    if not blocks:
        ab = alphabet(f, groups, budgets, symbolic=symbolic)
        return _translate(f, ab, simplify=simplify)
    nba = _translate(body, alphabet(body, groups, budgets, symbolic=symbolic), simplify=simplify)
    return concretize(nba, blocks, atom_order(f), name=str(f) if _has_printer() else "")


def _translate(f: Formula, ab: Alphabet, *, simplify: bool) -> Buchi:
    """:func:`translate` without the propositional abstraction."""
    finalists: list[Tgba] = []
    tgbas, blocks = _reduced_tgbas(f, ab, simplify=simplify)
    for tgba in tgbas:
        candidates: list[Tgba] = []
        lv = levels(tgba)
        variants: list[tuple[str, tuple[int, ...] | None]] = [("top", None)]
        if lv.needs_levels:
            variants.append(("advance", None))
            if 2 <= tgba.num_sets <= MAX_ORDERS_SETS:
                for perm in itertools.permutations(range(tgba.num_sets)):
                    if list(perm) != sorted(perm):
                        variants += [("top", perm), ("advance", perm)]
        built: set[tuple[str, object]] = set()
        for entry, rank in variants:
            # orders that agree on every SCC build the same automaton: build it once
            # (a repeat would only be dropped below as equal to an earlier candidate)
            key = (entry, lv.orders(rank))
            if rank is not None and key in built:
                continue
            built.add(key)
            ba = degeneralize(tgba, entry=entry, rank=rank, prepared=lv)
            ba = prune_useless(ba, merged=True)
            # the default order always competes; of the others, the smallest few
            if rank is None and all(ba != o for o in finalists):
                finalists.append(ba)
            else:
                candidates.append(ba)
        extra = 0
        for c in sorted(candidates, key=_size):
            if extra < FINALISTS and all(c != o for o in finalists):
                finalists.append(c)
                extra += 1
    ba = min(_reduce_within_budget(finalists), key=_size)
    if _prefix_independent(f):
        ba = merge_initial(ba)
    if blocks is not None:
        ba = _unpacked(ba, blocks, ab.space)
    return to_buchi(ba, ab.atoms, name=str(f) if _has_printer() else "", space=ab.space)


def _prefix_independent(f: Formula) -> bool:
    """Whether ``f`` is both eventual and universal: ``a·w |= f`` iff ``w |= f``."""
    g = nnf(f)
    return is_eventual(g) and is_universal(g)


def _size(aut: Tgba) -> tuple[int, int]:
    return aut.num_states, sum(len(es) for es in aut.edges)


def _has_printer() -> bool:
    try:
        import ltlfleet.logic.printer  # noqa: F401
    except ImportError:  # pragma: no cover
        return False
    return True


def to_buchi(
    aut: Tgba,
    atoms: tuple[str, ...],
    *,
    name: str = "",
    space: LetterSpace | SymbolicSpace | None = None,
) -> Buchi:
    """The public :class:`Buchi` of a state-based working automaton."""
    if not aut.state_based:
        raise ValueError("to_buchi needs a state-based automaton; degeneralize first")
    space = LetterSpace(len(atoms)) if space is None else space
    guards: dict[int, Guard] = {}  # many edges share a letter set: one cover each

    def guard(letters: int) -> Guard:
        g = guards.get(letters)
        if g is None:
            g = guards[letters] = space.to_guard(letters)
        return g

    edges = tuple(
        tuple(Edge(guard(letters), dst) for letters, _, dst in sorted(es, key=lambda e: e[2]))
        for es in aut.edges
    )
    return Buchi(atoms, frozenset({aut.initial}), aut.accepting, edges, name)
