"""A run served live: wire a prepared scenario to the page, run it, keep the page up.

:func:`start_live` makes every robot drivable (:func:`~ltlfleet.runtime.remote_input.
with_remote_inputs`), starts the :class:`~ltlfleet.adapters.web.server.LiveServer` and
returns a :class:`LiveRun` whose :attr:`~LiveRun.session` is the runner's
``before_tick`` hook. After the run, :meth:`LiveRun.write_inputs` writes
``human_inputs.json`` and :meth:`LiveRun.serve_forever` keeps the final state on the
page until the process is interrupted.
"""

from __future__ import annotations

import secrets
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ltlfleet.adapters.web.changes import Changes, changes_for, write_records
from ltlfleet.adapters.web.server import LiveServer, is_loopback
from ltlfleet.adapters.web.session import LiveSession
from ltlfleet.planning import Plan
from ltlfleet.runtime.remote_input import with_remote_inputs
from ltlfleet.runtime.setup import Prepared
from ltlfleet.sim.world import SimModel

__all__ = ["LiveOptions", "LiveRun", "start_live", "start_watch"]


@dataclass(frozen=True, slots=True)
class LiveOptions:
    """Where to serve and how fast: ``speed`` 0 is as fast as possible; ``token`` None
    means none, unless ``require_token`` or a non-loopback host asks for one (made up)."""

    host: str = "127.0.0.1"
    port: int = 8765
    token: str | None = None
    require_token: bool = False
    speed: float = 1.0


@dataclass(frozen=True, slots=True, eq=False)
class LiveRun:
    """A started live view: the prepared run to simulate, the server and the session."""

    prepared: Prepared | None  # None: a distributed run, watched only
    server: LiveServer
    session: LiveSession
    dt_s: float

    @property
    def url(self) -> str:
        host = f"[{self.server.host}]" if ":" in self.server.host else self.server.host
        query = f"?token={self.server.token}" if self.server.token else ""
        return f"http://{host}:{self.server.port}/{query}"

    def write_inputs(self, out: Path) -> Path:
        """Write ``out/human_inputs.json``, the page's inputs for an exact replay."""
        return write_records(out / "human_inputs.json", self.session.records, dt_s=self.dt_s)

    def serve_forever(self) -> None:
        """Keep serving the final state until KeyboardInterrupt (then stop the server)."""
        try:
            while True:
                self.session.after_run()
        finally:
            self.server.stop()


def start_live(prep: Prepared, options: LiveOptions, *, duration_s: float) -> LiveRun:
    """Start serving ``prep`` (see the module docstring); OSError if the port is taken."""
    drivable_prep, remote = with_remote_inputs(prep)
    token = _token(options)
    names = prep.model.robot_names
    server = LiveServer(
        names, prep.model.workspace.names, host=options.host, port=options.port, token=token,
        drivable=[names[i] for i in sorted(remote)],
    )  # fmt: skip
    server.start()
    timeout = min((c.mic.takeover_timeout_s for c in prep.contexts), default=0.5)
    session = LiveSession(server, changes_for(drivable_prep, remote), duration_s=duration_s,
                          speed=options.speed, input_timeout_s=timeout)  # fmt: skip
    return LiveRun(drivable_prep, server, session, prep.model.dt_s)


def _token(options: LiveOptions) -> str | None:
    if options.token is None and (options.require_token or not is_loopback(options.host)):
        return secrets.token_urlsafe(12)
    return options.token


def start_watch(
    model: SimModel, plans: Sequence[Plan], ltl: Sequence[str], options: LiveOptions, *,
    duration_s: float,
) -> LiveRun:  # fmt: skip
    """Serve a run whose agents are elsewhere (``ltlfleet sim``, ``run --distributed``):
    the page watches and paces it; takeover, task changes and blocks are refused."""
    server = LiveServer(model.robot_names, model.workspace.names, host=options.host,
                        port=options.port, token=_token(options), drivable=())  # fmt: skip
    server.start()
    changes = Changes(model.robot_names, model.workspace, model.robots[0].task.ts,
                      [r.task for r in model.robots], list(ltl), {})  # fmt: skip
    session = LiveSession(server, changes, duration_s=duration_s, speed=options.speed,
                          plans=plans)  # fmt: skip
    return LiveRun(None, server, session, model.dt_s)
