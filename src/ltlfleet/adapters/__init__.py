"""Edges to the outside world (layer 6): the live web view (:mod:`ltlfleet.adapters.web`)."""
