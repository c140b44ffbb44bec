"""The live web view: a page that draws a run as it happens, with takeover from the browser.

:mod:`~ltlfleet.adapters.web.protocol` (the WebSocket messages, docs/live.md),
:mod:`~ltlfleet.adapters.web.server` (HTTP + WebSocket in a thread, extra ``live``),
:mod:`~ltlfleet.adapters.web.session` (the runner's tick hook: pacing, frames, controls),
:mod:`~ltlfleet.adapters.web.changes` (applying inputs; the ``human_inputs`` record),
:mod:`~ltlfleet.adapters.web.live` (wiring a prepared run to all of it). The page itself
is ``static/`` (HTML, CSS, plain JavaScript; nothing is fetched from elsewhere).
"""
