"""``ltlfleet run --live``: serves the page, keeps it up after the run, stops on Ctrl-C;
``--replay-inputs`` reproduces the run; bad options get one clear line."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import urllib.request
from pathlib import Path

import yaml

from ltlfleet.cli.main import main

SCENARIO = {
    "name": "cli-live",
    "workspace": {"grid": {"rows": 3, "cols": 4, "cell_m": 1.0}},
    "robots": [{"name": "r0", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R4 && []<> R12"}],
    "strategy": "nominal",
    "duration_s": 5,
    "dt_s": 0.1,
}


def _interruptible() -> None:
    """Ctrl-C reaches the child even when the suite runs as a background job of a
    non-interactive shell (``bash .ci/run &``), which starts it with SIGINT ignored:
    an ignored signal is inherited, and Python then installs no KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _scenario(tmp_path: Path) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(SCENARIO))
    return path


def test_live_serves_keeps_the_page_up_and_stops_on_interrupt(tmp_path: Path) -> None:
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ltlfleet.cli.main", "run", str(_scenario(tmp_path)), "--live",
           "--port", "0", "--speed", "0", "--quiet", "--out", str(out)]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            preexec_fn=_interruptible)  # fmt: skip
    try:
        assert proc.stdout is not None
        first = proc.stdout.readline()
        assert first.startswith("live view: http://127.0.0.1:")
        url = first.split()[-1]
        lines = []
        while not (line := proc.stdout.readline()).startswith("run finished"):
            assert line, "the command ended before the run finished"
            lines.append(line)
        assert any(line.startswith("human inputs:") for line in lines)
        assert "ltlfleet live" in urllib.request.urlopen(url).read().decode()  # still up
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    doc = json.loads((out / "human_inputs.json").read_text())
    assert doc["format"] == "ltlfleet-human-inputs" and doc["records"] == []
    assert (out / "report.json").exists()


def test_replay_inputs_and_bad_options(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    sc = _scenario(tmp_path)
    inputs = tmp_path / "in.json"
    inputs.write_text(json.dumps({"format": "ltlfleet-human-inputs", "version": 1, "dt_s": 0.1,
                                  "records": [{"step": 5, "t_s": 0.5, "type": "block",
                                               "region": "R8"}]}))  # fmt: skip
    assert main(["run", str(sc), "--replay-inputs", str(inputs), "--quiet",
                 "--out", str(tmp_path / "o")]) == 0  # fmt: skip
    report = json.loads((tmp_path / "o" / "report.json").read_text())
    assert report["robots"][0]["replans"] >= 1
    inputs.write_text("{}")
    assert main(["run", str(sc), "--replay-inputs", str(inputs), "--quiet"]) == 2
    assert "not a ltlfleet-human-inputs file" in capsys.readouterr().err
    assert main(["run", str(sc), "--live", "--speed", "100", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--speed 100" in err


def test_distributed_live_is_watched_and_refuses_control(tmp_path: Path) -> None:
    from websockets.sync.client import connect

    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ltlfleet.cli.main", "run", str(_scenario(tmp_path)),
           "--distributed", "--live", "--port", "0", "--speed", "2", "--quiet",
           "--out", str(out)]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"},
                            preexec_fn=_interruptible)  # fmt: skip
    try:
        assert proc.stdout is not None
        first = proc.stdout.readline()
        assert first.startswith("live view (watch only"), first + proc.stderr.read()
        port = first.split(":")[-1].strip().rstrip("/")
        with connect(f"ws://127.0.0.1:{port}/ws", open_timeout=10) as ws:
            seen: dict[str, dict] = {}  # type: ignore[type-arg]
            ws.send(json.dumps({"type": "takeover", "robot": "r0"}))
            while "error" not in seen or "frame" not in seen or "plan" not in seen:
                m = json.loads(ws.recv(timeout=60))
                seen.setdefault(m["type"], m)
        assert seen["world"]["robots"][0]["drivable"] is False
        assert "cannot be driven" in seen["error"]["message"]
        assert seen["frame"]["robots"][0]["mode"] == "remote"
        assert seen["plan"]["targets"] == ["R4", "R12"]
        while not (line := proc.stdout.readline()).startswith("run finished"):
            assert line, "the command ended before the run finished"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert (out / "report.json").exists()
