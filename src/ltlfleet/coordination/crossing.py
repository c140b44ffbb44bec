"""Who goes first where two robots' ways cross: a rule both can apply from what they
sense, without messages (``comm-free``).

Each robot drives along a straight line for the next few seconds: its way to the next
region, at its speed. Where the two lines cross ahead of both, the robot that reaches the
crossing point later waits for the other to pass. Both judge from the same two lines and
speeds (each senses the other's velocity), so they agree; a tie goes to the name that
sorts first. A robot that stands still is not yielded to (it is not crossing anyone's
way), so once the later robot has stopped to wait, the first one sees it standing beside
its way and drives on past it.
"""

from __future__ import annotations

import math

from ltlfleet.geometry import Point

__all__ = ["MIN_CROSSING_SIN", "reaches_crossing_first"]

MIN_CROSSING_SIN = math.sin(math.radians(20.0))
"""Lines closer to parallel than 20 degrees do not cross: that is a meeting or a
following, for the passing and standoff rules."""


def reaches_crossing_first(
    here: Point, way: tuple[float, float], speed_mps: float,
    there: Point, velocity: tuple[float, float], *, me: str, other: str,
) -> bool:
    """Whether the other robot, at ``there`` moving at ``velocity`` (m/s), reaches the
    crossing of the two lines before this one, at ``here`` heading along ``way`` (any
    length) at ``speed_mps``.

    False where the lines do not cross ahead of both, are near parallel, or either robot
    stands still.
    """
    ux, uy = way
    wx, wy = velocity
    u_len, w_len = math.hypot(ux, uy), math.hypot(wx, wy)
    if u_len == 0.0 or w_len == 0.0 or speed_mps <= 0.0:
        return False
    ux, uy, wx, wy = ux / u_len, uy / u_len, wx / w_len, wy / w_len
    sin = ux * wy - uy * wx
    if abs(sin) < MIN_CROSSING_SIN:
        return False
    dx, dy = there.x_m - here.x_m, there.y_m - here.y_m
    mine_m = (dx * wy - dy * wx) / sin  # along my line to the crossing
    theirs_m = (dx * uy - dy * ux) / sin  # along theirs
    if mine_m <= 0.0 or theirs_m <= 0.0:
        return False
    mine_s, theirs_s = mine_m / speed_mps, theirs_m / w_len
    return theirs_s < mine_s or (theirs_s == mine_s and other < me)
