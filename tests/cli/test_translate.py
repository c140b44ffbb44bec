"""``ltlfleet translate``: formats, syntax errors, -F batches, atomic -o."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from ltlfleet.automata import from_json, parse_hoa, parse_hoa_many
from ltlfleet.cli.main import main
from ltlfleet.logic import parse
from support.lasso import accepts, holds


def _has_translate() -> bool:
    """The translator is part of the build: a broken import fails these tests, never skips."""
    from ltlfleet.cli.translate import _translator

    _translator()
    return True


needs_translate = pytest.mark.skipif(
    not _has_translate(), reason="ltlfleet.automata.translate (the translator) is not built yet"
)

E: frozenset[str] = frozenset()
A, B = frozenset({"a"}), frozenset({"b"})
WORDS = [([], [A]), ([A], [E]), ([E], [A, B]), ([A, A], [B]), ([B], [E, A]), ([], [E])]


def _agrees(text: str, formula: str) -> None:
    nba = parse_hoa(text)
    f = parse(formula)
    for prefix, loop in WORDS:
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop), (formula, prefix, loop)


@needs_translate
def test_hoa_on_stdout_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["translate", "[]<> a && <> b"]) == 0
    out = capsys.readouterr().out
    assert out.startswith('HOA: v1\nname: "F b & G F a"\n')
    assert out.endswith("--END--\n")
    _agrees(out, "[]<> a && <> b")


@needs_translate
def test_dot_and_json_formats(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["translate", "a U b", "--format", "dot"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith('digraph "a U b" {') and "peripheries=2" in dot
    assert main(["translate", "a U b", "--format", "json"]) == 0
    nba = from_json(json.loads(capsys.readouterr().out))
    assert nba.name == "a U b"
    f = parse("a U b")
    for prefix, loop in WORDS:
        assert accepts(nba, prefix, loop) == holds(f, prefix, loop)


@pytest.mark.parametrize(
    ("formula", "column"),
    [("a &&", 5), ("G (a", 5), ("a U", 4), ("a $ b", 3), ("", 1), ("a)", 2)],
)
def test_syntax_errors_exit_2_with_column_and_caret(
    formula: str, column: int, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["translate", formula]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert lines[0].startswith(f"ltlfleet translate: error: column {column}: ")
    assert lines[1] == f"  {formula}"
    assert lines[2] == "  " + " " * (column - 1) + "^"
    assert "Traceback" not in captured.err


def test_syntax_error_in_a_real_process_has_no_traceback() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "ltlfleet.cli.main", "translate", "a &&"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.splitlines()[0] == (
        "ltlfleet translate: error: column 5: unexpected end of formula: expected an operand"
    )
    assert "Traceback" not in proc.stderr


BATCH = """# a comment
F a

G F b
a &&
  # indented comment
a U b
G (a
X a
"""


@needs_translate
def test_file_batch_reports_bad_lines_and_keeps_going(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = tmp_path / "f.ltl"
    src.write_text(BATCH)
    assert main(["translate", "-F", str(src)]) == 2
    captured = capsys.readouterr()
    autos = parse_hoa_many(captured.out)
    assert [a.name for a in autos] == ["F a", "G F b", "a U b", "X a"]
    assert captured.out.count("--END--") == 4
    for text, formula in zip(
        captured.out.split("--END--\n")[:-1], ["F a", "G F b", "a U b", "X a"], strict=True
    ):
        _agrees(text + "--END--\n", formula)
    err = captured.err.splitlines()
    assert err[0] == (
        f"ltlfleet translate: {src}:5: column 5: unexpected end of formula: expected an operand"
    )
    assert err[1] == "  a &&" and err[2] == "      ^"
    assert err[3].startswith(f"ltlfleet translate: {src}:8: column 5: missing ')'")
    assert err[-1] == "ltlfleet translate: 2 formula(s) failed"


@needs_translate
def test_file_batch_from_stdin_all_good(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("G a\n\n[]<>a && []<>b\n"))
    assert main(["translate", "-F", "-"]) == 0
    autos = parse_hoa_many(capsys.readouterr().out)
    assert [a.name for a in autos] == ["G a", "G F a & G F b"]


@needs_translate
def test_file_batch_json_is_one_array(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "f.ltl"
    src.write_text("F a\nG b\n")
    assert main(["translate", "-F", str(src), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [from_json(d).name for d in data] == ["F a", "G b"]


@needs_translate
def test_output_file_is_written_atomically(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "aut.hoa"
    assert main(["translate", "G F a", "-o", str(out)]) == 0
    assert capsys.readouterr().out == ""
    good = out.read_text()
    assert parse_hoa(good).name == "G F a"
    # a failing run leaves the previous file alone and no temporary behind
    assert main(["translate", "G F (a", "-o", str(out)]) == 2
    assert out.read_text() == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["aut.hoa"]


@needs_translate
def test_output_file_with_batch_holds_the_good_formulas(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src, out = tmp_path / "f.ltl", tmp_path / "out.hoa"
    src.write_text("F a\nb &&\nG a\n")
    assert main(["translate", "-F", str(src), "-o", str(out)]) == 2
    assert capsys.readouterr().out == ""
    assert [a.name for a in parse_hoa_many(out.read_text())] == ["F a", "G a"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.ltl", "out.hoa"]


def test_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["translate"]) == 1
    assert "give either one FORMULA or -F FILE" in capsys.readouterr().err
    assert main(["translate", "a", "-F", "x"]) == 1
    capsys.readouterr()
    if _has_translate():
        missing = tmp_path / "nope.ltl"
        assert main(["translate", "-F", str(missing)]) == 2  # bad input (docs/exit-codes.md)
        assert f"cannot read {missing}" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["translate", "a", "--format", "svg"])


@needs_translate
def test_output_into_a_missing_directory_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "no" / "such" / "aut.hoa"
    assert main(["translate", "F a", "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"ltlfleet translate: error: cannot write {target}")
    assert "Traceback" not in err


def test_spot_lexical_rule_on_the_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["translate", "GFp1 & F1"]) == 0
    nba = parse_hoa(capsys.readouterr().out)
    assert set(nba.atoms) == {"p1", "F1"}  # GFp1 is G F p1; F1 is an atom


def test_exclusive_ap_groups(capsys: pytest.CaptureFixture[str]) -> None:
    regions = ",".join(f"R{i}" for i in range(1, 21))
    text = " & ".join(f"GF R{i}" for i in range(1, 20)) + " & G !R20"
    # 2**19 tableau terms in one state (a small budget makes the symbolic path stop soon)
    assert main(["translate", "--budget", "alphabet_letters=4096", text]) == 4
    assert "alphabet_letters" in capsys.readouterr().err
    assert main(["translate", "--exclusive-ap", regions, text]) == 0
    nba = parse_hoa(capsys.readouterr().out)
    assert nba.num_states == 20
    tour = [frozenset({f"R{i}"}) for i in range(1, 20)]
    assert accepts(nba, [], tour)
    assert not accepts(nba, [frozenset({"R20"})], tour)


def test_bad_exclusive_ap_and_budget_options(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["translate", "--exclusive-ap", "a", "F a"])
    assert exc.value.code == 2
    assert "two or more atom names" in capsys.readouterr().err
    assert main(["translate", "--exclusive-ap", "a,b", "--exclusive-ap", "b,c", "F a"]) == 2
    assert "in two groups" in capsys.readouterr().err
    assert main(["translate", "--budget", "automaton_states=2", "F a & F b"]) == 4
    assert "automaton_states" in capsys.readouterr().err
