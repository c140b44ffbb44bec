"""A distributed run inside one test process: the simulator and every agent in threads."""

from __future__ import annotations

import threading

from ltlfleet.runtime.agent_process import run_agent
from ltlfleet.runtime.distributed import faulty
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.sim_server import SimServer
from ltlfleet.transport.bus import InProcessBus
from ltlfleet.transport.wire import Topics
from ltlfleet.world.config import RuntimeParams
from ltlfleet.world.scenario import Scenario


def threaded_run(
    sc: Scenario, params: RuntimeParams, duration_s: float
) -> tuple[RunResult, SimServer]:
    """Simulator and agents in threads on one in-process bus, each agent behind its faults
    (none unless ``params`` asks for them); no agent thread is left running."""
    shared = InProcessBus()
    server = SimServer(sc, shared, duration_s=duration_s, params=params)
    threads = []
    for i, r in enumerate(sc.robots):
        bus, injected = faulty(shared, params, role=1 + i, seed=sc.seed, topics=Topics())
        threads.append(threading.Thread(
            target=run_agent, args=(sc, r.name, bus),
            kwargs={"injected_drops": injected}, daemon=True,
        ))  # fmt: skip
    for t in threads:
        t.start()
    server.wait_for_agents(30.0)
    result = server.run()
    server.close()
    for t in threads:
        t.join(timeout=10)
    assert not any(t.is_alive() for t in threads)
    return result, server
