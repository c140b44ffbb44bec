"""The batch report: Wilson intervals, the table from hand-made records, the CLI's files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from scipy.stats import binomtest

from ltlfleet.cli.main import main
from ltlfleet.errors import FormatError
from ltlfleet.eval.figures import FIGURES
from ltlfleet.eval.report import (
    parse_records,
    report_markdown,
    report_rows,
    success_by_people,
    wilson_interval,
)

PNG = b"\x89PNG\r\n\x1a\n"
KINDS0 = {"robot": 0, "person": 0, "obstacle": 0}


def robot(sat: bool, first: float | None, person: int = 0, robot_: int = 0,
          fault_person: int = 0, fault_robot: int = 0) -> dict[str, Any]:  # fmt: skip
    by_kind = {"robot": robot_, "person": person, "obstacle": 0}
    fault = {"robot": fault_robot, "person": fault_person, "obstacle": 0}
    return {"name": "r", "satisfied": sat, "suffix_cycles": int(sat), "first_cycle_s": first,
            "collisions_by_kind": by_kind, "collisions_at_fault_by_kind": fault,
            "collisions_at_fault": fault_person + fault_robot,
            "collisions_passive": person + robot_ - fault_person - fault_robot}  # fmt: skip


def record(family: str, variant: str, people: int, robots: list[dict[str, Any]],
           hours: float, **totals: Any) -> dict[str, Any]:  # fmt: skip
    tot = {"trap_entries": 0, "replans_total": 0, "solver_failures": 0, "tree_failures": 0,
           "event_counts": {}, **totals}  # fmt: skip
    return {"schema": "ltlfleet.eval/1", "variant": variant, "people": people,
            "spec": {"family": family, "index": 0, "seed": 3, "strategy": variant,
                     "duration_s": 180.0},
            "error": None, "robots": len(robots), "robot_hours": hours, "totals": tot,
            "per_robot": robots}  # fmt: skip


def legacy_robot() -> dict[str, Any]:
    """A robot entry from before first_cycle_s and at-fault-by-kind: 2 person contacts,
    both at fault (so the kinds of its at-fault contacts are determined)."""
    return {"name": "e", "satisfied": True, "suffix_cycles": 2,
            "collisions_by_kind": {"robot": 0, "person": 2, "obstacle": 0},
            "collisions_at_fault": 2, "collisions_passive": 0}  # fmt: skip


def batch() -> list[dict[str, Any]]:
    g1 = record("grid", "local-comm", 2, [robot(True, 30.0, person=1, robot_=1, fault_robot=1),
                                           robot(False, None, person=2, fault_person=1)],
                0.1, trap_entries=1, replans_total=3, solver_failures=2, tree_failures=1)
    g2 = record("grid", "local-comm", 0, [robot(True, 50.0), robot(True, 70.0)], 0.1,
                replans_total=1)
    err = {"schema": "ltlfleet.eval/1", "variant": "local-comm", "error": "Boom: x",
           "spec": {"family": "corridor", "index": 1, "seed": 3, "strategy": "local-comm",
                    "duration_s": 180.0}, "totals": {}, "per_robot": []}
    old = record("corridor", "nominal", 1, [legacy_robot()], 0.05,
                 event_counts={"solver_failure": 0})
    del old["totals"]["solver_failures"], old["totals"]["tree_failures"]
    return [g1, g2, err, old]  # fmt: skip


@pytest.mark.parametrize(("k", "n"), [(0, 1), (1, 1), (0, 10), (3, 4), (5, 10), (17, 40),
                                      (99, 100), (250, 500)])  # fmt: skip
def test_wilson_interval_against_scipy(k: int, n: int) -> None:
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(ci.low, abs=1e-9) and hi == pytest.approx(ci.high, abs=1e-9)


def test_wilson_interval_holds_the_proportion_even_at_the_ends() -> None:
    """All or none successes: p is an end of its interval (rounding put 941/941 outside,
    and the report's error bar went negative: matplotlib raised on a 300-scenario batch)."""
    for n in range(1, 1200):
        for k in {0, 1, n // 2, n - 1, n}:
            lo, hi = wilson_interval(k, n)
            assert lo <= k / n <= hi
        assert wilson_interval(n, n)[1] == 1.0 and wilson_interval(0, n)[0] == 0.0


def test_wilson_interval_known_values() -> None:
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.27754), abs=1e-5)
    assert wilson_interval(5, 10) == pytest.approx((0.23659, 0.76341), abs=1e-5)
    assert wilson_interval(10, 10) == pytest.approx((0.72246, 1.0), abs=1e-5)
    with pytest.raises(ValueError):
        wilson_interval(1, 0)


def test_table_from_hand_made_records() -> None:
    rows = report_rows(batch())
    assert [(r["family"], r["variant"]) for r in rows] == [
        ("grid", "local-comm"), ("corridor", "local-comm"), ("corridor", "nominal"),
        ("all", "local-comm"), ("all", "nominal"),
    ]  # fmt: skip
    grid, cor_lc, cor_nom, all_lc, all_nom = rows
    lo, hi = wilson_interval(3, 4)
    assert grid == grid | {
        "episodes": 2, "errors": 0, "robots": 4, "robot_hours": 0.2, "satisfied": 3,
        "success_pct": 75.0, "success_lo_pct": round(100 * lo, 1),
        "success_hi_pct": round(100 * hi, 1),
        "fault_person": 1, "fault_robot": 1, "passive_person": 2, "passive_robot": 0,
        "fault_person_per_rh": 5.0, "fault_robot_per_rh": 5.0,
        "passive_person_per_rh": 10.0, "passive_robot_per_rh": 0.0,
        "trap_entries": 1, "first_cycle_robots": 3,
        "first_cycle_median_s": 50.0, "first_cycle_p90_s": 66.0,  # 50 + 0.8 * (70 - 50)
        "replans_per_robot": 1.0, "solver_failures": 2, "tree_failures": 1,
    }  # fmt: skip
    assert (cor_lc["episodes"], cor_lc["errors"], cor_lc["robots"]) == (1, 1, 0)
    assert cor_lc["success_pct"] is None and cor_lc["fault_person_per_rh"] is None
    # the legacy record: at-fault kinds derived, first cycle and tree failures unknown
    assert cor_nom["fault_person_per_rh"] == 40.0 and cor_nom["passive_person_per_rh"] == 0.0
    assert cor_nom["success_pct"] == 100.0 and cor_nom["first_cycle_median_s"] is None
    assert cor_nom["solver_failures"] == 0 and cor_nom["tree_failures"] is None
    assert {k: v for k, v in all_lc.items() if k != "family"} == {
        k: (3 if k == "episodes" else 1 if k == "errors" else v)
        for k, v in grid.items() if k != "family"
    }  # fmt: skip
    assert {k: v for k, v in all_nom.items() if k != "family"} == {
        k: v for k, v in cor_nom.items() if k != "family"
    }


def test_markdown_table_cells() -> None:
    md = report_markdown(report_rows(batch()), title="T", intro="i", figures=FIGURES)
    lines = md.splitlines()
    assert lines[0] == "# T" and lines[4].startswith("| family | strategy | episodes |")
    assert lines[5].startswith("|---|---|---:|")
    lo, hi = (round(100 * x, 1) for x in wilson_interval(3, 4))
    assert lines[6] == (f"| grid | local-comm | 2 | 0 | 4 | 75.0 [{lo:.1f}, {hi:.1f}] | 5.00 | "
                        "5.00 | 10.00 | 0.00 | 1 | 50.0 | 66.0 | 1.00 | 2 | 1 |")  # fmt: skip
    assert lines[7] == ("| corridor | local-comm | 1 | 1 | 0 | - | - | - | - | - | 0 | - | - | - "
                        "| 0 | 0 |")  # fmt: skip
    assert all(line.count("|") == 17 for line in lines[4:11])
    assert [f"![{c}]({n})" for n, c in FIGURES] == [x for x in lines if x.startswith("![")]


def test_success_by_people() -> None:
    assert success_by_people(batch()) == {"local-comm": {0: (2, 2), 2: (1, 2)},
                                          "nominal": {1: (1, 1)}}  # fmt: skip


def _write(path: Path, records: list[dict[str, Any]]) -> Path:
    path.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    return path


def test_cli_writes_report_and_figures_from_a_records_file(tmp_path: Path) -> None:
    src = _write(tmp_path / "episodes.jsonl", batch())
    out = tmp_path / "rep"
    assert main(["eval", "--report", str(out), "--records", str(src)]) == 0
    names = {p.name for p in out.iterdir()}
    assert names == {"report.md", *(n for n, _ in FIGURES)}
    for name, _ in FIGURES:
        data = (out / name).read_bytes()
        assert data.startswith(PNG) and len(data) > 5000
    md = (out / "report.md").read_text(encoding="utf-8")
    assert "| grid | local-comm | 2 | 0 | 4 | 75.0 [" in md
    # the same report from the batch directory: stable, from the records alone
    again = tmp_path / "again"
    assert main(["eval", "--report", str(again), "--records", str(tmp_path)]) == 0
    assert (again / "report.md").read_bytes() == (out / "report.md").read_bytes()


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (None, "cannot read"),
        ("", "no episode records"),
        ('{"schema": "ltlfleet.eval/1", "spec": {"fam', "not JSON"),
        ('{"schema": "ltlfleet.report/2"}\n', "not an ltlfleet eval record"),
        ('{"schema": "ltlfleet.eval/1", "variant": "x", "spec": {"family": "grid"}}\n',
         "spec.duration_s"),
        ('{"schema": "ltlfleet.eval/1", "variant": "x", "spec": {"family": "grid", '
         '"duration_s": 9}, "error": null}\n', "valid 'per_robot'"),
        (json.dumps({**batch()[1], "per_robot": [{"satisfied": True, "first_cycle_s": "soon"}]}),
         "wrong type"),
    ],
)  # fmt: skip
def test_bad_records_file_exit_2_and_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str | None, words: str
) -> None:
    src = tmp_path / "episodes.jsonl"
    if content is not None:
        good = json.dumps(batch()[0]) + "\n"
        src.write_text(good + content if content else "", encoding="utf-8")
    out = tmp_path / "rep"
    assert main(["eval", "--report", str(out), "--records", str(src)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err and "Traceback" not in err
    assert not out.exists()


def test_records_needs_report_and_parse_names_the_line(tmp_path: Path) -> None:
    src = _write(tmp_path / "e.jsonl", batch())
    assert main(["eval", "--records", str(src)]) == 2
    with pytest.raises(FormatError, match=r"f\.jsonl:2: not JSON"):
        parse_records(json.dumps(batch()[0]) + "\n{oops\n", "f.jsonl")


def test_unwritable_report_dir_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = _write(tmp_path / "episodes.jsonl", batch())
    blocker = tmp_path / "rep"
    blocker.write_text("a file, not a directory", encoding="utf-8")
    assert main(["eval", "--report", str(blocker), "--records", str(src)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cannot write the report" in err
    assert blocker.read_text(encoding="utf-8") == "a file, not a directory"


def test_write_files_is_all_or_nothing(tmp_path: Path) -> None:
    from ltlfleet.eval.report_files import write_files

    out = tmp_path / "d"
    with pytest.raises(FormatError, match="cannot write the report"):
        write_files(out, {"a.md": b"x", "missing/b.png": b"y"})  # the second cannot be written
    assert list(out.iterdir()) == []  # a.md not renamed into place, its part file removed
    assert [p.name for p in write_files(out, {"a.md": b"x"})] == ["a.md"]
    assert (out / "a.md").read_bytes() == b"x" and len(list(out.iterdir())) == 1
