"""``fairness.gf_small``: the pipeline's automaton of a short G F conjunction, built directly.

``translate`` returns ``gf_small(f)`` instead of running the tableau pipeline on
``G F b1 & ... & G F bn`` (n < ``MIN_CONJUNCTS``), so it must be byte for byte what
the pipeline prints: checked here against the pipeline itself (``_translate``, which
has no such shortcut) on every polarity pattern up to 5 conjuncts and on sampled
patterns and namings up to 10, with and without the simplifier.
"""

from __future__ import annotations

import importlib
import itertools
import random

import pytest

from ltlfleet.automata import to_hoa, translate
from ltlfleet.automata.fairness import MIN_CONJUNCTS, gf_small
from ltlfleet.errors import BudgetExceededError
from ltlfleet.limits import Budgets
from ltlfleet.logic import parse

_translate_module = importlib.import_module("ltlfleet.automata.translate")

# names whose natural order, string order and key order disagree
NAMES = ["a", "b", "p1", "p2", "p10", "r3", "zz", "p0", "q", "b_2", "goal", "w10x"]


def _pipeline(f_text: str, *, simplify: bool = True) -> str:
    f = parse(f_text)
    ab = _translate_module.alphabet(f)
    return to_hoa(_translate_module._translate(f, ab, simplify=simplify))


def _formula(atoms: list[str], negated: tuple[int, ...]) -> str:
    return " && ".join(
        f"G F {'!' if neg else ''}{a}" for a, neg in zip(atoms, negated, strict=True)
    )


def _cases() -> list[tuple[str, bool]]:
    rng = random.Random(13)
    out = []
    for n in range(1, MIN_CONJUNCTS):
        if n <= 5:
            patterns = list(itertools.product((0, 1), repeat=n))
        else:
            patterns = [
                tuple(rng.randint(0, 1) for _ in range(n)) for _ in range(8 if n == 6 else 2)
            ]
        for pattern in patterns:
            out.append((_formula(rng.sample(NAMES, n), pattern), n <= 3))
    return out


@pytest.mark.parametrize("n", range(1, MIN_CONJUNCTS))
def test_gf_small_is_the_pipelines_automaton(n: int) -> None:
    cases = [(text, both) for text, both in _cases() if text.count("G F") == n]
    assert cases
    for text, both in cases:
        direct = gf_small(parse(text))
        assert direct is not None, text
        assert to_hoa(direct) == _pipeline(text), text
        assert to_hoa(translate(parse(text))) == to_hoa(direct)
        if both:
            assert to_hoa(direct) == _pipeline(text, simplify=False), text


def test_gf_small_only_takes_short_literal_conjunctions() -> None:
    assert gf_small(parse("GF a & GF !a")) is None  # atom twice
    assert gf_small(parse("GF (a | b) & GF c")) is None
    assert gf_small(parse("GF a & F b")) is None
    assert gf_small(parse(" & ".join(f"GF p{i}" for i in range(MIN_CONJUNCTS)))) is None


def test_exclusive_groups_and_budgets_still_apply() -> None:
    f = parse("GF a & GF b & GF c")
    grouped = translate(f, exclusive=[["a", "b"]])
    assert to_hoa(grouped) != to_hoa(translate(f))  # the pipeline, over 6 letters
    with pytest.raises(BudgetExceededError):
        translate(f, budgets=Budgets(alphabet_letters=4))
