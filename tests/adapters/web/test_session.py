"""The live session without a browser: controls, drive timeouts, records, exact replay."""

from __future__ import annotations

import itertools

import numpy as np

from ltlfleet.adapters.web.changes import changes_for, read_records, replay_hook, write_records
from ltlfleet.adapters.web.protocol import ClientMessage
from ltlfleet.adapters.web.server import LiveServer
from ltlfleet.adapters.web.session import LiveSession
from ltlfleet.runtime.remote_input import with_remote_inputs
from ltlfleet.runtime.setup import prepare, run_scenario
from ltlfleet.runtime.tick_hook import TickState
from support.live import live_scenario


class Script:
    """Feeds messages into the server's inbox at given ticks; advances a fake clock."""

    def __init__(self, server: LiveServer, at: dict[int, list[ClientMessage]]) -> None:
        self.server, self.at, self.now = server, at, 0.0

    def clock(self) -> float:
        return self.now


def _live(sc, at, *, tick_wall_s=0.1):  # type: ignore[no-untyped-def]
    prep, remote = with_remote_inputs(prepare(sc))
    server = LiveServer(prep.model.robot_names, prep.model.workspace.names)  # not started
    script = Script(server, at)
    session = LiveSession(server, changes_for(prep, remote), duration_s=sc.duration_s, speed=0,
                          clock=script.clock)  # fmt: skip

    def hook(state: TickState):  # type: ignore[no-untyped-def]
        script.now = state.step * tick_wall_s
        for msg in at.get(state.step, []):
            server.inbox.put((1, msg))
        return session(state)

    return prep, session, run_scenario(sc, prepared=prep, before_tick=hook)


def _drive(v: float, w: float) -> ClientMessage:
    return ClientMessage("drive", "rosie0", v_mps=v, w_radps=w)


def test_page_inputs_are_recorded_and_replay_exactly(tmp_path) -> None:  # type: ignore[no-untyped-def]
    sc = live_scenario(duration_s=40)
    at = {
        20: [ClientMessage("takeover", "rosie0"), _drive(0.3, 0.0)],
        25: [_drive(0.3, 0.35)],
        60: [ClientMessage("task", "rosie1", ltl="[]<> R1 && []<> R30")],
        61: [ClientMessage("task", "rosie1", ltl="[]<> (R1 &&")],  # refused: nothing changes
        80: [ClientMessage("block", region="R15")],
        90: [ClientMessage("handback", "rosie0")],
    }
    prep, session, live = _live(sc, at)
    kinds = [(r["step"], r["type"]) for r in session.records]
    assert (20, "takeover") in kinds and (60, "task") in kinds and (80, "block") in kinds
    assert (61, "task") not in kinds
    # drive messages stop counting after the input timeout (0.5 s on the fake wall clock)
    drives = [r for r in session.records if r["type"] == "drive"]
    assert drives[0]["step"] == 20 and drives[0]["v_mps"] == 0.3
    assert drives[1]["step"] == 25 and drives[1]["w_radps"] == 0.35
    assert drives[2]["step"] == 31 and drives[2]["v_mps"] is None  # 0.6 s after the last
    assert live.trace.human_driven[20:30, 0].all() and not live.trace.human_driven[:20].any()
    path = write_records(tmp_path / "human_inputs.json", session.records, dt_s=sc.dt_s)
    replay_prep, remote = with_remote_inputs(prepare(sc))
    hook = replay_hook(changes_for(replay_prep, remote), read_records(path))
    again = run_scenario(sc, prepared=replay_prep, before_tick=hook)
    np.testing.assert_array_equal(live.trace.robots, again.trace.robots)
    np.testing.assert_array_equal(live.trace.human_driven, again.trace.human_driven)
    assert live.events == again.events
    ws = prep.model.workspace
    assert ws.index_of("R15") not in again.final_plans[0].prefix + again.final_plans[0].suffix


def test_pause_holds_the_run_and_step_advances_one_tick() -> None:
    sc = live_scenario(duration_s=2)
    prep, remote = with_remote_inputs(prepare(sc))
    server = LiveServer(prep.model.robot_names, prep.model.workspace.names)
    session = LiveSession(server, changes_for(prep, remote), duration_s=2, speed=0)
    statuses: list[tuple[int, str]] = []
    session._status = lambda state: statuses.append((state.step, session.state_name))  # type: ignore[method-assign]
    script = {3: "pause", 4: "step", 5: "resume"}  # what the page sends, queued before the tick

    def hook(state: TickState):  # type: ignore[no-untyped-def]
        if state.step in script:
            server.inbox.put((1, ClientMessage(script[state.step])))
        return session(state)

    run_scenario(sc, prepared=prep, before_tick=hook)
    assert statuses[1:] == [(3, "paused"), (4, "running"), (5, "paused"), (5, "running"),
                            (20, "finished")]  # fmt: skip


def _capturing(sc, at, *, tick_wall_s):  # type: ignore[no-untyped-def]
    """A session whose published and replied messages are kept (the server is not started)."""
    prep, remote = with_remote_inputs(prepare(sc))
    server = LiveServer(prep.model.robot_names, prep.model.workspace.names)
    sent: list[dict] = []  # type: ignore[type-arg]
    server.publish = sent.append  # type: ignore[method-assign]
    server.reply = lambda cid, m: sent.append(m)  # type: ignore[method-assign]
    now = [0.0]
    session = LiveSession(server, changes_for(prep, remote), duration_s=sc.duration_s, speed=0,
                          clock=lambda: now[0])  # fmt: skip

    def hook(state: TickState):  # type: ignore[no-untyped-def]
        now[0] = state.step * tick_wall_s
        for msg in at.get(state.step, []):
            server.inbox.put((1, msg))
        return session(state)

    run_scenario(sc, prepared=prep, before_tick=hook)
    return session, sent


def test_frames_are_sent_at_most_25_times_per_wall_second() -> None:
    sc = live_scenario(duration_s=4)
    _, sent = _capturing(sc, {}, tick_wall_s=0.01)  # 100 ticks per wall-clock second
    steps = [m["step"] for m in sent if m["type"] == "frame"]
    assert steps[0] == 0 and steps[-1] == 40  # the first and the last are always sent
    assert all(b - a >= 4 for a, b in itertools.pairwise(steps[:-1]))
    assert len(steps) <= 12


def test_blocks_that_cannot_be_made_are_refused_with_a_reason() -> None:
    sc = live_scenario(duration_s=1)
    at = {2: [ClientMessage("block", region="R1"),  # rosie0 is in it
              ClientMessage("block", region="R8"),  # rosie0's target: no accepting run left
              ClientMessage("block", region="R14")]}  # fine  # fmt: skip
    session, sent = _capturing(sc, at, tick_wall_s=0.1)
    errors = [m["message"] for m in sent if m["type"] == "error"]
    assert len(errors) == 2, errors
    assert "robot rosie0 is in or next to R1" in errors[0]
    assert "R8" in errors[1] and "rosie0" in errors[1]
    assert [r["region"] for r in session.records] == ["R14"]
