"""Points, poses, boxes, polygons and distances (layer 0, numpy only)."""

from ltlfleet.geometry.discs import MovingDisc
from ltlfleet.geometry.shapes import (
    Box,
    Point,
    Polygon,
    Pose,
    Shape,
    distance_point_shape,
    distance_segment_shape,
    point_segment_distance,
    segment_intersects_shape,
    wrap_angle,
)

__all__ = [
    "Box",
    "MovingDisc",
    "Point",
    "Polygon",
    "Pose",
    "Shape",
    "distance_point_shape",
    "distance_segment_shape",
    "point_segment_distance",
    "segment_intersects_shape",
    "wrap_angle",
]
