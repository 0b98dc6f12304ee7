"""The ζ model refitted from CFD against the published Eq. 6, point by point over the box.

Three views, all in ζ percent of critical (the unit of Eq. 6), d_min in mm:

* :func:`point_table` — at every design run: the CFD value itself, the refitted
  CFD model, Eq. 6, and their difference;
* :func:`region_table` — over the box sample of :func:`refit.box_sample`
  (20,000 uniform points + 32 corners): for the low, middle and high third of
  each factor, how often the two models agree within :data:`AGREE_PP` and their
  mean difference — *where* they agree and where not;
* :func:`effect_table` — each factor's main effect (ζ at the factor's low and
  high level, the other factors at the box centre) in both models — the
  sensitivities whose difference explains *why*.

:func:`findings` turns these into sentences; :func:`comparison_figure` draws
the CFD model against Eq. 6 over the box and the five main-effect curves.

Examples
--------
>>> import numpy as np
>>> from drillstring.casestudy.published import zeta_eq6_mm
>>> eq6 = zeta_eq6_mm()
>>> effects = effect_table(eq6, eq6)           # a model compared with itself
>>> float(np.abs(effects["difference_pp"]).max())
0.0
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.casestudy.design import CASE_FACTORS
from drillstring.casestudy.published import zeta_eq6_mm

#: |ζ_CFD model − ζ_Eq.6| counted as agreement, percentage points
AGREE_PP = 1.0
NAMES = [f.name for f in CASE_FACTORS]
LABELS = {"dmin": "d_min [mm]", "tau": "τ [Pa]", "kappa": "κ [Pa·sⁿ]", "rho": "ρ [kg/m³]",
          "v": "v [m/s]"}
THIRDS = ("low", "middle", "high")


def point_table(responses: pd.DataFrame, model) -> pd.DataFrame:
    """Per run with a CFD ζ: factors, ζ_CFD, ζ of the CFD model and of Eq. 6 (%), differences."""
    good = responses[np.isfinite(responses["zeta_percent"])]
    out = good[["run", *NAMES]].copy()
    out["zeta_cfd"] = good["zeta_percent"].to_numpy()
    out["zeta_cfd_model"] = model.predict(good[NAMES])
    out["zeta_eq6"] = zeta_eq6_mm().predict(good[NAMES])
    out["model_minus_eq6_pp"] = out["zeta_cfd_model"] - out["zeta_eq6"]
    out["cfd_over_eq6"] = out["zeta_cfd"] / out["zeta_eq6"]
    out["agree"] = np.abs(out["zeta_cfd"] - out["zeta_eq6"]) <= AGREE_PP
    if "flags" in good:
        out["flags"] = good["flags"].fillna("").to_numpy()
    return out.reset_index(drop=True)


def _box_differences(model) -> tuple[pd.DataFrame, np.ndarray]:
    from drillstring.casestudy.refit import box_sample

    box = box_sample()
    return box, model.predict(box) - zeta_eq6_mm().predict(box)


def region_table(model) -> pd.DataFrame:
    """For each factor's thirds of its range: share of the box in agreement, mean difference."""
    box, diff = _box_differences(model)
    negative = float(np.mean(model.predict(box) < 0))
    rows = [{"factor": "whole box", "part": "", "share_agree": float(np.mean(np.abs(diff) <=
                                                                             AGREE_PP)),
             "mean_diff_pp": float(diff.mean()), "median_diff_pp": float(np.median(diff)),
             "max_abs_diff_pp": float(np.abs(diff).max()), "share_negative": negative}]
    for f in CASE_FACTORS:
        edges = np.linspace(f.low, f.high, 4)
        part = np.clip(np.digitize(box[f.name], edges[1:-1]), 0, 2)
        for k, third in enumerate(THIRDS):
            d = diff[part == k]
            rows.append({"factor": f.name, "part": f"{third} ({edges[k]:g}–{edges[k + 1]:g} "
                         f"{f.unit})", "share_agree": float(np.mean(np.abs(d) <= AGREE_PP)),
                         "mean_diff_pp": float(d.mean()), "median_diff_pp": float(np.median(d)),
                         "max_abs_diff_pp": float(np.abs(d).max())})
    return pd.DataFrame(rows)


def _centre() -> dict[str, float]:
    return {f.name: 0.5 * (f.low + f.high) for f in CASE_FACTORS}


def effect_curve(model, name: str, n: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """ζ (%) of ``model`` along factor ``name``, the others at the box centre."""
    f = next(f for f in CASE_FACTORS if f.name == name)
    x = np.linspace(f.low, f.high, n)
    frame = pd.DataFrame({k: np.full(n, v) for k, v in _centre().items()})
    frame[name] = x
    return x, model.predict(frame)


def effect_table(model, eq6=None) -> pd.DataFrame:
    """Main effect of each factor (ζ at its high minus its low level, others at the centre)."""
    eq6 = eq6 or zeta_eq6_mm()
    rows = []
    for f in CASE_FACTORS:
        _, cfd = effect_curve(model, f.name, 2)
        _, pub = effect_curve(eq6, f.name, 2)
        rows.append({"factor": f.name, "range": f"{f.low:g}–{f.high:g} {f.unit}",
                     "cfd_low": cfd[0], "cfd_high": cfd[1], "cfd_effect_pp": cfd[1] - cfd[0],
                     "eq6_low": pub[0], "eq6_high": pub[1], "eq6_effect_pp": pub[1] - pub[0],
                     "difference_pp": (cfd[1] - cfd[0]) - (pub[1] - pub[0])})
    return pd.DataFrame(rows)


def findings(points: pd.DataFrame, regions: pd.DataFrame, effects: pd.DataFrame) -> list[str]:
    """Where the CFD model and Eq. 6 agree, where not, and the factor effects behind it."""
    whole = regions.iloc[0]
    parts = regions.iloc[1:]
    worst = parts.loc[parts["share_agree"].idxmin()]
    best = parts.loc[parts["share_agree"].idxmax()]
    out = [
        f"Over the box the refitted CFD model and Eq. 6 agree within {AGREE_PP:g} percentage "
        f"point on {100 * whole['share_agree']:.0f} % of the volume; the difference (CFD − "
        f"Eq. 6) is {whole['median_diff_pp']:+.2f} pp in the median, {whole['mean_diff_pp']:+.2f} "
        f"pp on average, the largest {whole['max_abs_diff_pp']:.4g} pp (the polynomial "
        "extrapolates between and beyond the CFD runs; the point-by-point table holds the "
        "measured values).",
        f"The refitted CFD model is negative (unphysical) on {100 * whole['share_negative']:.1f} "
        "% of the box.",
        f"They agree best where {best['factor']} is {best['part']} ({100 * best['share_agree']:.0f}"
        f" % of that slab) and worst where {worst['factor']} is {worst['part']} "
        f"({100 * worst['share_agree']:.0f} %, median difference {worst['median_diff_pp']:+.2f} "
        "pp).",
        f"At the {len(points)} design runs the CFD value itself lies within {AGREE_PP:g} pp of "
        f"Eq. 6 in {int(points['agree'].sum())} runs; CFD/Eq. 6 ranges "
        f"{points['cfd_over_eq6'].min():.2g}–{points['cfd_over_eq6'].max():.2g}.",
    ]
    if "flags" in points:
        flags = points["flags"].astype(str)
        over, nonlin = flags.str.contains("overdamped"), flags.str.contains("nonlinear")
        out.append(f"{int(over.sum())} CFD runs are overdamped (ζ ≥ 100 %: the section would not "
                   f"oscillate freely; Eq. 6 never exceeds {points['zeta_eq6'].max():.3g} % at "
                   f"the design runs) and {int(nonlin.sum())} have a clearly non-sinusoidal force "
                   "(yield stress, shear thinning: ζ is then the energy-equivalent value).")
    ranked = effects.reindex(effects["difference_pp"].abs().sort_values(ascending=False).index)
    for row in ranked.itertuples(index=False):
        same = np.sign(row.cfd_effect_pp) == np.sign(row.eq6_effect_pp)
        out.append(f"{LABELS[row.factor]} over {row.range}: Eq. 6 changes ζ by "
                   f"{row.eq6_effect_pp:+.2f} pp, the CFD model by {row.cfd_effect_pp:+.2f} pp "
                   f"({'same direction' if same else 'OPPOSITE direction'}; difference "
                   f"{row.difference_pp:+.2f} pp).")
    return out


#: mechanisms by which the 2-D CFD section and the paper's 3-D FSI beam can differ
MECHANISMS = (
    "Plane flow: in the one-cell slab the fluid the section pushes must pass around it through "
    "the gap (it cannot escape axially), so the squeeze-film damping of a narrow gap, growing "
    "roughly like μ/h³, acts fully at small d_min.",
    "Viscosity: the CFD damping follows the apparent viscosity at the oscillation's shear rates "
    "(Stokes layer δ = √(2ν/ω)); κ and τ₀ enter only through it, and a yield-stress fluid is "
    "regularised (capped at its apparent viscosity at the cap shear rate) — so κ and τ₀ can act "
    "far more strongly than in Eq. 6.",
    "Axial flow v shears the fluid across the gap and so thins a shear-thinning fluid: in the CFD "
    "v lowers ζ through the apparent viscosity only.",
    "The CFD section is forced at the potential-flow wet frequency; where the actual f_n differs "
    "(flag off-resonance), its coefficients are those at the forcing frequency.",
    "Eq. 6 was fitted by the paper to its own 3-D ANSYS FSI of the fixed–fixed unit, with its "
    "structural model, mesh and time step (0.03 s, about 10 steps per period).",
)


def comparison_figure(points: pd.DataFrame, model, path: Path):
    """CFD model vs Eq. 6 over the box (with the CFD runs), and the five main-effect curves."""
    from drillstring.casestudy.figures import _subplots, save_png

    fig, axes = _subplots(2, 3, figsize=(12, 7.2))
    ax = axes[0, 0]
    box, diff = _box_differences(model)
    eq6 = zeta_eq6_mm().predict(box)
    ax.scatter(eq6[::10], (eq6 + diff)[::10], s=3, alpha=0.3, color="0.5",
               label="CFD model, box sample")
    ax.scatter(points["zeta_eq6"], points["zeta_cfd"], s=16, color="tab:red",
               label="CFD runs")
    lim = [0.0, 1.05 * float(eq6.max())]  # Eq. 6's range; the CFD may reach far above it
    ax.set_xlim(lim)
    ax.plot(lim, lim, "k--", lw=0.8)
    ax.fill_between(lim, [v - AGREE_PP for v in lim], [v + AGREE_PP for v in lim], color="k",
                    alpha=0.08, label=f"±{AGREE_PP:g} pp")
    ax.set_xlabel("ζ of Eq. 6 [%]")
    ax.set_ylabel("ζ from CFD [%]")
    ax.set_title("Point by point over the box", fontsize=10)
    ax.legend(fontsize=7)
    for ax, name in zip(axes.flat[1:], NAMES, strict=True):
        x, cfd = effect_curve(model, name)
        _, pub = effect_curve(zeta_eq6_mm(), name)
        ax.plot(x, cfd, color="tab:blue", label="refitted CFD model")
        ax.plot(x, pub, color="tab:orange", label="Eq. 6 (published)")
        ax.set_xlabel(LABELS[name])
        ax.set_ylabel("ζ [%]")
        ax.set_title(f"Main effect of {LABELS[name].split(' [')[0]} (others at the centre)",
                     fontsize=10)
    axes[0, 1].legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_png(fig, path)
