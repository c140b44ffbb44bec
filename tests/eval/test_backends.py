"""Backends of ``ltlfleet eval``: Ray gives the local records, resuming, Parquet files.

One local Ray instance for the module (``ray.init(num_cpus=2)`` through
``start_local``: starting Ray takes seconds) and one small batch of 4 episodes of
10 simulated seconds, run once on the local backend and once on Ray.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from ltlfleet.cli.main import main
from ltlfleet.errors import LtlfleetError
from ltlfleet.eval import EpisodeSpec, run_batch, without_timing
from ltlfleet.eval.ray_backend import LOOPBACK, check_reachable, start_local

# 2 families x 2 strategies x 1 scenario: 4 episodes
BATCH = ["--families", "corridor,grid", "--strategies", "nominal,local-comm", "--episodes",
         "1", "--duration", "10", "--seed", "3", "--quiet"]  # fmt: skip
SPECS = [EpisodeSpec(f, 0, 3, s, 10.0)
         for f in ("corridor", "grid") for s in ("nominal", "local-comm")]  # fmt: skip


def _descendants(root: int) -> set[int]:
    parent = {}
    for entry in os.listdir("/proc"):
        try:
            with open(f"/proc/{entry}/stat", encoding="utf-8") as fh:
                parent[int(entry)] = int(fh.read().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError):
            continue
    out, frontier = set(), {root}
    while frontier:
        frontier = {p for p, pp in parent.items() if pp in frontier} - out
        out |= frontier
    return out


def _listening_addresses(pids: set[int]) -> set[str]:
    """The local addresses (hex, as /proc/net/tcp* writes them) the processes listen on."""
    inodes = set()
    for pid in pids:
        try:
            links = [os.readlink(f"/proc/{pid}/fd/{fd}") for fd in os.listdir(f"/proc/{pid}/fd")]
        except OSError:
            continue
        inodes |= {x[8:-1] for x in links if x.startswith("socket:[")}
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table, encoding="utf-8") as fh:
            for line in fh.read().splitlines()[1:]:
                f = line.split()
                if f[3] == "0A" and f[9] in inodes:  # state LISTEN, one of theirs
                    out.add(f[1].split(":")[0])
    return out


def _records(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


@pytest.fixture(scope="module")
def ray_instance() -> Iterator[Any]:
    ray = start_local(2)
    yield ray
    ray.shutdown()


@pytest.fixture(scope="module")
def local_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("local")
    assert main(["eval", *BATCH, "--workers", "1", "--out", str(out)]) == 0
    return out


def test_ray_gives_the_local_records_episode_for_episode(
    ray_instance: Any, local_dir: Path, tmp_path: Path
) -> None:
    assert ray_instance.is_initialized()
    node = ray_instance.nodes()[0]["NodeManagerAddress"]
    assert node == LOOPBACK  # the local instance stays on this machine: every Ray
    listening = _listening_addresses(_descendants(os.getpid()))  # service on loopback
    loopback = {"0100007F", "0000000000000000FFFF00000100007F", "00000000000000000000000001000000"}
    assert listening and listening <= loopback, listening
    assert main(["eval", *BATCH, "--ray", "--workers", "2", "--out", str(tmp_path)]) == 0
    local, remote = _records(local_dir / "episodes.jsonl"), _records(tmp_path / "episodes.jsonl")
    assert [without_timing(r) for r in remote] == [without_timing(r) for r in local]
    # sorted by episode id: family in FAMILIES order (grid first), index, variant
    ids = ["grid-0000-local-comm", "grid-0000-nominal", "corridor-0000-local-comm",
           "corridor-0000-nominal"]  # fmt: skip
    assert [r["id"] for r in local] == ids
    assert all(r["error"] is None and r["per_robot"] for r in local)
    assert {r["timing"]["backend"] for r in local} == {"local"}
    assert {r["timing"]["backend"] for r in remote} == {"ray"}
    # Ray ran them in its own worker processes, and their CPU time is in the records
    me = f":{os.getpid()}"
    assert all(not r["timing"]["worker"].endswith(me) for r in remote)
    assert all(r["timing"]["cpu_s"] > 0 and r["timing"]["wall_s"] > 0 for r in remote)
    assert (tmp_path / "scenarios" / "grid-0000-nominal.yaml").is_file()


def test_ray_address_joins_a_running_cluster(ray_instance: Any, local_dir: Path,
                                             tmp_path: Path) -> None:  # fmt: skip
    """``RAY_ADDRESS=... ltlfleet eval --ray`` in another process runs on this module's
    instance (standing in for a cluster started with ``ray start --head``)."""
    address = ray_instance.get_runtime_context().gcs_address
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    env["RAY_ADDRESS"] = address
    argv = [sys.executable, "-m", "ltlfleet.cli.main", "eval", *BATCH, "--ray",
            "--families", "grid", "--out", str(tmp_path)]  # fmt: skip
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr and "[20" not in done.stderr  # no Ray log lines
    remote = _records(tmp_path / "episodes.jsonl")
    local = [r for r in _records(local_dir / "episodes.jsonl") if r["spec"]["family"] == "grid"]
    assert [without_timing(r) for r in remote] == [without_timing(r) for r in local]
    assert {r["timing"]["backend"] for r in remote} == {"ray"}


def test_resume_skips_done_episodes_and_recovers_a_truncated_line(
    local_dir: Path, tmp_path: Path
) -> None:
    lines = (local_dir / "episodes.jsonl").read_text(encoding="utf-8").splitlines()
    # a killed run: two episodes done (out of order), the third cut off while written
    cut = lines[1][: len(lines[1]) // 2]
    (tmp_path / "episodes.jsonl").write_text(f"{lines[3]}\n{lines[0]}\n{cut}", encoding="utf-8")
    finished: list[str] = []
    res = run_batch(SPECS, tmp_path, workers=1, on_skip=finished.append,
                    on_done=lambda rec: finished.append(rec["id"]))  # fmt: skip
    assert finished.pop(0) == 2  # the progress starts at the skipped episodes
    assert res.skipped == 2 and res.dropped_tail and res.others == 0
    want = [json.loads(x)["id"] for x in (lines[1], lines[2])]
    assert sorted(finished) == sorted(want) == sorted(r["id"] for r in res.ran)
    got = (tmp_path / "episodes.jsonl").read_text(encoding="utf-8").splitlines()
    assert [without_timing(json.loads(x)) for x in got] == [
        without_timing(json.loads(x)) for x in lines
    ]
    assert got[0] == lines[0] and got[3] == lines[3]  # the skipped ones kept as they were
    assert list(res.records) == [json.loads(x) for x in got]


def test_cli_says_what_it_skipped(
    local_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copy(local_dir / "episodes.jsonl", tmp_path / "episodes.jsonl")
    before = (tmp_path / "episodes.jsonl").read_text(encoding="utf-8")
    capsys.readouterr()
    assert main(["eval", *BATCH, "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "skipped 4 episodes already in" in err and "0 episodes run" in err
    assert (tmp_path / "episodes.jsonl").read_text(encoding="utf-8") == before


def test_a_results_file_of_another_batch_is_refused(
    local_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    lines = (local_dir / "episodes.jsonl").read_text(encoding="utf-8").splitlines()
    (tmp_path / "episodes.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    capsys.readouterr()
    assert main(["eval", *BATCH, "--duration", "5", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "duration_s 10.0 (asked: 5.0)" in err and "--fresh" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    bad = [lines[0], "{not json", *lines[1:]]
    (tmp_path / "episodes.jsonl").write_text("\n".join(bad) + "\n", encoding="utf-8")
    assert main(["eval", *BATCH, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "episodes.jsonl:2: not a JSON record" in err
    assert (tmp_path / "episodes.jsonl").read_text(encoding="utf-8").count("{not json") == 1


def test_parquet_files_round_trip(local_dir: Path) -> None:
    import pyarrow.parquet as pq

    records = _records(local_dir / "episodes.jsonl")
    eps = pq.read_table(local_dir / "episodes.parquet").to_pylist()
    assert [e["id"] for e in eps] == [r["id"] for r in records]
    for e, r in zip(eps, records, strict=True):
        assert e["spec.family"] == r["spec"]["family"] and e["variant"] == r["variant"]
        assert e["spec.duration_s"] == 10.0 and e["robots"] == r["robots"]
        assert e["totals.collisions"] == r["totals"]["collisions"]
        assert e["totals.collisions_by_kind.person"] == r["totals"]["collisions_by_kind"]["person"]
        assert e["timing.cpu_s"] == r["timing"]["cpu_s"]
    robots = pq.read_table(local_dir / "robots.parquet").to_pylist()
    assert len(robots) == sum(r["robots"] for r in records)
    expect = [(r["id"], p["name"], p["suffix_cycles"]) for r in records for p in r["per_robot"]]
    assert [(x["id"], x["name"], x["suffix_cycles"]) for x in robots] == expect


def test_missing_extras_are_named(
    local_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:  # fmt: skip
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    capsys.readouterr()
    assert main(["eval", *BATCH, "--ray", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "pip install 'ltlfleet[ray]'" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    shutil.copy(local_dir / "episodes.jsonl", tmp_path / "episodes.jsonl")
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    assert main(["eval", *BATCH, "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "skipped the Parquet files" in err and "pip install 'ltlfleet[parquet]'" in err
    assert not (tmp_path / "episodes.parquet").exists()


def test_parquet_flattening_of_uneven_records(tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    from ltlfleet.eval.parquet import write_parquet

    ok = {"id": "grid-0000-nominal", "spec": {"family": "grid", "index": 0}, "variant": "nominal",
          "meta": {"swap": True, "target": "person"}, "error": None,
          "totals": {"collisions": 1, "event_counts": {"replan": 2}},
          "per_robot": [{"name": "r0", "collisions_by_kind": {"robot": 1}}]}  # fmt: skip
    other = {"id": "grid-0001-nominal", "spec": {"family": "grid", "index": 1},
             "variant": "nominal", "meta": {"target": 3}, "error": None,
             "totals": {"collisions": 0, "event_counts": {"shield": 4}},
             "per_robot": [{"name": "r0", "extra": [1, 2]}]}  # fmt: skip
    broken = {"id": "grid-0002-nominal", "spec": {"family": "grid", "index": 2},
              "variant": "nominal", "error": "ScenarioError: x", "totals": {},
              "per_robot": []}  # fmt: skip
    write_parquet([ok, other, broken], tmp_path)
    eps = pq.read_table(tmp_path / "episodes.parquet").to_pydict()
    assert eps["meta.swap"] == [True, None, None]  # missing: null
    assert eps["meta.target"] == ['"person"', "3", None]  # mixed types: JSON text
    assert eps["totals.event_counts.replan"] == [2, 0, None]  # no such event: 0
    assert eps["totals.event_counts.shield"] == [0, 4, None]
    assert eps["error"] == [None, None, "ScenarioError: x"]
    robots = pq.read_table(tmp_path / "robots.parquet").to_pydict()
    assert robots["id"] == ["grid-0000-nominal", "grid-0001-nominal"]
    assert robots["collisions_by_kind.robot"] == [1, None]
    assert robots["extra"] == [None, "[1, 2]"]  # a list: its JSON text


def test_an_unreachable_ray_address_fails_at_once() -> None:
    with pytest.raises(LtlfleetError, match=r"RAY_ADDRESS=127\.0\.0\.1:1 .*ray start --head"):
        check_reachable("127.0.0.1:1")  # loopback, nothing listens on port 1
    check_reachable("auto")  # other forms are Ray's to resolve
