"""Parse LTL text in Spot or ltl2ba syntax into a :class:`Formula`.

Accepted tokens (see ``docs/ltl.md`` for the full table):

=============  ==========================================
constants      ``true false 1 0``
negation       ``! ~``
and / or       ``& && /\\``  and  ``| || \\/``
implication    ``-> =>``; equivalence ``<-> <=>``; ``xor ^``
temporal       ``X``, ``F <>``, ``G []``, ``U``, ``R V``, ``W``, ``M``
atoms          identifiers ``[A-Za-z_][A-Za-z0-9_]*`` or ``"double quoted"``
=============  ==========================================

Precedence follows Spot, lowest first: ``->`` and ``<->`` (right associative),
``xor`` (left), ``|``, ``&``, the binary temporal operators ``U R W M`` (right
associative), then the unary ``! X F G``. So ``!a U b`` is ``(!a) U b`` and
``a -> b -> c`` is ``a -> (b -> c)``.

Identifiers follow Spot's lexical rule: a word starting with ``F``, ``G`` or ``X``
reads that letter as a unary operator unless a digit follows it, and the rest of the
word is read again by the same rule. So ``GFp1`` is ``G F p1``, ``Xa`` is ``X a``,
``FGX1`` is ``F G X1``, while ``F1`` and ``X2b`` are atoms. An atom whose name starts
with one of those letters (``"Goal"``) or spells a keyword (``"U"``, ``"true"``) is
written in double quotes. In quoted atoms ``\\"`` and ``\\\\`` stand for a quote and a
backslash.

Where the atoms are known (a scenario's regions and labels), pass them as ``atoms``:
a word that is exactly a declared atom is that atom even when it starts with F, G or
X (``Goal``, ``Fridge``); a word that could also be read as operators applied to a
declared atom (``GFa`` with atoms ``a`` and ``GFa`` declared) is an error asking for
spaces or quotes; and a declared atom named like a keyword must be quoted where it
is used as an operand (an unquoted use is an error naming it).

Errors raise :class:`~ltlfleet.errors.LtlSyntaxError` with the 1-based column.

>>> str(parse("[]<> R8 && []<> R20"))
'G F R20 & G F R8'
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass

from ltlfleet.errors import LtlSyntaxError
from ltlfleet.logic.formula import (
    FALSE,
    TRUE,
    And,
    Equiv,
    F,
    Formula,
    G,
    Implies,
    M,
    Not,
    Or,
    R,
    U,
    W,
    X,
    Xor,
    ap,
)

# Token kinds: an operator name ("and", "U", ...), "atom", "const", "(", ")", "eof".
_SYMBOLS: tuple[tuple[str, str], ...] = (  # longest first where prefixes overlap
    ("<->", "equiv"),
    ("<=>", "equiv"),
    ("<>", "F"),
    ("[]", "G"),
    ("->", "implies"),
    ("=>", "implies"),
    ("&&", "and"),
    ("/\\", "and"),
    ("&", "and"),
    ("||", "or"),
    ("\\/", "or"),
    ("|", "or"),
    ("!", "not"),
    ("~", "not"),
    ("^", "xor"),
    ("(", "("),
    (")", ")"),
)

KEYWORDS: dict[str, str] = {
    "true": "const",
    "false": "const",
    "xor": "xor",
    "X": "X",
    "F": "F",
    "G": "G",
    "U": "U",
    "R": "R",
    "V": "R",
    "W": "W",
    "M": "M",
}

_UNARY_LETTERS = frozenset("FGX")

#: Tokens that cannot start an operand.
_NO_OPERAND = frozenset({"eof", ")", "and", "or", "implies", "equiv", "xor", "U", "R", "W", "M"})

_BINARY_TEMPORAL: dict[str, Callable[[Formula, Formula], Formula]] = {
    "U": U,
    "R": R,
    "W": W,
    "M": M,
}
_UNARY: dict[str, Callable[[Formula], Formula]] = {"not": Not, "X": X, "F": F, "G": G}

_DESCRIBE = {
    "and": "'&'",
    "or": "'|'",
    "implies": "'->'",
    "equiv": "'<->'",
    "xor": "'xor'",
    ")": "')'",
}


@dataclass(frozen=True, slots=True)
class Token:
    kind: str
    text: str
    column: int  # 1-based


def _is_ident_start(ch: str) -> bool:
    return ch.isascii() and (ch.isalpha() or ch == "_")


def _is_ident_char(ch: str) -> bool:
    return ch.isascii() and (ch.isalnum() or ch == "_")


def _operator_prefix(word: str) -> int:
    """How many leading letters of ``word`` Spot reads as unary operators (F, G, X)."""
    k = 0
    while k < len(word) and word[k] in _UNARY_LETTERS:
        if k + 1 < len(word) and word[k + 1].isdigit():
            break
        k += 1
    return k


def _word_tokens(
    text: str, word: str, col: int, atoms: Collection[str] | None
) -> list[Token]:
    """The tokens of one identifier (Spot's rule, or a declared atom)."""
    k = _operator_prefix(word)
    if atoms is not None and word in atoms and word not in KEYWORDS:
        for cut in range(1, k + 1):
            rest = word[cut:]
            if rest in atoms and rest not in KEYWORDS:
                ops = " ".join(word[:cut])
                raise LtlSyntaxError(
                    f"{word!r} is ambiguous: it is a declared atom and also {ops} {rest} "
                    f"({rest!r} is declared too); write \"{word}\" in quotes for the atom "
                    f"or '{ops} {rest}' with spaces for the operators",
                    text=text,
                    column=col,
                )
        return [Token("atom", word, col)]
    out = [Token(c, c, col + m) for m, c in enumerate(word[:k])]
    rest = word[k:]
    if rest:
        out.append(Token(KEYWORDS.get(rest, "atom"), rest, col + k))
    return out


def tokenize(text: str, atoms: Collection[str] | None = None) -> list[Token]:
    """Split ``text`` into tokens, ending with an ``eof`` token.

    ``atoms``, when given, are the declared atom names (see the module docstring).
    """
    tokens: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        col = i + 1
        if _is_ident_start(ch):
            j = i + 1
            while j < n and _is_ident_char(text[j]):
                j += 1
            tokens.extend(_word_tokens(text, text[i:j], col, atoms))
            i = j
            continue
        if ch.isdigit():
            j = i + 1
            while j < n and _is_ident_char(text[j]):
                j += 1
            word = text[i:j]
            if word not in ("0", "1"):
                raise LtlSyntaxError(
                    f"unexpected {word!r}: only 0 and 1 are constants; quote other atoms",
                    text=text,
                    column=col,
                )
            tokens.append(Token("const", "true" if word == "1" else "false", col))
            i = j
            continue
        if ch == '"':
            name, i = _quoted(text, i)
            tokens.append(Token("atom", name, col))
            continue
        for sym, kind in _SYMBOLS:
            if text.startswith(sym, i):
                tokens.append(Token(kind, sym, col))
                i += len(sym)
                break
        else:
            raise LtlSyntaxError(f"unexpected character {ch!r}", text=text, column=col)
    tokens.append(Token("eof", "", n + 1))
    return tokens


def _quoted(text: str, start: int) -> tuple[str, int]:
    """Read a double-quoted atom starting at ``text[start] == '"'``; return (name, end)."""
    out: list[str] = []
    i = start + 1
    while i < len(text):
        ch = text[i]
        if ch == "\\" and i + 1 < len(text) and text[i + 1] in '"\\':
            out.append(text[i + 1])
            i += 2
            continue
        if ch == '"':
            if not out:
                raise LtlSyntaxError("empty quoted atom", text=text, column=start + 1)
            return "".join(out), i + 1
        out.append(ch)
        i += 1
    raise LtlSyntaxError("unterminated quoted atom", text=text, column=start + 1)


class _Parser:
    """Recursive descent, one method per precedence level."""

    def __init__(self, text: str, atoms: Collection[str] | None = None) -> None:
        self.text = text
        self.atoms = frozenset(atoms) if atoms is not None else frozenset()
        self.tokens = tokenize(text, self.atoms if atoms is not None else None)
        self.pos = 0

    def keyword_atom(self, tok: Token) -> LtlSyntaxError:
        """The error for a declared atom named like a keyword used without quotes."""
        return self.fail(
            tok,
            f"{tok.text!r} is a declared region or label named like an operator or "
            f"constant; write it in quotes (\"{tok.text}\") where you mean the atom",
        )

    def peek(self) -> Token:
        return self.tokens[self.pos]

    def take(self) -> Token:
        tok = self.tokens[self.pos]
        self.pos += 1
        return tok

    def fail(self, tok: Token, message: str) -> LtlSyntaxError:
        return LtlSyntaxError(message, text=self.text, column=tok.column)

    def parse(self) -> Formula:
        if self.peek().kind == "eof":
            raise LtlSyntaxError("empty formula", text=self.text, column=1)
        f = self.implication()
        tok = self.peek()
        if tok.kind == ")":
            raise self.fail(tok, "unbalanced ')': no matching '('")
        if tok.kind != "eof":
            raise self.fail(tok, f"unexpected {tok.text!r}: expected an operator or the end")
        return f

    def implication(self) -> Formula:
        # right associative, folded iteratively so long chains do not recurse
        operands = [self.xor()]
        ops: list[str] = []
        while self.peek().kind in ("implies", "equiv"):
            ops.append(self.take().kind)
            operands.append(self.xor())
        out = operands[-1]
        for kind, left in zip(reversed(ops), reversed(operands[:-1]), strict=True):
            out = Implies(left, out) if kind == "implies" else Equiv(left, out)
        return out

    def xor(self) -> Formula:
        left = self.disjunction()
        while self.peek().kind == "xor":
            self.take()
            left = Xor(left, self.disjunction())
        return left

    def disjunction(self) -> Formula:
        parts = [self.conjunction()]
        while self.peek().kind == "or":
            self.take()
            parts.append(self.conjunction())
        return parts[0] if len(parts) == 1 else Or(*parts)

    def conjunction(self) -> Formula:
        parts = [self.temporal()]
        while self.peek().kind == "and":
            self.take()
            parts.append(self.temporal())
        return parts[0] if len(parts) == 1 else And(*parts)

    def temporal(self) -> Formula:
        # right associative, folded iteratively so long chains do not recurse
        operands = [self.unary()]
        builders: list[Callable[[Formula, Formula], Formula]] = []
        while (build := _BINARY_TEMPORAL.get(self.peek().kind)) is not None:
            self.take()
            builders.append(build)
            operands.append(self.unary())
        out = operands[-1]
        for build, left in zip(reversed(builders), reversed(operands[:-1]), strict=True):
            out = build(left, out)
        return out

    def unary(self) -> Formula:
        prefix: list[Callable[[Formula], Formula]] = []
        last: Token | None = None
        while (build := _UNARY.get(self.peek().kind)) is not None:
            last = self.take()
            prefix.append(build)
        if last is not None and last.text in self.atoms and self.peek().kind in _NO_OPERAND:
            raise self.keyword_atom(last)
        out = self.primary()
        for build in reversed(prefix):
            out = build(out)
        return out

    def primary(self) -> Formula:
        tok = self.take()
        if tok.kind == "atom":
            return ap(tok.text)
        if tok.kind != "(" and tok.text in self.atoms:
            raise self.keyword_atom(tok)
        if tok.kind == "const":
            return TRUE if tok.text == "true" else FALSE
        if tok.kind == "(":
            inner = self.implication()
            close = self.peek()
            if close.kind != ")":
                if close.kind == "eof":
                    raise self.fail(close, f"missing ')' to close '(' at column {tok.column}")
                raise self.fail(close, f"unexpected {close.text!r}: expected ')'")
            self.take()
            return inner
        if tok.kind == "eof":
            raise self.fail(tok, "unexpected end of formula: expected an operand")
        what = _DESCRIBE.get(tok.kind, repr(tok.text))
        raise self.fail(tok, f"unexpected {what}: expected an operand")


def parse(text: str, *, atoms: Collection[str] | None = None) -> Formula:
    """Parse one LTL formula (Spot or ltl2ba syntax); raise ``LtlSyntaxError`` if malformed.

    ``atoms`` are the declared atom names of a scenario (regions and labels), read as
    atoms even where Spot's rule would read operators (see the module docstring).
    """
    parser = _Parser(text, atoms)
    try:
        return parser.parse()
    except RecursionError:
        raise parser.fail(parser.peek(), "formula nested too deeply (parentheses)") from None
