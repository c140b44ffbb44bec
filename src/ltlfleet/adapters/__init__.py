"""Edges to the outside world (layer 6): the live web view (:mod:`ltlfleet.adapters.web`)
and ROS 2 nodes (:mod:`ltlfleet.adapters.ros2`)."""
