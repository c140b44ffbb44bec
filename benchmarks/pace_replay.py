"""Where a robot's time goes before its first suffix cycle: replay one kept eval
scenario and decompose, per robot, the ticks up to its first cycle (or the run's end).

Categories (from the command the agent applied, after the shield):

* ``full``    |v| >= 0.95 v_max
* ``slow``    moving below that; split by who set the speed: ``slow:shield`` (the shield
  changed the strategy's command), ``slow:mpc`` (the comm-free MPC drove),
  ``slow:nominal`` (the nominal/tracking controller or another strategy's own command)
* ``turn``    |v| < 0.02 m/s and |w| >= 0.05 rad/s (turning on the spot)
* ``stop``    standing; ``stop:shield`` (the shield stopped a moving command) or
  ``stop:strategy``

Each category also says how many of its ticks the MPC drove (comm-free) and the
mean distance to the nearest sensed body. Usage::

    nice -n 15 python benchmarks/pace_replay.py /work/scratch/s9/scenarios/grid-0001-comm-free.yaml
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime import agent as agent_mod
from ltlfleet.runtime.setup import run_scenario

FULL = 0.95
STILL_MPS = 0.02
TURN_RADPS = 0.05


_ORIG = agent_mod.Agent._shielded


def _instrument(log: dict[str, list[dict[str, Any]]]) -> None:
    """Wrap Agent._shielded to log the strategy's and the applied command per tick."""
    orig = _ORIG

    def shielded(self: Any, pose: Any, det: Any, command: Any, events: Any,
                 **kw: Any) -> Any:
        out = orig(self, pose, det, command, events, **kw)
        mem = self.memory
        near = [math.dist((pose.x_m, pose.y_m), (d.disc.x_m, d.disc.y_m))
                for d in det.robots + det.people]
        log[self.ctx.name].append({
            "v": out.v_mps, "w": out.w_radps, "pv": command.v_mps, "pw": command.w_radps,
            "mpc": bool(getattr(mem, "active", False)),
            "near": min(near) if near else math.inf,
            "action": self.shield_action if out != command else "pass",
        })
        return out

    agent_mod.Agent._shielded = shielded  # type: ignore[method-assign]


def _category(row: dict[str, Any], v_max: float) -> str:
    v, w = abs(row["v"]), abs(row["w"])
    changed = row["action"] != "pass"
    if v >= FULL * v_max:
        return "full"
    if v >= STILL_MPS:
        if changed and abs(row["pv"]) > v + 1e-6:
            return "slow:shield"
        return "slow:mpc" if row["mpc"] else "slow:nominal"
    if w >= TURN_RADPS:
        return "turn"
    if changed and abs(row["pv"]) >= STILL_MPS:
        return "stop:shield"
    return "stop:strategy"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", type=Path, nargs="+")
    ap.add_argument("--duration", type=float, default=180.0)
    ap.add_argument("--robot", default=None, help="only this robot")
    args = ap.parse_args(argv)
    missing = [p for p in args.scenario if not p.is_file()]
    if missing:
        print(f"pace_replay: no such scenario file: {missing[0]}", file=sys.stderr)
        return 2
    total: Counter[str] = Counter()
    for path in args.scenario:
        print(f"== {path.name}")
        total += _one(path, args.duration, args.robot)
    if len(args.scenario) > 1:
        print("== all robots, up to their first cycle (or the end)")
        for c in sorted(total):
            print(f"  {c:<14} {total[c]:7.1f} s")
    return 0


def _one(path: Path, duration_s: float, robot: str | None) -> Counter[str]:
    sc = load_scenario(str(path))
    log: dict[str, list[dict[str, Any]]] = defaultdict(list)
    _instrument(log)
    res = run_scenario(sc, duration_s=duration_s, scenario_dir=path.parent)
    total: Counter[str] = Counter()
    dt = res.model.dt_s
    for i, st in enumerate(res.stats):
        if robot and st.name != robot:
            continue
        v_max = res.model.robots[i].bounds.v_max_mps
        end = st.first_cycle_s if st.first_cycle_s is not None else duration_s
        rows = log[st.name][: round(end / dt)]
        cats: Counter[str] = Counter()
        mpc: Counter[str] = Counter()
        near: dict[str, list[float]] = defaultdict(list)
        dist = 0.0
        for r in rows:
            c = _category(r, v_max)
            cats[c] += 1
            mpc[c] += r["mpc"]
            dist += abs(r["v"]) * dt
            if math.isfinite(r["near"]):
                near[c].append(r["near"])
        fc = "none" if st.first_cycle_s is None else f"{st.first_cycle_s:.1f}"
        changed = sum(r["action"] != "pass" for r in rows) * dt
        back = sum(-r["v"] for r in rows if r["v"] < 0.0) * dt
        total["metres reversed"] += back
        alone = sum(r["mpc"] and not math.isfinite(r["near"]) for r in rows) * dt
        print(f"{st.name}: first cycle {fc} s, {dist:.1f} m driven, "
              f"{sum(r['mpc'] for r in rows) * dt:.1f} s MPC ({alone:.1f} s of it with "
              f"nothing sensed), shield changed the command {changed:.1f} s, "
              f"{back:.1f} m reversed")
        total["shield changed"] += changed
        total["mpc, nothing sensed"] += alone
        total["metres driven"] += dist
        for c in sorted(cats):
            nd = near[c]
            mean = f"{sum(nd) / len(nd):.2f}" if nd else "-"
            print(f"  {c:<14} {cats[c] * dt:6.1f} s  (mpc {mpc[c] * dt:5.1f} s, "
                  f"nearest body {mean} m over {len(nd) * dt:.1f} s)")
            total[c] += cats[c] * dt
        total["first cycle (or end)"] += end
    return total


if __name__ == "__main__":
    raise SystemExit(main())
