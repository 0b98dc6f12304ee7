"""Design-Expert's "model graphs": perturbation, one factor and interaction plots.

- :func:`perturbation`: the prediction as each factor moves alone from −1 to +1
  (coded) through a reference point (default the centre), others held there;
  steep curves are the factors the response is sensitive to.
- :func:`one_factor`: the prediction over one factor (actual units) with its
  confidence band, the others held.
- :func:`interaction`: the prediction over one factor at the low and high level
  of a second, each with its confidence band; non-parallel lines are the interaction.

Predictions are back-transformed, bands computed on the fitted scale
(:meth:`rsm.FitResult.predict` with ``interval="confidence"``). Every function
returns a :class:`matplotlib.figure.Figure` built without pyplot.

Examples
--------
>>> import rsm
>>> data = rsm.datasets.load("chemreact")
>>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
...                               rsm.Factor("Temp", 170, 180, "degF")], block="Block",
...               response_unit="%")
>>> fig = one_factor(res, "Time")
>>> fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()
('Time [min]', 'Yield [%]')
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from rsm.errors import RsmError
from rsm.figure_text import set_title
from rsm.plots import response_label

if TYPE_CHECKING:
    from rsm.factors import Factor
    from rsm.fit.result import FitResult


def _factor(result: FitResult, name: str) -> Factor:
    factors = {f.name: f for f in result.model.factors}
    if name not in factors:
        raise RsmError(f"{name!r} is not a factor of this model; factors: {list(factors)}")
    return factors[name]


def _reference(result: FitResult, hold: Mapping[str, float] | None) -> dict[str, float]:
    factors = {f.name: f for f in result.model.factors}
    hold = dict(hold or {})
    unknown = sorted(set(hold) - set(factors))
    if unknown:
        raise RsmError(f"hold= names unknown factors {unknown}; factors: {list(factors)}")
    return {n: float(hold.get(n, f.center)) for n, f in factors.items()}


def _held(reference: Mapping[str, float], result: FitResult, shown: set[str]) -> list[str]:
    units = {f.name: f.unit for f in result.model.factors}
    return [f"{n} = {v:g}" + (f" {units[n]}" if units[n] else "")
            for n, v in reference.items() if n not in shown]


def _band(result: FitResult, frame: pd.DataFrame, level: float) -> pd.DataFrame | None:
    if result.model.covariance_coded is None or "residual_df" not in result.model.statistics:
        return None
    return result.predict(frame, interval="confidence", level=level)


def perturbation(result: FitResult, reference: Mapping[str, float] | None = None,
                 points: int = 41) -> Figure:
    """Each factor moved alone over −1..+1 coded through ``reference`` (default: the centre)."""
    ref = _reference(result, reference)
    fig = Figure(figsize=(5.5, 4.2), layout="constrained")
    ax = fig.add_subplot()
    dev = np.linspace(-1, 1, points)
    for i, f in enumerate(result.model.factors):
        frame = pd.DataFrame({n: np.full(points, v) for n, v in ref.items()})
        frame[f.name] = f.center + dev * f.half_range
        ax.plot(dev, result.predict(frame), color=f"C{i % 10}", lw=1.5, label=f.label(),
                ls=("-", "--", ":", "-.")[i // 10 % 4])
    ax.set_xlabel("Deviation from reference point (coded units) [1]")
    ax.set_ylabel(response_label(result))
    set_title(fig, "Perturbation, reference point", _held(ref, result, set()))
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return fig


def one_factor(result: FitResult, factor: str, hold: Mapping[str, float] | None = None,
               level: float = 0.95, points: int = 61) -> Figure:
    """Prediction over ``factor`` (its low..high, widened to the runs) with the confidence band."""
    f = _factor(result, factor)
    ref = _reference(result, hold)
    lo, hi = result.fitted_box()[factor]
    frame = pd.DataFrame({n: np.full(points, v) for n, v in ref.items()})
    frame[factor] = np.linspace(lo, hi, points)
    fig = Figure(figsize=(5.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    band = _band(result, frame, level)
    y = result.predict(frame) if band is None else band["prediction"]
    ax.plot(frame[factor], y, color="C0", lw=1.5, label="prediction")
    if band is not None:
        ax.fill_between(frame[factor], band["lower"], band["upper"], color="C0", alpha=0.2,
                        label=f"{level:.0%} confidence band")
    if result.has_data:
        col = [g.name for g in result.model.factors].index(factor)
        ax.plot(result.data.actual[:, col], result.data.y, "o", ms=3, color="C3", alpha=0.6,
                label="runs (all settings)")
    ax.set_xlabel(f.label())
    ax.set_ylabel(response_label(result))
    set_title(fig, f"One factor: {factor}", _held(ref, result, {factor}))
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return fig


def interaction(result: FitResult, x: str, trace: str, hold: Mapping[str, float] | None = None,
                level: float = 0.95, points: int = 41) -> Figure:
    """Prediction over ``x`` at ``trace``'s low and high level, each with its confidence band."""
    fx, ft = _factor(result, x), _factor(result, trace)
    if x == trace:
        raise RsmError("an interaction plot needs two different factors")
    ref = _reference(result, hold)
    lo, hi = result.fitted_box()[x]
    fig = Figure(figsize=(5.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    unit = f" {ft.unit}" if ft.unit else ""
    for color, value, name in (("k", ft.low, "low"), ("C3", ft.high, "high")):
        frame = pd.DataFrame({n: np.full(points, v) for n, v in ref.items()})
        frame[x] = np.linspace(lo, hi, points)
        frame[trace] = value
        band = _band(result, frame, level)
        y = result.predict(frame) if band is None else band["prediction"]
        ax.plot(frame[x], y, color=color, lw=1.5, label=f"{trace} = {value:g}{unit} ({name})")
        if band is not None:
            ax.fill_between(frame[x], band["lower"], band["upper"], color=color, alpha=0.15)
    ax.set_xlabel(fx.label())
    ax.set_ylabel(response_label(result))
    set_title(fig, f"Interaction {x} × {trace} ({level:.0%} confidence bands)",
              _held(ref, result, {x, trace}))
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return fig
