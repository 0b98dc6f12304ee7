"""Fit plots, Design-Expert's diagnostics set: predicted vs actual, normal probability of the
externally studentized residuals, residuals vs predicted, vs run order and vs each factor,
leverage, Cook's distance, the Box–Cox curve, and contour / 3D surface plots for any two
factors. Every axis says its unit (a fitted-scale response is labelled with its transform).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot (no global
state, no display needed); save it with ``fig.savefig("x.png")``.

Examples
--------
>>> import pandas as pd, rsm
>>> data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
>>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)])
>>> fig = contour(res, "Time", "Temp")
>>> fig.axes[0].get_xlabel()
'Time'
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import scipy.stats
from matplotlib.figure import Figure

from rsm.errors import RsmError
from rsm.figure_text import set_title

if TYPE_CHECKING:
    from rsm.fit.boxcox import BoxCoxResult
    from rsm.fit.result import FitResult

#: Externally studentized residuals beyond this are flagged as Design-Expert does.
OUTLIER_LIMIT = 3.0


def _figure(size=(5.0, 4.0)) -> tuple[Figure, object]:
    fig = Figure(figsize=size, layout="constrained")
    return fig, fig.add_subplot()


def response_label(result: FitResult, fitted_scale: bool = False) -> str:
    """``Yield [%]``; on the fitted scale of a transformed model, the transform (``ln(F)``).

    >>> import rsm
    >>> m = rsm.ResponseModel(factors=(rsm.Factor("A", 0, 1),), response="F", terms=("Intercept",),
    ...                       coefficients_coded={"Intercept": 1.0}, response_unit="N",
    ...                       transform=rsm.Transform("ln"))
    >>> r = rsm.FitResult.from_model(m)
    >>> response_label(r), response_label(r, fitted_scale=True)
    ('F [N]', 'ln(F) (F in N)')
    """
    m = result.model
    unit = m.response_unit
    if fitted_scale and not m.transform.is_identity:
        label = m.transform.label(m.response)
        return f"{label} ({m.response} in {unit})" if unit else label
    return f"{m.response} [{unit}]" if unit else m.response


def predicted_vs_actual(result: FitResult) -> Figure:
    """Predicted against actual values on the fitted (transformed) scale, with the 1:1 line."""
    d = result.diagnostics
    fig, ax = _figure()
    ax.scatter(d["actual"], d["predicted"], s=18, color="C0")
    lo = float(min(d["actual"].min(), d["predicted"].min()))
    hi = float(max(d["actual"].max(), d["predicted"].max()))
    ax.plot([lo, hi], [lo, hi], color="0.4", lw=1)
    ax.set_xlabel(f"Actual {response_label(result, fitted_scale=True)}")
    ax.set_ylabel(f"Predicted {response_label(result, fitted_scale=True)}")
    ax.set_title("Predicted vs. Actual")
    return fig


def normal_probability(result: FitResult) -> Figure:
    """Normal probability plot of the externally studentized residuals."""
    r = result.diagnostics["ext_studentized"].dropna().sort_values().to_numpy()
    n = len(r)
    pct = (np.arange(1, n + 1) - 0.5) / n
    fig, ax = _figure()
    ax.scatter(r, scipy.stats.norm.ppf(pct), s=18, color="C0")
    if n > 1:
        q1, q3 = np.percentile(r, [25, 75])
        z1, z3 = scipy.stats.norm.ppf([0.25, 0.75])
        slope = (z3 - z1) / (q3 - q1) if q3 > q1 else 1.0
        xs = np.array([r[0], r[-1]])
        ax.plot(xs, z1 + slope * (xs - q1), color="0.4", lw=1)
    ticks = [1, 5, 10, 20, 30, 50, 70, 80, 90, 95, 99]
    ax.set_yticks(scipy.stats.norm.ppf(np.array(ticks) / 100), [str(t) for t in ticks])
    ax.set_xlabel("Externally Studentized Residuals [1]")
    ax.set_ylabel("Normal Probability [%]")
    ax.set_title("Normal Plot of Residuals")
    return fig


def _residual_plot(
    result: FitResult, x: np.ndarray, xlabel: str, title: str, connect: bool
) -> Figure:
    r = result.diagnostics["ext_studentized"].to_numpy()
    fig, ax = _figure()
    ax.plot(x, r, "o-" if connect else "o", ms=4, lw=0.8, color="C0")
    ax.axhline(0, color="0.4", lw=1)
    for s in (-OUTLIER_LIMIT, OUTLIER_LIMIT):
        ax.axhline(s, color="C3", lw=1, ls="--")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Externally Studentized Residuals [1]")
    ax.set_title(title)
    return fig


def residuals_vs_predicted(result: FitResult) -> Figure:
    """Externally studentized residuals against predicted values, with ±3 limits."""
    return _residual_plot(result, result.diagnostics["predicted"].to_numpy(),
                          f"Predicted {response_label(result, fitted_scale=True)}",
                          "Residuals vs. Predicted", connect=False)


def residuals_vs_run(result: FitResult) -> Figure:
    """Externally studentized residuals in run (data) order, with ±3 limits."""
    d = result.diagnostics
    return _residual_plot(result, d.index.to_numpy(), "Run Number", "Residuals vs. Run",
                          connect=True)


def cooks_distance(result: FitResult) -> Figure:
    """Cook's distance per run."""
    d = result.diagnostics
    fig, ax = _figure()
    ax.vlines(d.index, 0, d["cooks_d"], color="C0")
    ax.plot(d.index, d["cooks_d"], "o", ms=4, color="C0")
    ax.axhline(1.0, color="C3", lw=1, ls="--")
    ax.set_xlabel("Run Number")
    ax.set_ylabel("Cook's Distance [1]")
    ax.set_title("Cook's Distance")
    return fig


def box_cox_plot(bc: BoxCoxResult) -> Figure:
    """The Box–Cox curve ln(residual SS) vs λ, its optimum, 95 % interval and threshold."""
    fig, ax = _figure()
    ax.plot(bc.lambdas, bc.ln_ss, color="C0")
    ax.axhline(bc.threshold, color="C3", lw=1, ls="--")
    for x in bc.ci:
        ax.axvline(x, color="C3", lw=1)
    ax.axvline(bc.optimum, color="C2", lw=1.5)
    ax.set_xlabel("Lambda λ [1]")
    ax.set_ylabel("ln(Residual SS) [1]")
    ax.set_title(f"Box-Cox: best λ {bc.optimum:.3g}, 95 % CI {bc.ci_text(3)}\n"
                 f"recommended transform: {bc.recommended.kind}", fontsize=10)
    return fig


def _span(result: FitResult, factor, points: int) -> np.ndarray:
    """The factor's range, widened to the runs (axial points) when they are known."""
    lo, hi = factor.low, factor.high
    if result.has_data:
        col = result.data.actual[:, [f.name for f in result.model.factors].index(factor.name)]
        lo, hi = min(lo, float(col.min())), max(hi, float(col.max()))
    return np.linspace(lo, hi, points)


def _grid(result: FitResult, x: str, y: str, hold: Mapping[str, float] | None, points: int):
    factors = {f.name: f for f in result.model.factors}
    for name in (x, y):
        if name not in factors:
            raise RsmError(f"{name!r} is not a factor of this model; factors: {list(factors)}")
    if x == y:
        raise RsmError("contour and surface plots need two different factors")
    hold = dict(hold or {})
    unknown = sorted(set(hold) - set(factors))
    if unknown:
        raise RsmError(f"hold= names unknown factors {unknown}; factors: {list(factors)}")
    fx, fy = factors[x], factors[y]
    gx, gy = np.meshgrid(_span(result, fx, points), _span(result, fy, points))
    frame = pd.DataFrame({n: np.full(gx.size, hold.get(n, f.center)) for n, f in factors.items()})
    frame[x], frame[y] = gx.ravel(), gy.ravel()
    z = np.asarray(result.predict(frame)).reshape(gx.shape)
    held = [f"{n} = {hold.get(n, f.center):g}" + (f" {f.unit}" if f.unit else "")
            for n, f in factors.items() if n not in (x, y)]
    return fx, fy, gx, gy, z, held


def contour(result: FitResult, x: str, y: str, hold: Mapping[str, float] | None = None,
            levels: int = 12, points: int = 61) -> Figure:
    """Contour plot of the back-transformed prediction over two factors (actual units).

    Factors not plotted are held at ``hold`` values (default: their centres); the
    design points are shown, and the plotted region covers them, when the runs are
    available (a fresh fit); otherwise the region is the factors' low..high box.
    """
    fx, fy, gx, gy, z, held = _grid(result, x, y, hold, points)
    fig, ax = _figure((5.5, 4.5))
    cs = ax.contourf(gx, gy, z, levels=levels, cmap="viridis")
    lines = ax.contour(gx, gy, z, levels=cs.levels, colors="k", linewidths=0.4)
    ax.clabel(lines, lines.levels[1:-1:2], fontsize=7, fmt="%.4g", inline_spacing=2)
    fig.colorbar(cs, ax=ax, label=response_label(result))
    if result.has_data:
        names = [f.name for f in result.model.factors]
        pts = result.data.actual
        ax.plot(pts[:, names.index(x)], pts[:, names.index(y)], "o", ms=3, color="r")
    ax.set_xlabel(fx.label())
    ax.set_ylabel(fy.label())
    set_title(fig, result.response + (", other factors at" if held else ""), held, fontsize=10)
    return fig


def surface(result: FitResult, x: str, y: str, hold: Mapping[str, float] | None = None,
            points: int = 41) -> Figure:
    """3D response surface over two factors, others held (see :func:`contour`)."""
    fx, fy, gx, gy, z, held = _grid(result, x, y, hold, points)
    fig = Figure(figsize=(6.0, 4.8), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(gx, gy, z, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel(fx.label())
    ax.set_ylabel(fy.label())
    ax.set_zlabel(response_label(result))
    set_title(fig, result.response + (", other factors at" if held else ""), held, fontsize=10)
    return fig


def residuals_vs_factor(result: FitResult, factor: str) -> Figure:
    """Externally studentized residuals against one factor (actual units), with ±3 limits.

    A pattern (a curve, a funnel) says the model misses something in that factor.
    """
    names = [f.name for f in result.model.factors]
    if factor not in names:
        raise RsmError(f"{factor!r} is not a factor of this model; factors: {names}")
    f = result.model.factors[names.index(factor)]
    return _residual_plot(result, result.data.actual[:, names.index(factor)], f.label(),
                          f"Residuals vs. {factor}", connect=False)


def leverage(result: FitResult) -> Figure:
    """Leverage h_ii per run, with the average p/n and the 2p/n attention line."""
    d = result.diagnostics
    n, p = len(d), float(d["leverage"].sum())  # trace of the hat matrix = fitted columns
    fig, ax = _figure()
    ax.vlines(d.index, 0, d["leverage"], color="C0")
    ax.plot(d.index, d["leverage"], "o", ms=4, color="C0")
    ax.axhline(p / n, color="0.4", lw=1, label=f"average p/n = {p / n:.3g}")
    ax.axhline(min(2 * p / n, 1.0), color="C3", lw=1, ls="--", label="2p/n")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("Run Number")
    ax.set_ylabel("Leverage h_ii [1]")
    ax.set_title("Leverage vs. Run")
    ax.legend(fontsize=7, loc="upper right")
    return fig


def diagnostic_figures(result: FitResult) -> dict[str, Figure]:
    """Design-Expert's diagnostics set, keyed by title (what the HTML report embeds)."""
    figs = {
        "Normal plot of residuals": normal_probability(result),
        "Residuals vs. predicted": residuals_vs_predicted(result),
        "Residuals vs. run": residuals_vs_run(result),
        "Predicted vs. actual": predicted_vs_actual(result),
        "Leverage vs. run": leverage(result),
        "Cook's distance": cooks_distance(result),
    }
    for f in result.model.factors:
        figs[f"Residuals vs. {f.name}"] = residuals_vs_factor(result, f.name)
    return figs
