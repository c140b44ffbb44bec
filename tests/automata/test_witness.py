"""Constant-word witnesses (automata.witness) against the exact lasso evaluator.

The translator skips a tableau emptiness check when ``constant_letters`` finds a
letter ``l`` with ``l^ω`` satisfying the formula, so a wrong letter would wrongly keep a
redundant conjunct; here every letter of the set must satisfy the formula on the word
``l^ω`` and every other letter must not, for random NNF formulas of every operator.
"""

from __future__ import annotations

import random

from ltlfleet.automata.letters import LetterSpace
from ltlfleet.automata.normal import nnf
from ltlfleet.automata.witness import constant_letters
from support.crosscheck import random_formula
from support.lasso import holds

ATOMS = ("p0", "p1", "p2")


def test_constant_letters_agree_with_the_lasso_evaluator() -> None:
    rng = random.Random(20261217)
    space = LetterSpace(len(ATOMS))
    index = {a: i for i, a in enumerate(ATOMS)}
    checked = 0
    for _ in range(400):
        f = nnf(random_formula(rng, ATOMS, rng.randint(1, 20)))
        letters = constant_letters(f, space, index)
        assert letters is not None, f
        for mask in range(1 << len(ATOMS)):
            word = frozenset(a for a, i in index.items() if mask >> i & 1)
            assert bool(letters >> mask & 1) == holds(f, [], [word]), (str(f), sorted(word))
            checked += 1
    assert checked == 400 * 8


def test_constant_letters_respect_exclusive_groups() -> None:
    # letters of an exclusive space are the masks in space.letters, in that order
    space = LetterSpace(3, ((0, 1),))
    index = {a: i for i, a in enumerate(ATOMS)}
    rng = random.Random(7)
    assert space.letters is not None
    for _ in range(100):
        f = nnf(random_formula(rng, ATOMS, rng.randint(1, 15)))
        letters = constant_letters(f, space, index)
        assert letters is not None
        for j, mask in enumerate(space.letters):
            word = frozenset(a for a, i in index.items() if mask >> i & 1)
            assert bool(letters >> j & 1) == holds(f, [], [word]), (str(f), sorted(word))
