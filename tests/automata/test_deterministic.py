"""The translator prints the same automaton in every process.

Formula hashes decide the iteration order of the translator's formula sets, hence which
of several equally small automata comes out; they once mixed ``hash(None)`` (an address
in CPython 3.11) and string hashes, and bench.ltl's HOA differed from run to run (e.g.
the formula below). Two processes with different ``PYTHONHASHSEED`` must agree.
"""

from __future__ import annotations

import os
import subprocess
import sys

FORMULAS = (
    "G(p1 -> G(p3 & X F p4 -> X(!p4 U (p4 & F p0))))",
    "G(p0 -> (p1 -> (!p2 U (p3 & !p2 & !p4 & X((!p2 & !p4) U p5))) U p2) U p6)",
    "(p0 R (p0 xor F p0)) R (G p0 xor p1)",
)
SCRIPT = (
    "import sys\n"
    "from ltlfleet.automata import translate\n"
    "from ltlfleet.automata.hoa import to_hoa\n"
    "from ltlfleet.logic.parser import parse\n"
    "for f in sys.argv[1:]:\n"
    "    print(to_hoa(translate(parse(f))))\n"
)


def _hoa(hash_seed: str) -> str:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    done = subprocess.run([sys.executable, "-c", SCRIPT, *FORMULAS], env=env,
                          capture_output=True, text=True, check=True)  # fmt: skip
    return done.stdout


def test_the_same_automata_whatever_the_hash_seed() -> None:
    first = _hoa("1")
    assert first.count("HOA: v1") == len(FORMULAS)
    assert _hoa("12345") == first
