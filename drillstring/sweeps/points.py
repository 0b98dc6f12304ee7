"""What one sweep point computes: the point-function contract and the simulator's.

A point function takes a configuration and returns its metrics, a mapping of
name → float (units in the names' documentation), or a :class:`PointResult`
that also carries a time series. It must be picklable (a module-level
function or a ``functools.partial`` of one) so Dask can ship it to workers.
Point functions that can return a time series accept a keyword ``series``.
"""

from __future__ import annotations

import functools
import os
import socket
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True)
class PointResult:
    """Metrics of one point and, optionally, its time series."""

    metrics: Mapping[str, float]
    series: pd.DataFrame | None = None


def simulate_point(config: Any, series: bool = False, after: float | None = None
                   ) -> PointResult:
    """Simulate ``config`` with :func:`drillstring.simulate`; metrics from
    ``result.metrics(after=after)`` (samples with t ≥ ``after`` s; None: the whole run).

    The simulated time is the configuration's own (sweep ``t_end`` as a parameter
    to change it).
    """
    from drillstring.run import simulate

    result = simulate(config)
    return PointResult(dict(result.metrics(after=after)), result.frame() if series else None)


def default_point() -> Callable:
    """The sweeps' default point: :func:`simulate_point` with the metrics after the start-up
    (:data:`drillstring.result.STARTUP_S`), as the case study computes them. The window is
    part of the point's identity, so a store of whole-run metrics is never mixed with these.

    >>> point_identity(default_point())
    'drillstring.sweeps.points:simulate_point(after=0.5)'
    """
    from drillstring.result import STARTUP_S

    return functools.partial(simulate_point, after=STARTUP_S)


def check_window(planned: list) -> None:
    """Refuse, before any run, a point whose simulated time ends inside the start-up that the
    default point's metrics leave out (every such point would fail the same way).

    ``planned`` holds ``(params, config)`` pairs of simulator configurations.
    """
    from drillstring.errors import SimulationError
    from drillstring.result import STARTUP_S

    for params, config in planned:
        t_end = getattr(config, "t_end", None)
        if t_end is not None and t_end <= STARTUP_S:
            raise SimulationError(
                f"point {dict(params)}: t_end = {t_end:g} s ends within the {STARTUP_S:g} s "
                "start-up that the sweep's metrics leave out; simulate longer (--t-end above "
                f"{STARTUP_S:g}) or pass a point function of your own")


def metrics_window(point: Callable) -> str | None:
    """The simulated interval a simulator point's metrics cover, in words (None for a
    custom point function).

    >>> metrics_window(default_point()), metrics_window(simulate_point)
    ('t ≥ 0.5 s (the start-up left out)', 'the whole run')
    """
    func = point.func if isinstance(point, functools.partial) else point
    if func is not simulate_point:
        return None
    after = point.keywords.get("after") if isinstance(point, functools.partial) else None
    return "the whole run" if after is None else f"t ≥ {after:g} s (the start-up left out)"


def point_identity(point: Callable) -> str:
    """A stable name for a point function: ``module:qualname`` (partials with their arguments).

    >>> point_identity(simulate_point)
    'drillstring.sweeps.points:simulate_point'
    """
    if isinstance(point, functools.partial):
        args = [repr(a) for a in point.args] + [f"{k}={v!r}" for k, v in point.keywords.items()]
        return f"{point_identity(point.func)}({', '.join(args)})"
    module = getattr(point, "__module__", None) or type(point).__module__
    name = getattr(point, "__qualname__", None) or type(point).__qualname__
    return f"{module}:{name}"


def _describe(exc: BaseException) -> str:
    where = traceback.extract_tb(exc.__traceback__)
    at = f" (at {os.path.basename(where[-1].filename)}:{where[-1].lineno} in {where[-1].name})" \
        if where else ""
    return f"{type(exc).__name__}: {exc}{at}"


def execute_point(point: Callable, config: Any, series: bool = False) -> dict[str, Any]:
    """Run one point and never raise: failures come back as ``status="failed"`` with the error.

    Returns a dict with ``status``, ``metrics``, ``series``, ``error``,
    ``elapsed_s`` (wall time, s) and ``worker`` (``host:pid``).
    """
    start = time.perf_counter()
    out: dict[str, Any] = {"status": "ok", "metrics": {}, "series": None, "error": None}
    try:
        value = point(config, series=True) if series else point(config)
        if isinstance(value, PointResult):
            out["metrics"], out["series"] = dict(value.metrics), value.series
        elif isinstance(value, Mapping):
            out["metrics"] = dict(value)
        else:
            raise TypeError(
                f"point function returned {type(value).__name__}; it must return a mapping of "
                "metric name to float or a PointResult"
            )
        out["metrics"] = {str(k): float(v) for k, v in out["metrics"].items()}
    except Exception as exc:  # a failed point is data: record it, keep sweeping
        out.update(status="failed", metrics={}, series=None, error=_describe(exc))
    out["elapsed_s"] = time.perf_counter() - start
    out["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return out
