"""The paper's "modifying factor": how a pipe size's damping ratio differs from the 3½-in one.

Galagedarage Don & Rideout (2022, §6) propose "a chart that can determine a modifying
factor for the current models" so that their 3½-in damping model (Eq. 6) can serve other
drill pipe. Here the factor of a size is

    F(size; fluid, position) = ζ_size / ζ_3½,

both unit ζ predicted by the coefficient models (:func:`drillstring.cfd.coefficients.
predict_unit`) for the same fluid (τ₀, κ, ρ, v) and the same relative position of the
joint in its gap, d_min/(b − r_joint) (concentric and touching map onto each other), each
size in the hole it is usually drilled with (:data:`SIZES`). ζ is the harmonic reading
(C/(2ω_n M), the forced-at-resonance ζ the CFD measures; defined for an overdamped unit
too, where the log decrement is not).

Over the fluid box the factor is a distribution, not one number: the figure shows its
median and its 10–90 % range per size, and the model's own uncertainty (the held-out
validation's ζ errors, two ratios of predictions: √2 times their rms) as the error bar
on the median.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["SIZES", "fluid_sample", "model_uncertainty", "modifying_factor",
           "modifying_factor_figure"]

#: (label, catalogue unit, hole) per pipe size, the 3½ in first (the paper's, the reference).
SIZES = (("3½", "3.5in-13.30-NC38", "7.875"), ("2⅞", "2.875in-10.40-NC31", "6"),
         ("4", "4in-14.00-NC40", "6.75"), ("4½", "4.5in-16.60-NC46", "8.5"),
         ("5", "5in-19.50-NC50", "8.5"), ("5½", "5.5in-21.90-FH", "9.875"),
         ("6⅝", "6.625in-25.20-FH", "12.25"))


def fluid_sample(n: int = 24, seed: int = 6) -> pd.DataFrame:
    """``n`` points of the fluid box and the joint's relative position (a Latin hypercube:
    τ₀ 0–10 Pa, κ 0.01–2 Pa·sⁿ log-uniform, ρ 800–1500 kg/m³, v 0–1.5 m/s, position 0–1)."""
    rng = np.random.default_rng(seed)
    u = (rng.permuted(np.tile(np.arange(n), (5, 1)), axis=1).T + rng.random((n, 5))) / n
    return pd.DataFrame({"tau": 10 * u[:, 0], "kappa": np.exp(np.log(0.01) + u[:, 1]
                                                              * np.log(200.0)),
                         "rho": 800 + 700 * u[:, 2], "v": 1.5 * u[:, 3], "position": u[:, 4]})


def model_uncertainty(comparison: pd.DataFrame) -> float:
    """The factor's relative uncertainty from the held-out comparison
    (:func:`drillstring.cfd.heldout.compare`): a factor is the ratio of two predicted ζ, each
    off by the held-out ζ error, so √2 times the rms of ``err_zeta`` over the judged runs
    (done or suspect); NaN when no held-out unit has been judged."""
    judged = comparison.loc[comparison["state"].isin(["done", "suspect"]), "err_zeta"]
    e = judged.to_numpy(dtype=float)
    e = e[np.isfinite(e)]
    return math.sqrt(2.0 * float(np.mean(e ** 2))) if len(e) else math.nan


def modifying_factor(model, sample: pd.DataFrame | None = None, *,
                     sizes: tuple = SIZES) -> pd.DataFrame:
    """ζ of every size at every sample point and its factor against the first size."""
    from drillstring.cfd.coefficients import predict_unit
    from drillstring.cfd.geometry_campaign import unit_model

    sample = fluid_sample() if sample is None else sample
    rows = []
    for point in sample.itertuples(index=False):
        ref = math.nan
        for label, name, hole in sizes:
            unit = unit_model(name, hole)
            d_min = point.position * unit.concentric_gap_m * 1e3
            p = predict_unit(model, unit, d_min, tau=point.tau, kappa=point.kappa,
                             rho=point.rho, v=point.v)
            ref = p.zeta_harmonic if label == sizes[0][0] else ref
            rows.append({"size": label, "unit": name, "hole": hole, **point._asdict(),
                         "d_min": d_min, "zeta": p.zeta_harmonic, "f_n": p.f_n_harmonic,
                         "factor": p.zeta_harmonic / ref})
    return pd.DataFrame(rows)


def modifying_factor_figure(table: pd.DataFrame, path: str | Path, *,
                            model_error: float = math.nan) -> Path:
    """The chart: the factor per pipe size (median, 10–90 % of the fluid box, and the
    model's uncertainty ``model_error``, relative, as a multiplicative whisker ×÷ (1 + error)
    on the median; none on the reference size, which is 1 by definition)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FormatStrFormatter, NullFormatter

    order = [s[0] for s in SIZES if s[0] in set(table["size"])]
    inches = {"2⅞": 2.875, "3½": 3.5, "4": 4.0, "4½": 4.5, "5": 5.0, "5½": 5.5, "6⅝": 6.625}
    fig, ax = plt.subplots(figsize=(7.5, 4.8), dpi=130)
    known = math.isfinite(model_error)
    for label in order:
        f = table.loc[table["size"] == label, "factor"].dropna()
        x = inches[label]
        lo, med, hi = np.percentile(f, [10, 50, 90])
        ax.vlines(x, lo, hi, color="tab:blue", lw=8, alpha=0.3,
                  label="10–90 % over the fluid box" if label == order[-1] else None)
        if known and label != SIZES[0][0]:   # the reference is 1 by definition
            # a relative error on a ratio: multiplicative, so the whisker stays positive
            ax.errorbar(x, med, yerr=[[med - med / (1 + model_error)],
                                      [med * model_error]], fmt="none", ecolor="black",
                        capsize=5, lw=1.2,
                        label=f"model uncertainty ×÷ {1 + model_error:.2f}"
                        if label == order[-1] else None)
        ax.plot(x, med, "o", color="tab:blue", ms=7,
                label="median" if label == order[-1] else None)
        ax.annotate(f"{med:.2f}", (x, med), xytext=(7, 0), textcoords="offset points",
                    va="center", fontsize=8)
    ax.axhline(1.0, color="0.5", lw=0.8, ls="--")
    ax.set_xlim(min(inches[s] for s in order) - 0.3, max(inches[s] for s in order) + 0.4)
    ax.set_xticks([inches[s] for s in order], [f"{s} in" for s in order])
    ax.set_xlabel("drill pipe size (body OD), each in its usual hole")
    ax.set_ylabel("modifying factor ζ_size / ζ_3½ (1)")
    ax.set_title("Factor on the 3½-in damping model per pipe size (coefficient models)"
                 + ("" if known else "\nno held-out comparison: model uncertainty unknown"),
                 fontsize=10)
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_yticks([t for t in (0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 10)
                   if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path)
    plt.close(fig)
    return path
