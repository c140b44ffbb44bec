"""Live view overhead: x real time of a scenario with and without ``--live`` and a viewer.

Three conditions, on the same prepared run (planning and solver set-up happen before the
clock starts; the figure is the closed loop only), each repeated ``--repeat`` times
(the best is kept, to filter out the shared machine's noise):

* ``plain``   -- ``run_scenario`` with no hook (``ltlfleet run``);
* ``live``    -- the live session as the runner's hook, server up, no viewer, speed max
  (``ltlfleet run --live --speed 0`` with no browser open);
* ``viewer``  -- the same with a real headless Chromium showing the page
  (``/usr/bin/chromium`` through Playwright), drawing every frame it receives.

    python benchmarks/live.py                          # exp3, 60 s simulated
    python benchmarks/live.py --duration 200 --json out.json

x real time = simulated seconds / wall-clock seconds of the loop (tick 1 to the end).
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from ltlfleet.adapters.web.live import LiveOptions, start_live
from ltlfleet.io.scenario import load_scenario
from ltlfleet.runtime.setup import prepare, run_scenario

EXP3 = Path(__file__).resolve().parent.parent / "examples/paper/exp3_human_in_the_loop.yaml"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip


class Stopwatch:
    """A tick hook timing the loop from tick 1 to the last tick (around an inner hook)."""

    def __init__(self, inner: Any = None) -> None:
        self.inner, self.t1, self.t_end = inner, 0.0, 0.0

    def __call__(self, state: Any) -> Any:
        out = self.inner(state) if self.inner is not None else None
        if state.step == 1:
            self.t1 = time.perf_counter()
        if state.last:
            self.t_end = time.perf_counter()
        return out

    def ticks_per_s(self, ticks: int) -> float:
        return ticks / (self.t_end - self.t1)


def _plain(sc: Any, duration: float) -> float:
    prep = prepare(sc)
    watch = Stopwatch()
    run_scenario(sc, duration_s=duration, prepared=prep, before_tick=watch)
    return watch.t_end - watch.t1


def _live(sc: Any, duration: float, *, viewer: bool) -> float:
    live = start_live(prepare(sc), LiveOptions(port=0, speed=0.0), duration_s=duration)
    live.session.paused = viewer  # with a viewer: held at tick 0 until the page is up
    watch = Stopwatch(live.session)

    def go() -> None:
        run_scenario(sc, duration_s=duration, prepared=live.prepared, before_tick=watch)

    try:
        if not viewer:
            go()
            return watch.t_end - watch.t1
        from playwright.sync_api import sync_playwright

        with sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                tempfile.mkdtemp(), executable_path="/usr/bin/chromium", args=ARGS,
                headless=True,
            )  # fmt: skip
            page = ctx.new_page()
            thread = threading.Thread(target=go, daemon=True)
            thread.start()
            page.goto(live.url)
            page.wait_for_selector("#robot-rosie0 .footprint")
            page.click("#resume")
            thread.join()
            frames = page.evaluate("document.getElementById('clock').dataset.t")
            ctx.close()
            assert float(frames) > 0
        return watch.t_end - watch.t1
    finally:
        live.server.stop()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", type=Path, default=EXP3)
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    sc = load_scenario(args.scenario)
    rows = []
    for name in ("plain", "live", "viewer"):
        walls = []
        for _ in range(args.repeat):
            if name == "plain":
                walls.append(_plain(sc, args.duration))
            else:
                walls.append(_live(sc, args.duration, viewer=name == "viewer"))
        best = min(walls)
        sim_s = args.duration - sc.dt_s  # tick 1 to the last tick
        rows.append({"condition": name, "wall_s": best, "x_real_time": sim_s / best,
                     "walls_s": walls})  # fmt: skip
    print(f"{args.scenario.name}, {args.duration:g} s simulated, best of {args.repeat}")
    print("| condition | wall s | x real time |")
    print("|---|---|---|")
    for r in rows:
        print(f"| {r['condition']} | {r['wall_s']:.2f} | {r['x_real_time']:.2f} |")
    base = rows[0]["wall_s"]
    for r in rows[1:]:
        print(f"{r['condition']}: overhead {100 * (r['wall_s'] / base - 1):+.1f} %")
    if args.json is not None:
        args.json.write_text(json.dumps({"scenario": str(args.scenario), "duration_s":
                                         args.duration, "machine": platform.platform(),
                                         "rows": rows}, indent=1))  # fmt: skip


if __name__ == "__main__":
    main()
