"""One reach for "in a person's way": a robot the give-way tree sees standing clear of a
walker is not in that walker's way when it looks again (seeded random walkers).

The tree's leaf keeps footprint + ``stop_distance_m`` between a person's predicted path
and the robot; the meeting rule once added R_safe (0.3 m) to that, so a robot that had
stepped clear still "met" the walker, waited for every walker within 0.8 m of its route
and stepped aside again (crowd-0002 of the seed-9 batch: 32 s of 180 s standing).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from ltlfleet.control.tree.checks import clear_of_paths
from ltlfleet.dynamics import UnicycleParams
from ltlfleet.geometry import Point, Pose
from ltlfleet.runtime.strategies.local_comm_exchange import PERSON_HORIZON_S
from ltlfleet.runtime.strategies.local_comm_motion import people_coming, tree_context
from ltlfleet.sim.sensing import SensedDisc
from ltlfleet.world.config import LocalCommParams
from ltlfleet.world.grid import grid_workspace

WS = grid_workspace(6, 6, 1.0)
CTX = SimpleNamespace(
    workspace=WS, name="r", sensing_radius_m=0.8, footprint_radius_m=0.15,
    local_comm=LocalCommParams(), bounds=UnicycleParams(0.35, 0.35), task=None,
)


def test_clear_for_the_tree_is_clear_for_the_meeting_rule() -> None:
    clear = coming = 0
    for seed in range(300):
        rng = np.random.default_rng([11, seed])
        x, y = rng.uniform(1.5, 4.5), rng.uniform(1.5, 4.5)
        ang, dist = rng.uniform(-math.pi, math.pi), rng.uniform(0.45, 1.0)
        head, speed = rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 0.6)
        person = SensedDisc("person", "p", Point(x + dist * math.cos(ang),
                            y + dist * math.sin(ang)), speed * math.cos(head),
                            speed * math.sin(head), 0.25)
        obs = SimpleNamespace(pose=Pose(x, y, 0.0), time_s=0.0, people=(person,), robots=())
        reach = tree_context(CTX, obs, frozenset(), []).give_way_reach_m  # type: ignore[arg-type]
        if clear_of_paths(Point(x, y), 0.0, [person.disc], reach, PERSON_HORIZON_S):
            clear += 1
            assert people_coming(CTX, obs) == [], f"seed {seed}"  # type: ignore[arg-type]
        else:
            coming += 1
    assert clear >= 100 and coming >= 50  # both sides exercised
