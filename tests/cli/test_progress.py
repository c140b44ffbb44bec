"""Progress lines: silent for quick work, a line (then the time taken) for slow work."""

from __future__ import annotations

import io
import threading

from ltlfleet.cli._progress import stage


def test_quick_work_prints_nothing() -> None:
    out = io.StringIO()
    with stage("building", after_s=30.0, stream=out):
        pass
    assert out.getvalue() == ""


def test_slow_work_says_what_it_does_and_how_long_it_took() -> None:
    out = io.StringIO()
    with stage("building the workspace", after_s=0.0, every_s=30.0, stream=out):
        for _ in range(1000):  # the watcher prints at once (after_s = 0): wait for it
            if out.getvalue():
                break
            threading.Event().wait(0.01)
    lines = out.getvalue().splitlines()
    assert lines[0] == "ltlfleet: building the workspace ..."
    assert lines[-1].startswith("ltlfleet: building the workspace: done in ")


def test_quiet_silences_it() -> None:
    out = io.StringIO()
    with stage("x", after_s=0.0, quiet=True, stream=out):
        threading.Event().wait(0.05)
    assert out.getvalue() == ""
