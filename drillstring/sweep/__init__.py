"""Sweeps and uncertainty propagation on Dask.

``drillstring.sweep`` is the function :func:`drillstring.sweep.runner.sweep`;
the package's modules: :mod:`~drillstring.sweep.grid` (which points),
:mod:`~drillstring.sweep.store` (the Parquet store), :mod:`~drillstring.sweep.runner`
(Dask execution), :mod:`~drillstring.sweep.points` (what a point computes),
:mod:`~drillstring.sweep.uncertainty` (model-coefficient sampling) and
:mod:`~drillstring.sweep.report` (plots and tables). pandas, Dask, matplotlib
and the simulator load only when they are used, so ``import drillstring`` stays fast.
"""

from __future__ import annotations

import importlib

from drillstring.sweep.runner import SweepResult, SweepSummary, sweep

_LAZY = {
    "propagate": "drillstring.sweep.uncertainty",
    "UncertaintyResult": "drillstring.sweep.uncertainty",
    "write_report": "drillstring.sweep.report",
    "parse_grid": "drillstring.sweep.grid",
    "load_spec": "drillstring.sweep.grid",
    "sample_points": "drillstring.sweep.grid",
    "PointResult": "drillstring.sweep.points",
    "simulate_point": "drillstring.sweep.points",
    "SweepStore": "drillstring.sweep.store",
    "config_key": "drillstring.sweep.store",
}

__all__ = ["sweep", "SweepResult", "SweepSummary", *_LAZY]


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'drillstring.sweep' has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value
