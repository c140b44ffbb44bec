"""The distributed runtime: the clock protocol in threads, and real processes on loopback.

The process tests start one agent process per robot (``ltlfleet agent``) against the
simulator over Zenoh on 127.0.0.1 with a free port; ``run_distributed`` and
``ProcessGroup`` kill every child they started, whatever happens.
"""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from ltlfleet.cli._distributed import parse_restart
from ltlfleet.cli.main import main
from ltlfleet.dynamics import Command
from ltlfleet.errors import FormatError, ScenarioError
from ltlfleet.geometry import Pose
from ltlfleet.io.report import build_report
from ltlfleet.io.scenario import load_scenario, parse_scenario_text
from ltlfleet.runtime.agent_process import AgentSummary, run_agent
from ltlfleet.runtime.distributed import AgentRestart, run_distributed
from ltlfleet.runtime.procs import ProcessGroup, ltlfleet_argv
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.runtime.sim_server import SimServer
from ltlfleet.transport import codec
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.transport.wire import (
    BroadcastHeader,
    Topics,
    WorldView,
    unwrap_broadcast,
    wrap_broadcast,
)
from ltlfleet.transport.zenoh_bus import free_tcp_port
from ltlfleet.world.config import RuntimeParams
from support.threaded import threaded_run

pytest.importorskip("zenoh")

ROOT = Path(__file__).resolve().parents[2]
EXP1 = ROOT / "examples" / "paper" / "exp1_local_comm.yaml"

TWO_PATROLS = """
name: two-patrols
workspace:
  grid: {rows: 3, cols: 4, cell_m: 1.0}
robots:
  - name: a
    start: {x_m: 0.5, y_m: 0.5}
    task: "[]<> R1 && []<> R3"
  - name: b
    start: {x_m: 3.5, y_m: 2.5}
    task: "[]<> R10 && []<> R12"
duration_s: 60
dt_s: 0.1
seed: 3
"""


def _params(**kw: object) -> RuntimeParams:
    return RuntimeParams.model_validate(kw)


def _same_report(a: dict[str, object], b: dict[str, object]) -> None:
    b = dict(b)
    b.pop("transport", None)
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def test_threads_on_inprocess_bus_match_the_runner() -> None:
    """Clock protocol without processes: agents in threads, one shared in-process bus."""
    sc = parse_scenario_text(TWO_PATROLS)
    params = _params(tick_timeout_s=5.0)
    result, server = threaded_run(sc, params, sc.duration_s)
    reference = run_scenario(sc)
    _same_report(build_report(reference, sc), build_report(result, sc))
    assert all(s.suffix_cycles >= 1 for s in result.stats)
    tr = server.stats.to_json()
    assert tr["late"] == 0 and tr["dropped"] == 0
    assert all(r["commands_on_time"] == tr["ticks"] for r in tr["robots"].values())


def test_lost_agent_halts_its_robot() -> None:
    """An agent whose liveliness token goes: its robot holds still; the other goes on."""
    sc = parse_scenario_text(TWO_PATROLS)
    bus = InProcessBus()
    params = _params(tick_timeout_s=0.02)
    server = SimServer(sc, bus, duration_s=3.0, params=params)
    token = bus.declare_token("fleet/alive/agent/a")  # an agent of 'a' that never answers
    thread = threading.Thread(target=run_agent, args=(sc, "b", bus), daemon=True)
    thread.start()
    server.wait_for_agents(30.0)

    def lose_a(t: float) -> None:
        if abs(t - 1.0) < 1e-9:
            token.undeclare()
            bus.publish("fleet/agent/a/cmd", b"not a message")  # skipped and counted

    server.on_tick = lose_a
    result = server.run()
    server.close()
    thread.join(timeout=10)
    vw = np.abs(result.trace.robots[:, :, 3:5]).sum(axis=2)
    assert np.all(vw[:, 0] == 0.0)  # 'a' never got a command from its silent agent
    assert np.any(vw[:, 1] > 0.0)
    kinds = [(e.robot, e.kind) for e in result.events]
    assert ("a", "agent_lost") in kinds
    stats = server.stats.robots["a"]
    assert stats.losses == 1 and stats.halted_ticks == 20 and stats.missing == 10
    assert server.stats.malformed == 1


def test_slow_broadcasts_are_still_heard_at_the_next_tick() -> None:
    """Every broadcast arrives after the next view (the load case): still the same run.

    Delayed 15 ms, a neighbour's broadcast of tick k reaches the agent after its view
    of tick k + 1 (the lockstep clock sends that view at once). The view says what was
    sent, and the agent waits for it: the report is the in-process one and nothing is late.
    """
    sc = load_scenario(EXP1)
    params = _params(delay_s=0.015, delay_fraction=1.0, fault_channels=["broadcast"],
                     tick_timeout_s=5.0)  # fmt: skip
    result, server = threaded_run(sc, params, 20.0)
    reference = run_scenario(sc, duration_s=20.0)
    assert any(e.kind == "conflict" for e in reference.events)  # broadcasts mattered
    _same_report(build_report(reference, sc), build_report(result, sc))
    tr = server.stats.to_json()
    assert tr["late"] == 0 and tr["dropped"] == 0 and tr["broadcasts_late"] == 0


def test_lost_broadcasts_are_counted_late() -> None:
    """Broadcasts that never come: the agent waits a bounded time, goes on, counts them."""
    sc = load_scenario(EXP1)
    params = _params(drop_fraction=0.5, fault_channels=["broadcast"], tick_timeout_s=0.2)
    result, server = threaded_run(sc, params, 8.0)
    tr = server.stats.to_json()
    assert tr["broadcasts_late"] > 0
    assert tr["broadcasts_late"] == sum(r["broadcasts_late"] for r in tr["robots"].values())
    assert tr["late"] == 0 and tr["dropped"] == 0  # the waits stayed inside the deadline
    assert result.collisions == 0


def test_broadcast_frame_round_trip() -> None:
    payload = b'{"a":"x\\ny"}\n\x00tail'
    header = BroadcastHeader("rosie0", 7)
    assert unwrap_broadcast(wrap_broadcast(header, payload)) == (header, payload)
    with pytest.raises(FormatError):
        unwrap_broadcast(b"no header")
    with pytest.raises(FormatError):
        unwrap_broadcast(b'{"type":"nope"}\npayload')


@pytest.mark.slow
def test_exp1_distributed_like_in_process(tmp_path: Path) -> None:
    sc = load_scenario(EXP1)
    params = _params(tick_timeout_s=10.0)  # no late command, even on a loaded machine
    run = run_distributed(sc, EXP1, strategy="local-comm", params=params, log_dir=tmp_path)
    report = build_report(run.result, sc)
    assert report["totals"]["collisions"] == 0
    assert all(r["suffix_cycles"] >= 1 and r["satisfied"] for r in report["robots"])
    reference = run_scenario(sc, strategy="local-comm")
    _same_report(build_report(reference, sc), report)
    tr = run.transport.to_json()
    assert tr["late"] == 0 and tr["dropped"] == 0 and tr["broadcasts_late"] == 0
    assert run.agent_exit_codes == {"rosie0": 0, "rosie1": 0}


@pytest.mark.slow
def test_exp1_with_30_percent_drops_has_no_collision(tmp_path: Path) -> None:
    sc = load_scenario(EXP1)
    params = _params(drop_fraction=0.3, tick_timeout_s=0.04)
    run = run_distributed(sc, EXP1, duration_s=20.0, strategy="local-comm", params=params,
                          log_dir=tmp_path)  # fmt: skip
    assert run.result.collisions == 0
    tr = run.transport.to_json()
    assert tr["injected_drops_sim"] > 0
    assert sum(r["injected_drops_agent"] for r in tr["robots"].values()) > 0
    assert tr["dropped"] > 0.2 * 2 * tr["ticks"]  # ~1 - 0.7 * 0.7 of the replies are lost
    moved = np.abs(run.result.trace.robots[:, :, 3]).max(axis=0)
    assert np.all(moved > 0)


@pytest.mark.slow
def test_killed_agent_halts_then_resumes(tmp_path: Path) -> None:
    sc = load_scenario(EXP1)
    restart = AgentRestart("rosie0", kill_at_s=8.0, restart_at_s=13.0)
    run = run_distributed(sc, EXP1, duration_s=90.0, strategy="local-comm",
                          params=_params(tick_timeout_s=2.0), log_dir=tmp_path,
                          restarts=(restart,))  # fmt: skip
    res = run.result
    assert res.collisions == 0
    ev = {(e.robot, e.kind): e for e in res.events}
    # liveliness is read once per tick and Zenoh withdraws a dead process's token a
    # little after the kill: the loss is seen at or after the kill, within a second
    lost, rejoined = ev[("rosie0", "agent_lost")].time_s, ev[("rosie0", "agent_rejoined")].time_s
    assert 8.0 - 1e-9 <= lost <= 9.0 + 1e-9
    assert 13.0 - 1e-9 <= rejoined <= 14.0 + 1e-9  # the clock waits for the new token
    resumed = [e for e in res.events if e.robot == "rosie0" and "resumed" in e.detail]
    assert len(resumed) == 1
    t = res.trace.times_s
    tr = res.trace.robots
    down = (t > 8.0 + 1e-9) & (t < 13.0 - 1e-9)
    assert np.all(tr[down, 0, 3] == 0.0) and np.all(tr[down, 0, 4] == 0.0)
    assert np.ptp(tr[down, 0, 0]) == 0.0 and np.ptp(tr[down, 0, 1]) == 0.0  # halted
    after = t > 13.0
    assert np.abs(tr[after, 0, 3]).max() > 0.1  # moving again
    # the restarted agent carried on with the task: it enters regions it had not yet reached
    stats = res.stats[0]
    assert stats.suffix_cycles >= 1
    rt = run.transport.robots["rosie0"]
    assert rt.losses == 1 and rt.rejoins == 1
    assert rt.halted_ticks == round((rejoined - lost) / sc.dt_s)
    log = (tmp_path / "rosie0.1.log").read_text()
    assert log.count(f"resumed at tick {round(rejoined / sc.dt_s)}") == 1


@pytest.mark.slow
def test_sim_and_agent_commands(tmp_path: Path) -> None:
    """``ltlfleet sim`` and ``ltlfleet agent`` by hand, as on several hosts."""
    scenario = tmp_path / "two.yaml"
    scenario.write_text(TWO_PATROLS)
    endpoint = f"tcp/127.0.0.1:{free_tcp_port()}"
    out = tmp_path / "out"
    with ProcessGroup(tmp_path / "logs") as group:
        sim = group.start("sim", ltlfleet_argv(
            "sim", str(scenario), "--listen", endpoint, "--duration", "10", "--out", str(out),
            "--quiet", "--wait-agents", "50",
        ))  # fmt: skip
        time.sleep(0.5)
        for name in ("a", "b"):
            group.start(name, ltlfleet_argv("agent", str(scenario), "--robot", name,
                                            "--connect", endpoint))  # fmt: skip
        assert group.wait_all(timeout_s=55.0), [c.log_tail() for c in group.children]
        assert group.exited() == {"sim": 0, "a": 0, "b": 0}, sim.log_tail()
    report = json.loads((out / "report.json").read_text())
    assert report["transport"]["ticks"] == 100
    assert report["totals"]["collisions"] == 0
    assert (out / "trajectories.png").exists()


def test_delayed_commands_are_counted_late_not_applied() -> None:
    """Commands delayed past the tick deadline are late: counted, and the robot holds."""
    sc = parse_scenario_text(TWO_PATROLS)
    params = _params(delay_s=0.08, delay_fraction=0.3, fault_channels=["command"],
                     tick_timeout_s=0.03)  # fmt: skip
    result, server = threaded_run(sc, params, 4.0)
    tr = server.stats.to_json()
    assert tr["late"] > 0
    for name, r in tr["robots"].items():
        assert r["commands_on_time"] + r["ticks_without_command"] == tr["ticks"], name
        assert r["commands_late"] <= r["ticks_without_command"]
    # a tick without an on-time command is a tick the robot held still
    held = (result.trace.robots[:-1, :, 3] == 0) & (result.trace.robots[:-1, :, 4] == 0)
    for i, name in enumerate(server.stats.robots):
        assert held[:, i].sum() >= server.stats.robots[name].missing
    assert result.collisions == 0


def test_parse_restart() -> None:
    assert parse_restart("rosie0@10:15") == AgentRestart("rosie0", 10.0, 15.0)
    assert parse_restart("r@3") == AgentRestart("r", 3.0, None)
    with pytest.raises(ScenarioError, match="ROBOT@KILL_S"):
        parse_restart("rosie0")


@pytest.mark.slow
def test_run_distributed_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = tmp_path / "two.yaml"
    scenario.write_text(TWO_PATROLS)
    out = tmp_path / "out"
    status = main(["run", str(scenario), "--distributed", "--duration", "3", "--out", str(out),
                   "--quiet", "--drop-fraction", "0.1", "--tick-timeout", "0.05"])  # fmt: skip
    assert status == 0
    text = capsys.readouterr().out
    assert "messages: late" in text and "agent logs:" in text
    report = json.loads((out / "report.json").read_text())
    assert report["transport"]["ticks"] == 30
    assert report["transport"]["injected_drops_sim"] > 0
    assert sorted(p.name for p in (out / "logs").iterdir()) == ["a.log", "b.log"]


def test_agent_leaves_when_the_simulator_is_gone() -> None:
    sc = parse_scenario_text(TWO_PATROLS)
    bus = InProcessBus()
    topics = Topics()
    sim_token = bus.declare_token(topics.sim_alive)
    cmds = bus.subscribe(topics.command("a"))
    out: list[AgentSummary] = []
    thread = threading.Thread(target=lambda: out.append(run_agent(sc, "a", bus)), daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not bus.alive(topics.agent_alive("a")) and time.monotonic() < deadline:
        time.sleep(0.01)
    view = WorldView("a", 0, 0.0, Pose(0.5, 0.5), Command(), 0, frozenset({0}))
    bus.publish(topics.view("a"), codec.encode(view))
    while not cmds.drain() and time.monotonic() < deadline:
        time.sleep(0.01)
    sim_token.undeclare()
    thread.join(timeout=10)
    assert out and out[0].reason == "simulator gone" and out[0].ticks == 1
    assert not bus.alive(topics.agent_alive("a"))  # the agent withdrew its token
