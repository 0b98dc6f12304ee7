"""Plots of an optimisation: the desirability contour and the overlay ("sweet spot") plot.

Both show two factors in actual units with the others held at the best solution, and mark
that solution. Functions return matplotlib Figures; write them with
``rsm.fileio.write_figure(fig, path, dpi=PRINT_DPI)`` (print resolution).

Examples
--------
>>> import rsm
>>> from rsm.optimization import Goal
>>> fs = (rsm.Factor("x", -1, 1, "mm"), rsm.Factor("z", -1, 1, "s"))
>>> m = rsm.ResponseModel(factors=fs, response="y", terms=("Intercept", "x", "z", "x^2"),
...                       coefficients_coded={"Intercept": 1.0, "x": 1.0, "z": 0.5, "x^2": -1.0})
>>> res = rsm.optimize([m], [Goal("y", "maximize", 0, 1.5)], starts=2, seed=1)
>>> fig = desirability_contour(res, "x", "z", points=15)
>>> fig.axes[0].get_xlabel()
'x [mm]'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rsm.errors import RsmError
from rsm.optimization.result import OptimizationResult
from rsm.optimization.search import Problem

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Resolution of saved PNGs (print quality).
PRINT_DPI = 200


def _figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 5.0), layout="constrained")
    return fig, fig.add_subplot()


def _grid(result: OptimizationResult, x: str, y: str, points: int):
    names = [f.name for f in result.factors]
    for n in (x, y):
        if n not in names:
            raise RsmError(f"{n!r} is not a factor; the factors are {names}")
    if x == y:
        raise RsmError("choose two different factors for the plot axes")
    ix, iy = names.index(x), names.index(y)
    problem = Problem(result.models, result.factors, result.goals, result.low, result.high,
                      result.radius, result.fixed)
    gx = np.linspace(result.low[ix], result.high[ix], points)
    gy = np.linspace(result.low[iy], result.high[iy], points)
    X, Y = np.meshgrid(gx, gy)
    coded = np.tile(result.coded[0], (X.size, 1))
    coded[:, ix], coded[:, iy] = X.ravel(), Y.ravel()
    preds, _, D = problem.evaluate(coded)
    if result.radius is not None:
        D = np.where(np.linalg.norm(coded, axis=1) <= result.radius + 1e-12, D, np.nan)
    fx, fy = result.factors[ix], result.factors[iy]
    return (fx, fy, fx.to_actual(X), fy.to_actual(Y), preds.reshape(*X.shape, -1),
            D.reshape(X.shape))


def _held(result: OptimizationResult, x: str, y: str) -> str:
    best = result.best
    held = [f"{f.name} = {best[f.name]:.4g}" + (f" {f.unit}" if f.unit else "")
            for f in result.factors if f.name not in (x, y)]
    return ("held: " + ", ".join(held)) if held else ""


def _mark(ax, result: OptimizationResult, x: str, y: str) -> None:
    best = result.best
    ax.plot(best[x], best[y], marker="*", color="red", markersize=14, markeredgecolor="k",
            label=f"optimum, D = {result.desirability:.3f}", linestyle="none", clip_on=False,
            zorder=5)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=8, frameon=False)


def desirability_contour(result: OptimizationResult, x: str, y: str,
                         points: int = 80) -> Figure:
    """Contours of the overall desirability D over factors ``x`` and ``y``, optimum marked."""
    fx, fy, AX, AY, _, D = _grid(result, x, y, points)
    fig, ax = _figure()
    filled = ax.contourf(AX, AY, D, levels=np.linspace(0, 1, 11), cmap="viridis")
    lines = ax.contour(AX, AY, D, levels=np.linspace(0.1, 0.9, 9), colors="white",
                       linewidths=0.6)
    ax.clabel(lines, fmt="%.1f", fontsize=7)
    fig.colorbar(filled, ax=ax, label="overall desirability D (dimensionless, 0–1)")
    _mark(ax, result, x, y)
    ax.set_xlabel(fx.label())
    ax.set_ylabel(fy.label())
    ax.set_title("Desirability\n" + _held(result, x, y), fontsize=10)
    return fig


def overlay(result: OptimizationResult, x: str, y: str, points: int = 120) -> Figure:
    """Overlay ("sweet spot") plot: each response's limit contours; grey where a criterion
    fails, yellow where all hold; optimum marked."""
    from matplotlib import rcParams

    fx, fy, AX, AY, preds, _ = _grid(result, x, y, points)
    responses = [m.response for m in result.models]
    units = {m.response: m.response_unit for m in result.models}
    fig, ax = _figure()
    fail = np.zeros(AX.shape, bool)
    colours = rcParams["axes.prop_cycle"].by_key()["color"]
    for j, g in enumerate(g for g in result.goals if g.name in responses):
        if g.kind in ("none",) or g.lower is None:
            continue
        z = preds[..., responses.index(g.name)]
        fail |= g.shortfall(z) > 0
        unit = f" {units[g.name]}" if units[g.name] else ""
        # the limits that can fail: maximize fails below LOW, minimize above HIGH
        limits = {"maximize": [g.lower], "minimize": [g.upper]}.get(g.kind, [g.lower, g.upper])
        if not (np.nanmin(z) < max(limits) and np.nanmax(z) > min(limits)):
            continue
        c = ax.contour(AX, AY, z, levels=limits, colors=colours[j % 10], linewidths=1.6)
        ax.clabel(c, fmt=lambda v, n=g.name, u=unit: f"{n} {v:g}{u}", fontsize=7)
    ax.contourf(AX, AY, fail.astype(float), levels=[0.5, 1.5], colors=["0.75"])
    ax.contourf(AX, AY, (~fail).astype(float), levels=[0.5, 1.5], colors=["#fff7b0"])
    _mark(ax, result, x, y)
    ax.set_xlabel(fx.label())
    ax.set_ylabel(fy.label())
    ax.set_title("Overlay plot: yellow = every response within its limits\n"
                 + _held(result, x, y), fontsize=10)
    return fig
