"""The live view's server: the page over HTTP and the protocol over WebSocket, in a thread.

:class:`LiveServer` runs an asyncio loop (the ``websockets`` library, extra ``live``)
in a daemon thread. The simulation thread talks to it through two thread-safe doors:

* :meth:`LiveServer.publish` -- a server message to every viewer. It never blocks: the
  text is handed to the loop, and each viewer has its own outbox that keeps every
  ``world``/``plan``/``status`` message, in order, but of consecutive ``frame`` messages
  only the newest, so a slow viewer skips frames instead of slowing the run (or the
  other viewers).
* :attr:`LiveServer.inbox` -- accepted control messages ``(client id, ClientMessage)``
  for the simulation to apply between ticks; :meth:`LiveServer.reply` answers one client.

The server checks what needs no simulation state: the message is well formed, the
token is right (control messages only, when a token is set), and a robot has at most
one driver: a ``takeover`` of a robot another viewer holds is refused until that viewer
hands it back (or disconnects, which hands it back).
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import queue
import threading
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from http import HTTPStatus
from importlib import resources
from typing import TYPE_CHECKING, Any

from ltlfleet.adapters.web.protocol import ClientMessage, ProtocolError, parse_client
from ltlfleet.errors import MissingExtraError

if TYPE_CHECKING:
    from websockets.asyncio.server import Server, ServerConnection
    from websockets.http11 import Request, Response

__all__ = ["LiveServer", "is_loopback"]

_STATIC = {
    "/": ("index.html", "text/html; charset=utf-8"),
    "/index.html": ("index.html", "text/html; charset=utf-8"),
    "/live.js": ("live.js", "text/javascript; charset=utf-8"),
    "/live.css": ("live.css", "text/css; charset=utf-8"),
}


_PUMP_S = 0.04  # how often the loop forwards what the simulation published (25 Hz);
# more often costs the simulation dearly: each wake-up takes the GIL from its thread


def is_loopback(host: str) -> bool:
    """Whether ``host`` names this machine only (127.0.0.0/8, ::1, localhost)."""
    return host == "localhost" or host.startswith("127.") or host == "::1"


def _page(name: str) -> str:
    return resources.files("ltlfleet.adapters.web").joinpath(f"static/{name}").read_text("utf-8")


@dataclass(eq=False)
class _Viewer:
    """One connection: its outbox (ordered messages plus the newest frame)."""

    cid: int
    conn: ServerConnection
    outbox: deque[str] = field(default_factory=deque)
    frame: str | None = None
    wake: asyncio.Event = field(default_factory=asyncio.Event)


class LiveServer:
    """Serves the page and the WebSocket protocol at ``ws://host:port/ws``; see the module."""

    def __init__(
        self,
        robots: Sequence[str],
        regions: Sequence[str],
        *,
        host: str = "127.0.0.1",
        port: int = 8765,
        token: str | None = None,
        drivable: Sequence[str] | None = None,
    ) -> None:
        self.robots = tuple(robots)
        self.drivable = frozenset(self.robots if drivable is None else drivable)
        self.regions = tuple(regions)
        self.host, self.port, self.token = host, port, token
        self.inbox: queue.Queue[tuple[int, ClientMessage]] = queue.Queue()
        self.drivers: dict[str, int] = {}  # robot -> client id (server thread only)
        self._viewers: dict[int, _Viewer] = {}
        self._sticky: list[str] = []  # world first, then the latest plan per robot
        self._plans: dict[str, str] = {}
        self._last_frame: str | None = None
        # (type, message, text, client id or None for all): filled by the simulation's
        # thread, emptied by the loop every _PUMP_S (deque appends and pops are atomic)
        self._pending: deque[tuple[str, dict[str, Any], str, int | None]] = deque()
        self._next_id = 0
        self._loop: asyncio.AbstractEventLoop | None = None
        self._server: Server | None = None
        self._stopped: asyncio.Event | None = None
        self._thread: threading.Thread | None = None

    # ---- the simulation thread's side ----
    def start(self) -> int:
        """Bind and serve in a daemon thread; returns the port (useful with port 0)."""
        try:
            import websockets  # noqa: F401  (the seam to the library: fail early, name the extra)
        except ModuleNotFoundError:
            raise MissingExtraError("websockets", "live") from None
        ready = threading.Event()
        errors: list[BaseException] = []
        self._thread = threading.Thread(
            target=self._main, args=(ready, errors), name="ltlfleet-live", daemon=True
        )
        self._thread.start()
        ready.wait()
        if errors:
            raise errors[0]
        return self.port

    def stop(self) -> None:
        """Close every connection and stop the loop (idempotent)."""
        loop, stopped = self._loop, self._stopped
        if loop is not None and stopped is not None and self._thread is not None:
            with contextlib.suppress(RuntimeError):  # the loop is already closed
                loop.call_soon_threadsafe(stopped.set)
            self._thread.join(timeout=5.0)
        self._loop = None

    def publish(self, message: dict[str, Any]) -> None:
        """Send ``message`` to every viewer (and to later ones, for world and plans)."""
        if self._loop is None:
            return
        text = json.dumps(message, separators=(",", ":"), allow_nan=False)
        # A plain append: waking the loop from here would hand it the GIL at every tick.
        self._pending.append((str(message.get("type")), message, text, None))

    def reply(self, cid: int, message: dict[str, Any]) -> None:
        """Send ``message`` to client ``cid`` only."""
        if self._loop is not None:
            text = json.dumps(message, separators=(",", ":"))
            self._pending.append((str(message.get("type")), message, text, cid))

    @property
    def viewer_count(self) -> int:
        return len(self._viewers)

    # ---- the server thread's side ----
    def _main(self, ready: threading.Event, errors: list[BaseException]) -> None:
        loop = asyncio.new_event_loop()
        try:
            loop.run_until_complete(self._serve(ready))
        except BaseException as exc:  # reported to start(); nothing else to do here
            errors.append(exc)
            ready.set()
        finally:
            loop.close()

    async def _serve(self, ready: threading.Event) -> None:
        from websockets.asyncio.server import serve

        self._loop = asyncio.get_running_loop()
        self._stopped = asyncio.Event()
        async with serve(
            self._handle, self.host, self.port, process_request=self._http,
            compression=None, max_size=64 * 1024,
        ) as server:  # fmt: skip
            self._server = server
            self.port = int(next(iter(server.sockets)).getsockname()[1])
            ready.set()
            while not self._stopped.is_set():
                self._pump()
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(self._stopped.wait(), _PUMP_S)
            self._pump()

    def _pump(self) -> None:
        while self._pending:
            kind, message, text, cid = self._pending.popleft()
            if cid is None:
                self._fanout(kind, message, text)
            else:
                self._send_to(cid, text)

    def _http(self, conn: ServerConnection, request: Request) -> Response | None:
        path = request.path.partition("?")[0]
        if path == "/ws":
            return None
        hit = _STATIC.get(path)
        if hit is None:
            return conn.respond(HTTPStatus.NOT_FOUND, "not found\n")
        response = conn.respond(HTTPStatus.OK, _page(hit[0]))
        del response.headers["Content-Type"]
        response.headers["Content-Type"] = hit[1]
        response.headers["Cache-Control"] = "no-store"
        return response

    def _fanout(self, kind: str, message: dict[str, Any], text: str) -> None:
        if kind == "world":
            self._sticky = [text]
            self._plans.clear()
        elif kind == "plan":
            self._plans[str(message.get("robot"))] = text
        elif kind == "frame":
            self._last_frame = text
        for v in self._viewers.values():
            if kind == "frame":
                v.frame = text  # an unsent older frame is dropped: only the newest counts
            else:
                if v.frame is not None:  # keep the order: the frame before this message
                    v.outbox.append(v.frame)
                    v.frame = None
                v.outbox.append(text)
            v.wake.set()

    def _send_to(self, cid: int, text: str) -> None:
        v = self._viewers.get(cid)
        if v is not None:
            v.outbox.append(text)
            v.wake.set()

    async def _writer(self, v: _Viewer) -> None:
        while True:
            await v.wake.wait()
            v.wake.clear()
            while v.outbox:
                await v.conn.send(v.outbox.popleft())
            if v.frame is not None:
                text, v.frame = v.frame, None
                await v.conn.send(text)

    async def _handle(self, conn: ServerConnection) -> None:
        self._next_id += 1
        v = _Viewer(self._next_id, conn)
        v.outbox.extend([*self._sticky, *self._plans.values()])
        v.frame = self._last_frame
        v.wake.set()
        self._viewers[v.cid] = v
        writer = asyncio.create_task(self._writer(v))
        try:
            async for text in conn:
                self._receive(v.cid, text)
        except Exception:  # a broken connection ends this viewer only
            pass
        finally:
            writer.cancel()
            del self._viewers[v.cid]
            for robot in [r for r, c in self.drivers.items() if c == v.cid]:
                del self.drivers[robot]
                self.inbox.put((v.cid, ClientMessage("handback", robot)))

    def _receive(self, cid: int, text: str | bytes) -> None:
        try:
            msg = parse_client(text, self.robots, self.regions)
            self._authorise(cid, msg)
        except ProtocolError as exc:
            self._send_to(cid, json.dumps({"type": "error", "message": str(exc)}))
            return
        self.inbox.put((cid, msg))

    def _authorise(self, cid: int, msg: ClientMessage) -> None:
        if self.token is not None and not hmac.compare_digest(msg.token or "", self.token):
            raise ProtocolError(f"{msg.type}: a valid token is required for control messages")
        holder = self.drivers.get(msg.robot)
        if msg.type == "takeover":
            if msg.robot not in self.drivable:
                raise ProtocolError(f"takeover: {msg.robot} cannot be driven (see docs/mic.md)")
            if holder is not None and holder != cid:
                raise ProtocolError(f"takeover: {msg.robot} is driven by another viewer")
            self.drivers[msg.robot] = cid
        elif msg.type in ("drive", "handback"):
            if holder != cid:
                raise ProtocolError(f"{msg.type}: take {msg.robot} over first")
            if msg.type == "handback":
                del self.drivers[msg.robot]
