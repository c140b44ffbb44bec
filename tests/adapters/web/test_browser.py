"""The live view in a real headless Chromium (Debian's ``chromium``, driven by Playwright).

What is checked is read from the rendered page -- SVG attributes of the drawn robots and
plans, the text of the panel -- and compared with what the simulator did.
"""

from __future__ import annotations

import os
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ltlfleet.adapters.web.changes import changes_for, replay_hook
from ltlfleet.adapters.web.live import LiveOptions, LiveRun, start_live
from ltlfleet.runtime.remote_input import with_remote_inputs
from ltlfleet.runtime.setup import prepare, run_scenario
from support.live import live_scenario

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip

if not Path(CHROMIUM).exists():  # .ci/run installs it; elsewhere: apt-get install chromium
    if os.environ.get("CI"):
        raise RuntimeError(f"{CHROMIUM} is missing: .ci/run should have installed it")
    pytest.skip(f"{CHROMIUM} not installed (apt-get install chromium)", allow_module_level=True)

sync_api = pytest.importorskip("playwright.sync_api")


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """One Chromium for the module, on a new empty profile directory."""
    with sync_api.sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("profile")), executable_path=CHROMIUM, args=ARGS,
            headless=True, viewport={"width": 1200, "height": 700},
        )  # fmt: skip
        yield ctx
        ctx.close()


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    pg = browser.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    yield pg
    pg.close()
    assert not errors, errors


class Served:
    """A live run in a thread, its result once done."""

    def __init__(self, duration_s: float, speed: float) -> None:
        self.scenario = live_scenario(duration_s=duration_s)
        self.live: LiveRun = start_live(prepare(self.scenario), LiveOptions(port=0, speed=speed),
                                        duration_s=duration_s)  # fmt: skip
        self.result: Any = None
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        self.result = run_scenario(self.scenario, prepared=self.live.prepared,
                                   before_tick=self.live.session)  # fmt: skip

    def open(self, page: Any) -> None:
        self.thread.start()
        page.goto(self.live.url)
        page.wait_for_selector("#robot-rosie1 .footprint")

    def finish(self, page: Any) -> Any:
        page.select_option("#speed", "0")  # as fast as possible
        page.click("#resume")
        self.thread.join(timeout=60)
        assert self.result is not None
        page.wait_for_function("document.getElementById('status').textContent === 'finished'")
        self.live.server.stop()
        return self.result


def _drawn(page: Any) -> tuple[float, dict[str, tuple[float, float]]]:
    t = float(page.get_attribute("#clock", "data-t"))
    xy = {}
    for name in ("rosie0", "rosie1"):
        c = page.locator(f"#robot-{name} .footprint")
        xy[name] = (float(c.get_attribute("cx")), float(c.get_attribute("cy")))
    return t, xy


def _pause(page: Any) -> None:
    page.click("#pause")
    page.wait_for_function("document.getElementById('status').textContent === 'paused'")
    page.wait_for_timeout(150)  # the forced frame of the paused tick has been drawn


def test_drawn_robots_are_where_the_simulator_has_them(page: Any) -> None:
    served = Served(20.0, 2.0)
    served.open(page)
    samples = []
    for _ in range(3):
        page.wait_for_timeout(700)
        _pause(page)
        samples.append(_drawn(page))
        page.click("#step")  # one tick, then paused again
        page.wait_for_function(f"Number(document.getElementById('clock').dataset.t) > "
                               f"{samples[-1][0] + 1e-9}")  # fmt: skip
        samples.append(_drawn(page))
        page.click("#resume")
    result = served.finish(page)
    dt = served.scenario.dt_s
    assert samples[1][0] == pytest.approx(samples[0][0] + dt)  # step: exactly one tick
    for t, xy in samples:
        k = round(t / dt)
        for i, name in enumerate(("rosie0", "rosie1")):
            assert xy[name] == pytest.approx(tuple(result.trace.robots[k, i, 0:2]), abs=1e-9)
    assert len({t for t, _ in samples}) == 6


def test_keys_take_a_robot_over_and_move_it_as_the_mic_allows(page: Any) -> None:
    served = Served(20.0, 1.0)
    served.open(page)
    page.click("#card-rosie0 .take")
    page.wait_for_function("document.querySelector('#card-rosie0 .mode').textContent"
                           ".includes('(you)')")  # fmt: skip
    page.keyboard.down("ArrowUp")
    page.keyboard.down("ArrowLeft")
    page.wait_for_selector('#robot-rosie0[data-mode="human"]', timeout=5000)
    page.wait_for_timeout(1500)
    page.keyboard.up("ArrowLeft")
    page.keyboard.up("ArrowUp")
    page.wait_for_selector('#robot-rosie0[data-mode="autonomous"], '
                           '#robot-rosie0[data-mode="held"]', timeout=5000)  # fmt: skip
    page.click("#card-rosie0 .give")
    result = served.finish(page)
    recs = served.live.session.records
    drives = [r for r in recs if r["type"] == "drive" and r["v_mps"] is not None]
    bounds = served.live.prepared.contexts[0].bounds
    assert any(r["w_radps"] == bounds.w_max_radps and r["v_mps"] == bounds.v_max_mps
               for r in drives)  # fmt: skip
    driven = result.trace.human_driven[:, 0]
    assert driven.sum() >= 5 and not result.trace.human_driven[:, 1].any()
    assert result.collisions == 0  # the guard kept the pushed robot clear
    # What the MIC did with those keys is exactly what it does with the same input
    # from a script: replaying the recorded inputs gives the same run.
    prep, remote = with_remote_inputs(prepare(served.scenario))
    again = run_scenario(served.scenario, prepared=prep,
                         before_tick=replay_hook(changes_for(prep, remote), recs))  # fmt: skip
    np.testing.assert_array_equal(result.trace.robots, again.trace.robots)


def _path(page: Any, robot: str) -> list[str]:
    return str(page.get_attribute(f"#plan-{robot} polyline", "data-path")).split()


def test_a_typed_task_changes_the_plan_and_a_bad_one_shows_its_column(page: Any) -> None:
    served = Served(30.0, 1.0)
    served.open(page)
    _pause(page)
    old = _path(page, "rosie1")
    box = page.locator("#card-rosie1 .task")
    box.fill("[]<> R1 && []<> R6")
    box.press("Enter")
    page.wait_for_function("document.querySelector('#plan-rosie1 polyline').dataset.path"
                           ".split(' ').includes('R1')")  # fmt: skip
    path = _path(page, "rosie1")
    assert {"R1", "R6"} <= set(path) and path != old
    box.fill("[]<> (R1 &&")
    box.press("Enter")
    page.wait_for_selector("#card-rosie1 .error:has-text('column')")
    assert _path(page, "rosie1") == path  # the robot keeps its task
    result = served.finish(page)
    ws = served.live.prepared.model.workspace
    final = result.final_plans[1]
    assert {ws.index_of("R1"), ws.index_of("R6")} <= set(final.prefix + final.suffix)


def test_a_click_blocks_a_cell_and_the_plans_avoid_it(page: Any, tmp_path: Path) -> None:
    served = Served(40.0, 1.0)
    served.open(page)
    _pause(page)
    before = _path(page, "rosie0")
    keep = {"R1", "R8", "R20", "R17", "R27", "R30"}  # starts and targets
    cell = next(c for c in before[1:] if c not in keep)
    page.click(f"#region-{cell}")
    page.wait_for_selector(f"#region-{cell}.runtime-blocked")
    for robot in ("rosie0", "rosie1"):
        assert cell not in _path(page, robot)
    page.screenshot(path=str(tmp_path / "live_view.png"))
    if os.environ.get("LTLFLEET_LIVE_SCREENSHOT"):  # docs/figures/live_view.png
        shutil.copy(tmp_path / "live_view.png", os.environ["LTLFLEET_LIVE_SCREENSHOT"])
    result = served.finish(page)
    ws = result.model.workspace
    k = ws.index_of(cell)
    assert k in ws.blocked  # the simulator's collision checks see it too
    step = next(r["step"] for r in served.live.session.records if r["type"] == "block")
    cells = {ws.region_index_at(__import__("ltlfleet.geometry", fromlist=["Point"]).Point(x, y))
             for x, y in result.trace.robots[step + 1 :, :, 0:2].reshape(-1, 2)}  # fmt: skip
    assert k not in cells and result.collisions == 0
    for plan in result.final_plans:
        assert k not in plan.prefix + plan.suffix


def test_the_page_shows_when_the_guard_overrides_the_driver(page: Any) -> None:
    served = Served(20.0, 1.0)
    served.open(page)
    page.click("#card-rosie0 .take")
    page.wait_for_function("document.querySelector('#card-rosie0 .mode').textContent"
                           ".includes('(you)')")  # fmt: skip
    page.keyboard.down("ArrowDown")  # rosie0 faces east from R1: backwards into the wall
    page.wait_for_selector('#robot-rosie0[data-mode="vetoed"]', timeout=8000)
    assert "vetoed" in str(page.text_content("#card-rosie0 .mode"))
    page.keyboard.up("ArrowDown")
    page.click("#card-rosie0 .give")
    result = served.finish(page)
    assert any(e.kind == "veto" and e.robot == "rosie0" for e in result.events)
    assert result.collisions == 0
