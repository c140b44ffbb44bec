"""Which give-way node to stop at: the one from which the robot is back on its way soonest.

A tree that gives way to people (:mod:`ltlfleet.control.tree.sampling`, line 8) used
to stop at the *first* accepted node that stands clear of their predicted paths. The
tree samples its disc uniformly, so that node lay in any direction: often behind the
robot or a metre to the side, two to four edges deep. After the walkers had passed the
robot drove back, turned towards its route again (0.35 rad/s) and often entered a side
cell off its plan on the way (a deviation and a replan). Replayed, five seed-17 crowd
scenarios with misses spent 16% of their robots' time on give-way branches (377 s of
2344 s, 18 robots) and 3% waiting for the walkers.

With a *goal* (the point the robot drives to next on its plan), the tree keeps
sampling a little after the first clear node and stops at the clear node of least
:func:`resume_cost_s`: the time to get there along the branch plus an estimate of the
time from there to the goal (distance at full speed and the turn towards it, driven
backwards when the goal lies behind, as the plan follower does). Clearance is judged
exactly as before; only the choice among clear nodes changes.
"""

from __future__ import annotations

import math

from ltlfleet.control.nominal import REVERSE_RAD
from ltlfleet.geometry import Point, Pose

__all__ = ["CANDIDATES", "EXTRA_SAMPLES", "resume_cost_s"]

CANDIDATES = 8  # clear nodes to compare ...
EXTRA_SAMPLES = 200  # ... or this many samples after the first, whichever comes first


def resume_cost_s(
    pose: Pose, time_s: float, goal: Point, *, v_max_mps: float, w_max_radps: float
) -> float:
    """Seconds until a robot at ``pose`` after ``time_s`` of branch reaches ``goal``,
    estimated: the branch time, the turn towards the goal, the straight drive.

    >>> round(resume_cost_s(Pose(0.0, 0.0, 0.0), 1.0, Point(0.7, 0.0),
    ...                     v_max_mps=0.35, w_max_radps=0.35), 6)
    3.0
    """
    dist = pose.point.distance_to(goal)
    if dist < 1e-9:
        return time_s
    bearing = math.atan2(goal.y_m - pose.y_m, goal.x_m - pose.x_m)
    off = abs(math.remainder(bearing - pose.theta_rad, 2.0 * math.pi))
    turn = math.pi - off if off > REVERSE_RAD else off  # the follower backs to it
    return time_s + turn / max(w_max_radps, 1e-9) + dist / max(v_max_mps, 1e-9)
