"""Running fuzz cases: in-process through ``main(argv)``, or in a forked child process with
an address-space limit, a time limit and its peak RSS measured; and the verdict on each.

A forked child starts with the parent's modules already imported, so a case costs its own
work only (a fresh interpreter would spend seconds importing numpy, scipy and CasADi),
yet it is a real process: its memory, crashes and output are its own.
"""

from __future__ import annotations

import contextlib
import io
import os
import resource
import signal
import sys
import tempfile
import traceback
from dataclasses import dataclass
from pathlib import Path

from cases import Case

from ltlfleet import errors

DOCUMENTED = frozenset(v for k, v in vars(errors).items() if k.startswith("EXIT_"))
MEMORY_BUDGET_MIB = 2048  # peak RSS of one case
CPU_BUDGET_S = 30  # CPU seconds of one case (wall time is unreliable on a loaded host)
TIME_LIMIT_S = 60  # the child is killed past this much CPU


@dataclass(frozen=True)
class Outcome:
    case: Case
    status: int | None  # None: killed by a signal
    stderr: str
    peak_rss_mib: float = 0.0
    signal: int | None = None
    cpu_s: float = 0.0

    def problems(self) -> list[str]:
        """Why this outcome breaks the contract (empty: it is fine)."""
        out = []
        if self.signal is not None:
            out.append(f"killed by signal {self.signal}")
        elif self.status not in DOCUMENTED:
            out.append(f"exit status {self.status} is not in docs/exit-codes.md")
        if "Traceback" in self.stderr or 'File "' in self.stderr:
            out.append("traceback on stderr")
        if self.status not in (0, None):
            lines = self.stderr.strip().splitlines()
            if not lines:
                out.append("failed without a message")
            elif not lines[0].startswith("ltlfleet"):
                out.append(f"first stderr line does not name the command: {lines[0][:80]!r}")
            if len(lines) > 30:
                out.append(f"{len(lines)} lines on stderr")
        if self.peak_rss_mib > MEMORY_BUDGET_MIB:
            out.append(f"peak RSS {self.peak_rss_mib:.0f} MiB")
        if self.cpu_s > CPU_BUDGET_S:
            out.append(f"{self.cpu_s:.0f} s of CPU")
        return out


def _materialise(case: Case, where: Path) -> list[str]:
    for name, body in case.files:
        (where / name).write_bytes(body)
    return [a.replace("{dir}", str(where)) for a in case.argv]


def _call_main(argv: list[str]) -> int:
    from ltlfleet.cli.main import main

    try:
        return main(argv)
    except SystemExit as exc:  # argparse: usage errors (2), --help (0)
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)


def run_in_process(case: Case) -> Outcome:
    """Run through ``main(argv)``; an escaping exception is recorded as a traceback."""
    err, out = io.StringIO(), io.StringIO()
    with tempfile.TemporaryDirectory() as tmp:
        argv = _materialise(case, Path(tmp))
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                status = _call_main(argv)
            except Exception:
                traceback.print_exc()
                status = 1
    return Outcome(case, status, err.getvalue())


def _child(argv: list[str], out_path: str, err_path: str, limit_bytes: int) -> None:
    """The forked child: limits, fresh stdout/stderr, the command; never returns."""
    status = 1
    try:
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))
        resource.setrlimit(resource.RLIMIT_CPU, (TIME_LIMIT_S, TIME_LIMIT_S + 5))
        sys.stdout = open(out_path, "w", encoding="utf-8")  # noqa: SIM115 (closed by _exit)
        sys.stderr = open(err_path, "w", encoding="utf-8")  # noqa: SIM115
        try:
            status = _call_main(argv)
        except BaseException:
            traceback.print_exc()
            status = 1
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(status)


def _vm_size_bytes() -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmSize:"):
            return int(line.split()[1]) * 1024
    return 0


_WARM: list[bool] = []


def warm() -> None:
    """Import once in the parent what every command imports, so children need not."""
    if not _WARM:
        import ltlfleet.io.plot_run  # noqa: F401  (matplotlib, for run's figure)
        from ltlfleet.automata.translate import translate  # noqa: F401
        from ltlfleet.cli.main import build_parser

        build_parser()
        _WARM.append(True)


def run_forked(case: Case) -> Outcome:
    """Run in a forked child; its address space may grow by MEMORY_BUDGET_MIB past the
    parent's (which holds the native libraries already), its CPU time is limited."""
    warm()
    limit = _vm_size_bytes() + MEMORY_BUDGET_MIB * 2**20
    with tempfile.TemporaryDirectory() as tmp:
        argv = _materialise(case, Path(tmp))
        out_path, err_path = os.path.join(tmp, "stdout"), os.path.join(tmp, "stderr")
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            _child(argv, out_path, err_path, limit)
        _, wstatus, usage = os.wait4(pid, 0)
        err = Path(err_path).read_text(encoding="utf-8", errors="replace")
    rss, cpu = usage.ru_maxrss / 1024, usage.ru_utime + usage.ru_stime
    if os.WIFSIGNALED(wstatus):
        return Outcome(case, None, err, rss, os.WTERMSIG(wstatus), cpu)
    return Outcome(case, os.WEXITSTATUS(wstatus), err, rss, cpu_s=cpu)
