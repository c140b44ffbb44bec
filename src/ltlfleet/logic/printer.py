"""Print a :class:`Formula` in Spot syntax with the fewest parentheses.

The output reads back to the same formula: ``parse(to_spot(f)) == f``. Unary
temporal operators are followed by a space (``G F a``) because ``GFa`` would be a
single atom to :mod:`ltlfleet.logic.parser`; atoms that are not plain identifiers,
or that spell a keyword (``"X"``, ``"true"``), are double-quoted.

>>> from ltlfleet.logic.formula import G, F, U, Not, Or, ap
>>> to_spot(G(Or(ap("a"), U(Not(ap("b")), F(ap("c"))))))
'G(a | !b U F c)'
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from ltlfleet.logic.ops import Op

if TYPE_CHECKING:
    from ltlfleet.logic.formula import Formula

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_KEYWORDS = frozenset({"true", "false", "xor", "X", "F", "G", "U", "R", "V", "W", "M"})

# Binding strength, higher binds tighter (matches the parser's precedence levels).
_LEVEL = {
    Op.EQUIV: 1,
    Op.IMPLIES: 1,
    Op.XOR: 2,
    Op.OR: 3,
    Op.AND: 4,
    Op.U: 5,
    Op.R: 5,
    Op.W: 5,
    Op.M: 5,
    Op.NOT: 6,
    Op.X: 6,
    Op.F: 6,
    Op.G: 6,
}
_ATOMIC = 7
_INFIX = {
    Op.EQUIV: "<->",
    Op.IMPLIES: "->",
    Op.XOR: "xor",
    Op.OR: "|",
    Op.AND: "&",
    Op.U: "U",
    Op.R: "R",
    Op.W: "W",
    Op.M: "M",
}


def _reads_as_operator(name: str) -> bool:
    """Spot's lexical rule: ``F``, ``G`` or ``X`` not followed by a digit is an operator."""
    return name[0] in "FGX" and not (len(name) > 1 and name[1].isdigit())


def quote_atom(name: str) -> str:
    """The atom as Spot would write it: bare if a plain identifier, else double-quoted."""
    if _IDENT.match(name) and name not in _KEYWORDS and not _reads_as_operator(name):
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _level(f: Formula) -> int:
    return _LEVEL.get(f.op, _ATOMIC)


#: The texts of the formulas printed last (``translate`` names its automaton after the
#: formula, and the CLI prints the same name again): formulas are immutable.
_RECENT: dict[Formula, str] = {}
_RECENT_SIZE = 256


def to_spot(f: Formula) -> str:
    """``f`` in Spot syntax, e.g. ``G(a -> F b)``."""
    hit = _RECENT.get(f)
    if hit is not None:
        return hit
    memo: dict[Formula, str] = {}
    for g in f.subformulas():  # children first: no recursion, any depth
        memo[g] = _show(g, memo)
    if len(_RECENT) >= _RECENT_SIZE:
        _RECENT.clear()
    _RECENT[f] = text = memo[f]
    return text


def _wrap(child: Formula, memo: dict[Formula, str], parens: bool) -> str:
    text = memo[child]
    return f"({text})" if parens else text


def _show(f: Formula, memo: dict[Formula, str]) -> str:
    """The text of ``f``, given the text of its children in ``memo``."""
    op = f.op
    if op is Op.TRUE:
        out = "true"
    elif op is Op.FALSE:
        out = "false"
    elif op is Op.AP:
        out = quote_atom(f.name or "")
    elif op in (Op.NOT, Op.X, Op.F, Op.G):
        child = f.children[0]
        inner = _wrap(child, memo, _level(child) < 6)
        if op is Op.NOT or inner[0] in '(!"':
            out = ("!" if op is Op.NOT else op.value) + inner
        else:
            out = f"{op.value} {inner}"
    elif op in (Op.AND, Op.OR):
        lvl = _level(f)
        sep = f" {_INFIX[op]} "
        out = sep.join(_wrap(c, memo, _level(c) <= lvl) for c in f.children)
    elif op is Op.XOR:  # left associative
        a, b = f.children
        out = f"{_wrap(a, memo, _level(a) < 2)} xor {_wrap(b, memo, _level(b) <= 2)}"
    else:  # right associative: -> <-> U R W M
        a, b = f.children
        lvl = _level(f)
        out = f"{_wrap(a, memo, _level(a) <= lvl)} {_INFIX[op]} {_wrap(b, memo, _level(b) < lvl)}"
    return out
