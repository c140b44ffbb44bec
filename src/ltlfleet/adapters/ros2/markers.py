"""``visualization_msgs/MarkerArray`` for RViz: regions, targets, traps and the plan.

Namespaces (``Marker.ns``): ``regions`` (every region's outline, grey; blocked ones
dark), ``targets`` (the regions of the plan's suffix cycle, green), ``traps`` (the
regions the robot must not enter with its current Büchi set, red) and ``plan`` (a line
through the centres of the plan's regions). All in the workspace frame.
"""

from __future__ import annotations

from typing import Any

from ltlfleet.geometry import Box, Point, Shape
from ltlfleet.planning import Plan
from ltlfleet.world import Workspace

__all__ = ["marker_array", "plan_points"]

_GREY = (0.6, 0.6, 0.6, 0.5)
_DARK = (0.2, 0.2, 0.2, 0.9)
_GREEN = (0.1, 0.8, 0.2, 0.35)
_RED = (0.9, 0.1, 0.1, 0.35)
_BLUE = (0.1, 0.3, 0.9, 1.0)


def plan_points(plan: Plan, centres: tuple[Point, ...]) -> tuple[Point, ...]:
    """The centres of the plan's regions: its prefix, then its suffix cycle once."""
    return tuple(centres[r] for r in plan.prefix + plan.suffix[1:])


def _outline(shape: Shape) -> tuple[Point, ...]:
    pts: tuple[Point, ...]
    if isinstance(shape, Box):
        pts = (
            Point(shape.xmin_m, shape.ymin_m), Point(shape.xmax_m, shape.ymin_m),
            Point(shape.xmax_m, shape.ymax_m), Point(shape.xmin_m, shape.ymax_m),
        )  # fmt: skip
    else:
        pts = shape.points
    return (*pts, pts[0])


def _marker(api: Any, frame: str, stamp: Any, ns: str, mid: int, kind: str) -> Any:
    m = api.Marker()
    m.header.frame_id, m.header.stamp = frame, stamp
    m.ns, m.id, m.type, m.action = ns, mid, getattr(api.Marker, kind), api.Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = 0.03
    return m


def _line(api: Any, m: Any, pts: tuple[Point, ...], rgba: tuple[float, ...]) -> Any:
    m.color.r, m.color.g, m.color.b, m.color.a = rgba
    for p in pts:
        q = api.Pose().position
        q.x, q.y = float(p.x_m), float(p.y_m)
        m.points.append(q)
    return m


def marker_array(
    api: Any, ws: Workspace, plan: Plan, traps: frozenset[int], frame: str, stamp: Any
) -> Any:
    """The markers of one robot: see the module docstring."""
    out = api.MarkerArray()
    targets = frozenset(plan.suffix)
    for i, region in enumerate(ws.regions):
        pts = _outline(region.shape)
        rgba = _DARK if i in ws.blocked else _GREY
        out.markers.append(_line(api, _marker(api, frame, stamp, "regions", i, "LINE_STRIP"),
                                 pts, rgba))  # fmt: skip
        for ns, chosen, colour in (("targets", targets, _GREEN), ("traps", traps, _RED)):
            m = _line(api, _marker(api, frame, stamp, ns, i, "LINE_STRIP"), pts, colour)
            m.scale.x = 0.08
            if i not in chosen:
                m.action = api.Marker.DELETE
            out.markers.append(m)
    centres = ws_centres(ws)
    line = _marker(api, frame, stamp, "plan", 0, "LINE_STRIP")
    out.markers.append(_line(api, line, plan_points(plan, centres), _BLUE))
    return out


def ws_centres(ws: Workspace) -> tuple[Point, ...]:
    return tuple(r.centre for r in ws.regions)
