"""change_task: a running robot's new task, replanned from its region, or rejected whole."""

from __future__ import annotations

import pytest

from ltlfleet.errors import InfeasibleTaskError, LtlSyntaxError
from ltlfleet.geometry import Pose
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.agent import Agent
from ltlfleet.runtime.agent_process import prepare_agent
from ltlfleet.runtime.bus import InProcessBus
from ltlfleet.runtime.retask import change_task
from ltlfleet.sim.sensing import Detections

EXP1 = "examples/paper/exp1_local_comm.yaml"


def _agent() -> Agent:
    sc = load_scenario(EXP1)
    p = prepare_agent(sc, "rosie0")
    return Agent(p.ctx, p.strategy, InProcessBus(), p.plan, p.start)


def test_new_task_replans_from_the_current_region() -> None:
    a = _agent()
    a.step(0.0, Pose(5.5, 3.5, 3.14159), Detections((), ()))
    old_plan, replans = a.plan, a.replans
    plan = change_task(a, "[]<> R1 && []<> R6")
    names = a.ctx.workspace.names
    assert plan.start == a.region and names[a.region] == "R24"
    assert {names[r] for r in plan.suffix} >= {"R1", "R6"} and plan != old_plan
    assert a.plan is plan and a.replans == replans + 1
    assert a.buchi == a.ctx.task.initial_buchi(a.region)
    out = a.step(0.1, Pose(5.5, 3.5, 3.14159), Detections((), ()))  # the agent steps on
    assert out.command.v_mps >= 0.0


@pytest.mark.parametrize(("ltl", "error"), [("[]<> (R1 &&", LtlSyntaxError),
                                            ("[]<> R1 && [] !R1", InfeasibleTaskError)])
def test_bad_task_leaves_the_agent_unchanged(ltl: str, error: type[Exception]) -> None:
    a = _agent()
    before = (a.ctx, a.plan, a.buchi, a.progress, a.replans, a.memory)
    with pytest.raises(error):
        change_task(a, ltl)
    assert (a.ctx, a.plan, a.buchi, a.progress, a.replans, a.memory) == before
