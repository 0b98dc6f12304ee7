"""Decay traces → damping ratio and natural frequency (``drillrsm decay``).

* :func:`read` — Fluent report files, System Coupling chart CSV, Mechanical
  tabular exports, laser-sensor logs, generic delimited text → :class:`Trace` (SI);
* :func:`analyze` — :class:`DecayResult` (``zeta`` as a fraction, ``f_n`` in Hz, flags);
* :func:`batch` — many files → one table, incremental and resumable (:mod:`.batching`);
* :func:`synthetic` — traces with known truth; :func:`plot` — a diagnostic figure
  (:mod:`.plotting`).

Examples
--------
>>> from rsm import decay
>>> res = decay.analyze(decay.synthetic(zeta=0.03, f_n=4.5, dt=0.03))
>>> round(res.zeta, 4), round(res.f_n, 3), res.flags
(0.03, 4.5, ['coarse-sampling'])
"""

from __future__ import annotations

from rsm.decay.analyze import METHODS, analyze
from rsm.decay.modal import Mode
from rsm.decay.result import DecayResult
from rsm.decay.synthetic import synthetic
from rsm.decay.trace import Trace

__all__ = ["read", "analyze", "batch", "synthetic", "plot", "Trace", "DecayResult", "Mode",
           "METHODS"]


def __getattr__(name: str):
    # Readers, batch and plotting load on first use (matplotlib, pandas).
    if name == "read":
        from rsm.decay.readers import read

        return read
    if name == "batch":
        from rsm.decay.batching import batch

        return batch
    if name == "plot":
        from rsm.decay.plotting import plot

        return plot
    raise AttributeError(f"module 'rsm.decay' has no attribute {name!r}")
