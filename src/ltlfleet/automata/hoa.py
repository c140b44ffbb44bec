"""HOA v1 (Hanoi Omega-Automata, https://adl.github.io/hoaf/) output and input.

:func:`to_hoa` writes a state-based Büchi automaton the way Spot prints one
(``ltl2tgba -B``): ``acc-name: Buchi``, ``Acceptance: 1 Inf(0)``, the
``properties:`` lines wrapped like Spot's, ``State: 3 {0}`` on accepting states and
explicit edge labels such as ``[0&!1 | 2] 4``. Edges whose guard is false are omitted.

:func:`parse_hoa` reads one automaton, :func:`parse_hoa_many` a sequence of them
(as ``ltlfleet translate -F`` and ``ltl2tgba -F`` print). Accepted: any label
expression (``t f ! & | ( )``, AP indices, ``@aliases``), state labels, state-based
or transition-based marks with acceptance ``Inf(0)`` (transition-based marks are
turned into state-based ones by pairing each state with a "just accepted" bit),
and the trivial conditions ``t`` and ``f``. Rejected with a
:class:`~ltlfleet.errors.FormatError` naming the line: other acceptance
conditions (generalized Büchi, Rabin, ...), universal branching, implicit labels.

>>> from ltlfleet.automata.buchi import Buchi, Cube, Edge, Guard
>>> nba = Buchi(("a",), frozenset({0}), frozenset({0}),
...             ((Edge(Guard((Cube(pos=1),)), 0), Edge(Guard((Cube(neg=1),)), 1)),
...              (Edge(Guard.true(), 0),)))
>>> print(to_hoa(nba, name="G F a"), end="")
HOA: v1
name: "G F a"
States: 2
Start: 0
AP: 1 "a"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc complete
properties: deterministic
--BODY--
State: 0 {0}
[0] 0
[!0] 1
State: 1
[t] 0
--END--
>>> parse_hoa(to_hoa(nba)).edges == nba.edges
True
"""

from __future__ import annotations

from ltlfleet.automata.buchi import Buchi
from ltlfleet.automata.guard_io import hoa_label, is_complete, is_deterministic
from ltlfleet.automata.hoa_reader import parse_hoa, parse_hoa_many

__all__ = ["hoa_quote", "parse_hoa", "parse_hoa_many", "to_hoa"]

_PROPERTY_WIDTH = 60  # Spot starts a new "properties:" line past this many characters


def hoa_quote(text: str) -> str:
    """A HOA string literal: double quotes, with ``\\`` and ``"`` escaped."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _property_lines(props: list[str]) -> list[str]:
    lines: list[str] = []
    current = "properties:"
    for p in props:
        if current != "properties:" and len(current) + 1 + len(p) > _PROPERTY_WIDTH:
            lines.append(current)
            current = "properties:"
        current += " " + p
    lines.append(current)
    return lines


def to_hoa(nba: Buchi, *, name: str | None = None) -> str:
    """The automaton in HOA v1, ending with ``--END--`` and a newline.

    ``name`` (default: ``nba.name``) goes in the ``name:`` header; it is omitted if empty.
    """
    title = nba.name if name is None else name
    lines = ["HOA: v1"]
    if title:
        lines.append(f"name: {hoa_quote(title)}")
    lines.append(f"States: {nba.num_states}")
    lines.extend(f"Start: {q}" for q in sorted(nba.initial))
    lines.append(" ".join(["AP:", str(len(nba.atoms)), *map(hoa_quote, nba.atoms)]))
    lines += ["acc-name: Buchi", "Acceptance: 1 Inf(0)"]
    props = ["trans-labels", "explicit-labels", "state-acc"]
    if is_complete(nba):
        props.append("complete")
    if is_deterministic(nba):
        props.append("deterministic")
    lines += _property_lines(props)
    lines.append("--BODY--")
    labels: dict[int, str] = {}  # per guard object: the translator shares them between edges
    for q, edges in enumerate(nba.edges):
        lines.append(f"State: {q}" + (" {0}" if q in nba.accepting else ""))
        for e in edges:
            if e.guard.cubes:
                label = labels.get(id(e.guard))
                if label is None:
                    label = labels[id(e.guard)] = hoa_label(e.guard)
                lines.append(f"[{label}] {e.dst}")
    lines.append("--END--")
    return "\n".join(lines) + "\n"
