"""The fuzzer in CI: hostile scenarios, options, formulas and HOA end cleanly.

Every case ends with a status of docs/exit-codes.md, a message on stderr that starts with
``ltlfleet COMMAND:`` (one line per problem), no traceback, within the memory budget.
About 150 cases run in forked child processes (address space limited, peak RSS measured),
the rest in-process through ``main(argv)``. ``benchmarks/fuzz.py`` runs a larger campaign.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))

from cases import Case, DrawChooser, any_case, hoa_text, mutate_hoa
from harness import MEMORY_BUDGET_MIB, Outcome, run_forked, run_in_process

from ltlfleet.automata import parse_hoa_many
from ltlfleet.errors import LtlfleetError


def fuzz(n: int) -> settings:
    return settings(max_examples=n, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))  # fmt: skip


def _report(o: Outcome) -> str:
    return f"{o.case.kind} {list(o.case.argv)}: {'; '.join(o.problems())}\n{o.stderr[-2000:]}"


@fuzz(150)
@given(st.data())
def test_in_process_cases_end_with_a_documented_status(data: st.DataObject) -> None:
    outcome = run_in_process(any_case(DrawChooser(data), commands=("plan",)))
    assert not outcome.problems(), _report(outcome)


@fuzz(150)
@given(st.data())
def test_forked_cases_stay_within_memory_and_end_cleanly(data: st.DataObject) -> None:
    commands = ("plan", "plan", "plan", "plan", "plan", "run")
    outcome = run_forked(any_case(DrawChooser(data), commands=commands))
    assert not outcome.problems(), _report(outcome)


@fuzz(300)
@given(st.data())
def test_mutated_hoa_is_read_or_refused_with_a_format_error(data: st.DataObject) -> None:
    text = mutate_hoa(hoa_text(), DrawChooser(data))
    try:
        parse_hoa_many(text)
    except LtlfleetError as exc:
        assert exc.exit_status == 2 and str(exc)


def test_the_verdict_catches_what_it_should() -> None:
    case = Case("x", ("plan",))
    assert Outcome(case, 0, "").problems() == []
    assert Outcome(case, 2, "ltlfleet plan: error: bad\n").problems() == []
    assert Outcome(case, 1, "Traceback (most recent call last):\n").problems()
    assert Outcome(case, 7, "ltlfleet plan: error: x\n").problems()
    assert Outcome(case, 2, "").problems()
    assert Outcome(case, None, "", signal=9).problems()
    assert Outcome(case, 0, "", peak_rss_mib=MEMORY_BUDGET_MIB + 1).problems()


def test_a_forked_case_reports_its_status_and_rss() -> None:
    outcome = run_forked(Case("x", ("plan", "/nonexistent/scenario.yaml")))
    assert outcome.status == 2 and "no such scenario file" in outcome.stderr
    assert 0 < outcome.peak_rss_mib < MEMORY_BUDGET_MIB


@pytest.mark.parametrize(
    "argv", [["plan", "/nonexistent.yaml"], ["translate", "G (a U"], ["run", "x", "--seed", "-1"]]
)
def test_the_installed_entry_point_behaves_the_same(argv: list[str]) -> None:
    proc = subprocess.run([sys.executable, "-m", "ltlfleet.cli.main", *argv],
                          capture_output=True, text=True, timeout=300)  # fmt: skip
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("ltlfleet")
