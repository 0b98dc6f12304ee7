"""Sweeps and uncertainty propagation on Dask.

The entry function :func:`drillstring.sweep` is :func:`drillstring.sweeps.runner.sweep`;
the package's modules: :mod:`~drillstring.sweeps.grid` (which points),
:mod:`~drillstring.sweeps.store` (the Parquet store), :mod:`~drillstring.sweeps.runner`
(Dask execution), :mod:`~drillstring.sweeps.points` (what a point computes),
:mod:`~drillstring.sweeps.uncertainty` (model-coefficient sampling) and
:mod:`~drillstring.sweeps.report` (plots and tables). pandas, Dask, matplotlib
and the simulator load only when they are used, so ``import drillstring`` stays fast.
"""

from __future__ import annotations

import importlib

from drillstring.sweeps.runner import SweepResult, SweepSummary, sweep

_LAZY = {
    "propagate": "drillstring.sweeps.uncertainty",
    "UncertaintyResult": "drillstring.sweeps.uncertainty",
    "write_report": "drillstring.sweeps.report",
    "parse_grid": "drillstring.sweeps.grid",
    "load_spec": "drillstring.sweeps.grid",
    "sample_points": "drillstring.sweeps.grid",
    "PointResult": "drillstring.sweeps.points",
    "simulate_point": "drillstring.sweeps.points",
    "SweepStore": "drillstring.sweeps.store",
    "config_key": "drillstring.sweeps.store",
}

__all__ = ["sweep", "SweepResult", "SweepSummary", *_LAZY]


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'drillstring.sweeps' has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value
