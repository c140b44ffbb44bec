"""The discrete-time CBF safety filter of the ``cbf`` baseline (docs/baselines.md).

:mod:`~ltlfleet.control.cbf.barriers` builds the affine barrier rows (pure numpy);
:mod:`~ltlfleet.control.cbf.qp` solves the QP with OSQP (imported lazily, extra
``baselines``). This is not the safety shield (:mod:`ltlfleet.control.shield`, braking
and evasive rollouts); the two can be stacked (``cbf+shield`` in ``ltlfleet eval``).
"""

from ltlfleet.control.cbf.barriers import (
    Barriers,
    CbfMap,
    barriers,
    cbf_map,
    lookahead_point,
    n_rows,
)

__all__ = ["Barriers", "CbfMap", "barriers", "cbf_map", "lookahead_point", "n_rows"]
