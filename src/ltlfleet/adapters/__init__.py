"""Edges to the outside world (layer 6): ROS 2 nodes (:mod:`ltlfleet.adapters.ros2`)."""
