"""The operators of LTL formulas and their arities (shared by the nodes and the printer)."""

from __future__ import annotations

import enum

__all__ = ["BINARY", "NARY", "TEMPORAL", "UNARY", "Op"]


class Op(enum.Enum):
    """Node kinds. Binary temporal operators take (left, right) in reading order."""

    TRUE = "true"
    FALSE = "false"
    AP = "ap"
    NOT = "!"
    AND = "&"
    OR = "|"
    IMPLIES = "->"
    EQUIV = "<->"
    XOR = "xor"
    X = "X"
    F = "F"
    G = "G"
    U = "U"
    R = "R"
    W = "W"
    M = "M"


UNARY = frozenset({Op.NOT, Op.X, Op.F, Op.G})
NARY = frozenset({Op.AND, Op.OR})
BINARY = frozenset({Op.IMPLIES, Op.EQUIV, Op.XOR, Op.U, Op.R, Op.W, Op.M})
TEMPORAL = frozenset({Op.X, Op.F, Op.G, Op.U, Op.R, Op.W, Op.M})
