"""Where comm-free robots drive backwards: replay kept eval scenario files and sum, over
every robot and tick (the whole run), the metres driven in reverse by the robot's role
in its latest meeting with another robot (``comm_free_meeting.Meeting``, sensed in the
last 3 s): ``keeper`` or ``giver`` by the meeting's verdict at that tick, each split by
who drove (the MPC or the nominal controller); ``retreat`` while backing into a refuge;
``no-meeting`` otherwise. Usage::

    nice -n 15 python benchmarks/reverse_roles.py s17cf/scenarios/corridor-0020-comm-free.yaml
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import ltlfleet.runtime.strategies.comm_free as comm_free
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import run_scenario

RECENT_S = 3.0  # a meeting whose robot was sensed this recently is under way
REVERSE_MPS = 0.02  # slower than this is not driving backwards


def _role(decision: Any, now_s: float) -> str:
    memory = decision.memory
    standoff = memory.standoff
    if standoff.retreating:
        return "retreat"
    driver = "mpc" if memory.active else "nominal"
    meetings = [m for m in standoff.meetings if now_s - m.seen_s <= RECENT_S]
    if not meetings:
        return f"no-meeting:{driver}"
    latest = max(meetings, key=lambda m: m.seen_s)
    return ("giver" if latest.gives(now_s) else "keeper") + f":{driver}"


def reversed_by_role(paths: list[Path]) -> Counter[str]:
    """Metres driven backwards by role, over every robot of every scenario file."""
    metres: Counter[str] = Counter()
    original = comm_free.CommFreeStrategy.decide

    def decide(self: Any, ctx: Any, obs: Any, memory: Any) -> Any:
        decision = original(self, ctx, obs, memory)
        if decision.command.v_mps < -REVERSE_MPS:
            metres[_role(decision, obs.time_s)] += -decision.command.v_mps * ctx.dt_s
        return decision

    comm_free.CommFreeStrategy.decide = decide  # type: ignore[method-assign]
    try:
        for path in paths:
            scenario = load_scenario(str(path))
            run_scenario(scenario, scenario_dir=path.parent)
    finally:
        comm_free.CommFreeStrategy.decide = original  # type: ignore[method-assign]
    return metres


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="+", type=Path, help="kept *-comm-free.yaml files")
    args = ap.parse_args(argv)
    missing = [p for p in args.scenarios if not p.is_file()]
    if missing:
        print(f"reverse_roles: no such file: {missing[0]} (give kept eval scenario files)",
              file=sys.stderr)
        return 2
    for role, m in sorted(reversed_by_role(args.scenarios).items()):
        print(f"{role:<20} {m:7.1f} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
