"""The paper experiments, run in-process once each: what the generated doc blocks quote.

In-process runs are byte-for-byte deterministic (DESIGN.md, "Randomness"), so the text
made from them can be compared with the committed docs (tests/docs/test_generated.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ltlfleet.io.report import build_report
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.runner import RunResult
from ltlfleet.runtime.setup import run_scenario
from ltlfleet.world.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]

# name -> (scenario file, strategy override); each run once, at the file's own duration
EXPERIMENTS: dict[str, tuple[str, str | None]] = {
    "exp1": ("examples/paper/exp1_local_comm.yaml", None),
    "exp1_nominal": ("examples/paper/exp1_local_comm.yaml", "nominal"),
    "exp2": ("examples/paper/exp2_comm_free_human.yaml", None),
    "exp3": ("examples/paper/exp3_human_in_the_loop.yaml", None),
    "exp3_trap": ("examples/human_in_the_loop_trap.yaml", None),
}


@dataclass(frozen=True, slots=True)
class PaperRun:
    scenario: Scenario
    result: RunResult
    report: dict[str, Any]


@dataclass
class PaperRuns:
    """Runs the experiments lazily, each at most once."""

    done: dict[str, PaperRun] = field(default_factory=dict)

    def __call__(self, name: str) -> PaperRun:
        if name not in self.done:
            path, strategy = EXPERIMENTS[name]
            sc = load_scenario(ROOT / path)
            res = run_scenario(sc, strategy=strategy, scenario_dir=(ROOT / path).parent)
            self.done[name] = PaperRun(sc, res, build_report(res, sc))
        return self.done[name]
