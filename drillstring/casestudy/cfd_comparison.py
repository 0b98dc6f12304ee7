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

import math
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
    """Per finished run: factors, the measured ζ_CFD, the refitted model's and Eq. 6's ζ (%).

    Runs without a log-decrement ζ (overdamped units) keep their row with NaN ζ_CFD; a
    ``state`` column (done / suspect, the quality gates) and the run's ``flags`` travel
    with it.
    """
    finished = responses
    if "state" in responses:
        finished = responses[responses["state"].isin(("done", "suspect"))]
    elif "zeta_percent" in responses:
        finished = responses[np.isfinite(responses["zeta_percent"])]
    out = finished[["run", *NAMES]].copy()
    out["zeta_cfd"] = finished["zeta_percent"].to_numpy()
    out["zeta_cfd_model"] = model.predict(finished[NAMES])
    out["zeta_eq6"] = zeta_eq6_mm().predict(finished[NAMES])
    out["model_minus_eq6_pp"] = out["zeta_cfd_model"] - out["zeta_eq6"]
    out["cfd_over_eq6"] = out["zeta_cfd"] / out["zeta_eq6"]
    out["agree"] = np.abs(out["zeta_cfd"] - out["zeta_eq6"]) <= AGREE_PP
    for col in ("state", "flags"):
        if col in finished:
            out[col] = finished[col].fillna("").to_numpy()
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
    """The measured runs against Eq. 6 first, then where the two models agree, then the
    factor effects behind it."""
    whole = regions.iloc[0]
    parts = regions.iloc[1:]
    worst = parts.loc[parts["share_agree"].idxmin()]
    best = parts.loc[parts["share_agree"].idxmax()]
    measured = points[np.isfinite(points["zeta_cfd"])]
    if "state" in measured:
        measured = measured[measured["state"] == "done"]
    out = [
        f"Measured: at the {len(measured)} done runs with a log decrement the unit's ζ lies "
        f"within {AGREE_PP:g} pp of Eq. 6 in {int(measured['agree'].sum())}; the measured ζ "
        f"ranges {measured['zeta_cfd'].min():.3g}–{measured['zeta_cfd'].max():.3g} % against "
        f"Eq. 6's {measured['zeta_eq6'].min():.3g}–{measured['zeta_eq6'].max():.3g} % at the same "
        f"runs (CFD/Eq. 6 {measured['cfd_over_eq6'].min():.2g}–"
        f"{measured['cfd_over_eq6'].max():.2g}).",
    ]
    if "flags" in points:
        flags = points["flags"].astype(str)
        over, nonlin = flags.str.contains("overdamped"), flags.str.contains("nonlinear")
        out.append(f"{int(over.sum())} finished runs are overdamped units (no oscillatory root, "
                   f"so no log decrement: they have no ζ to compare; Eq. 6 stays at "
                   f"{points['zeta_eq6'].max():.3g} % or below at the design runs) and "
                   f"{int(nonlin.sum())} have a clearly non-sinusoidal force in a part (yield "
                   "stress, shear thinning: the coefficients are then the energy-equivalent "
                   "values at the paper's amplitude).")
    out += [
        f"Models (the refit interpolates the measured runs): over the box the refitted CFD model "
        f"and Eq. 6 agree within {AGREE_PP:g} pp on {100 * whole['share_agree']:.0f} % of the "
        f"volume (CFD model − Eq. 6: {whole['median_diff_pp']:+.2f} pp in the median), best "
        f"where {best['factor']} is {best['part']} ({100 * best['share_agree']:.0f} %), worst "
        f"where {worst['factor']} is {worst['part']} "
        f"({100 * worst['share_agree']:.0f} %).",
    ]
    ranked = effects.reindex(effects["difference_pp"].abs().sort_values(ascending=False).index)
    for row in ranked.itertuples(index=False):
        same = np.sign(row.cfd_effect_pp) == np.sign(row.eq6_effect_pp)
        # the label carries the unit ("κ [Pa·sⁿ] over 0–2"); the table's range spells it in ASCII
        span = row.range.rsplit(" ", 1)[0]
        out.append(f"{LABELS[row.factor]} over {span}: Eq. 6 changes ζ by "
                   f"{row.eq6_effect_pp:+.2f} pp, the CFD model by {row.cfd_effect_pp:+.2f} pp "
                   f"({'same direction' if same else 'OPPOSITE direction'}; difference "
                   f"{row.difference_pp:+.2f} pp).")
    return out


def _centre_of(responses: pd.DataFrame) -> dict[str, float]:
    return {f.name: 0.5 * (f.low + f.high) for f in CASE_FACTORS}


def axial_points(responses: pd.DataFrame) -> pd.DataFrame:
    """Each factor's measured one-factor effect: the design's face-centred (axial) runs and
    its centre replicates, where only that factor differs from the box centre.

    Columns: factor, level (its value, in the factor's unit), runs, state, ζ measured
    (unit log-decrement ζ, %), ζ of Eq. 6 (%), the joint's share of the unit's modal damping
    (joint damping per length × its mode weight over the modal damping), and the joint's
    damping per length (N·s/m²).
    """
    centre = _centre_of(responses)
    rows = []
    for f in CASE_FACTORS:
        others = [g for g in NAMES if g != f.name]
        mask = np.all([np.isclose(responses[g], centre[g]) for g in others], axis=0)
        for level, group in responses[mask].groupby(f.name):
            good = group[group["state"] == "done"] if "state" in group else group
            row = {"factor": f.name, "level": float(level), "runs": ", ".join(
                str(r) for r in group["run"]), "done": len(good),
                "zeta_cfd": float(good["zeta_percent"].mean()) if len(good) else np.nan,
                "zeta_eq6": float(zeta_eq6_mm().predict(group[NAMES].iloc[:1])[0])}
            if {"joint_damping", "modal_damping"} <= set(group.columns) and len(good):
                joint = good["joint_damping"] * good["joint_weight"]
                row["joint_damping"] = float(good["joint_damping"].mean())
                row["joint_share"] = float((joint / good["modal_damping"]).mean())
            rows.append(row)
    return pd.DataFrame(rows)


def near_wall(responses: pd.DataFrame) -> dict[str, float]:
    """The tool joint's damping per length against its local gap, at the box-centre fluid.

    From the d_min runs of :func:`axial_points` (2 mm simulated for d_min = 0, 18.25 mm,
    36.5 mm): the exponent k of c' ∝ h^(−k) between the two smallest gaps, and what a
    Newtonian fluid does between the same gaps — the exact eccentric solution
    (:mod:`drillstring.cfd.eccentric`) at the viscosity that matches the measured damping at
    the wider gap. Empty when a needed run is not done.
    """
    from scipy import optimize

    from drillstring.cfd.eccentric import eccentric_coefficients

    table = axial_points(responses)
    d = table[(table["factor"] == "dmin") & (table["done"] > 0)].sort_values("level")
    if len(d) < 2 or "joint_damping" not in d:
        return {}
    rows = responses[responses["state"] == "done"] if "state" in responses else responses
    gaps, damping, freq = [], [], []
    for level in d["level"].iloc[:2]:
        sel = rows[np.isclose(rows["dmin"], level) & np.all(
            [np.isclose(rows[g], _centre_of(rows)[g]) for g in NAMES if g != "dmin"], axis=0)]
        gaps.append(float(sel["joint_local_gap"].mean()) * 1e-3)
        damping.append(float(sel["joint_damping"].mean()))
        freq.append(float(sel["f_n_harmonic"].mean()))
    k = -math.log(damping[0] / damping[1]) / math.log(gaps[0] / gaps[1])
    a, b = 0.0635, 0.1
    rho = _centre_of(rows)["rho"]

    def newtonian(nu: float, i: int) -> float:
        c = eccentric_coefficients(a, b, b - a - gaps[i], freq[i], nu)
        return rho * math.pi * a * a * 2 * math.pi * freq[i] * c.c_v

    nu = math.exp(optimize.brentq(lambda x: math.log(newtonian(math.exp(x), 1) / damping[1]),
                                  math.log(1e-7), math.log(10.0), xtol=1e-6))
    predicted = newtonian(nu, 0)
    k_newtonian = -math.log(predicted / damping[1]) / math.log(gaps[0] / gaps[1])
    return {"gap_narrow_mm": 1e3 * gaps[0], "gap_wide_mm": 1e3 * gaps[1],
            "damping_narrow": damping[0], "damping_wide": damping[1], "exponent": k,
            "newtonian_nu": nu, "newtonian_narrow": predicted, "newtonian_exponent": k_newtonian,
            "lubrication_exponent": 1.5}


def file_convention(zeta_percent: float, rho: float, d_min_mm: float) -> dict[str, float]:
    """What the reference file's ζ convention does with a ζ, against the damper the same ζ
    means for the unit's free decay (:mod:`drillstring.zeta_convention`).

    The file: R = ζ/100 · C_c, C_c = 2√(m/C_S) = 57,632.62 N·s/m. The unit (strip model,
    potential-flow added mass at ``d_min_mm`` and ``rho``): the modal damper
    C = 2ζω_wet(M + M_a) made uniform over the mode, times the element length. Returns both
    dampers (N·s/m) and the unit's wet frequency (Hz).

    >>> out = file_convention(14.0, 1150.0, 18.25)
    >>> round(out["file_damper"]), out["file_damper"] > out["unit_damper"]
    (8069, True)
    """
    from drillstring.cfd.resonance import UnitSpec, potential_flow
    from drillstring.zeta_convention import (
        damping_per_length,
        element_damper,
        file_critical_damping,
        uniform_equivalent,
    )

    spec = UnitSpec("convention", d_min_mm, 0.0, 0.0, rho, 0.0)
    h = potential_flow(spec)
    eq = uniform_equivalent(h.stiffness, h.structural_mass, h.added_mass, 0.0,
                            sum(h.weights.values()))
    c = damping_per_length(zeta_percent / 100.0, eq.omega_wet, eq.mass_per_length,
                           eq.added_mass_per_length)
    return {"file_damper": zeta_percent / 100.0 * file_critical_damping(196.8, 2.37e-7),
            "unit_damper": element_damper(c, spec.unit.length_m), "f_wet": h.f_n}


def mechanisms(responses: pd.DataFrame) -> list[str]:
    """What the measured runs say about why the CFD unit and Eq. 6 differ (sentences)."""
    out = []
    table = axial_points(responses)
    for f in CASE_FACTORS:
        rows = table[(table["factor"] == f.name) & (table["done"] > 0)].sort_values("level")
        if len(rows) < 2:
            continue
        lo, hi = rows.iloc[0], rows.iloc[-1]
        out.append(f"{LABELS[f.name]} {lo.level:g} → {hi.level:g} with the other factors at "
                   f"the box centre (runs {lo.runs} → {hi.runs}): the measured unit ζ goes "
                   f"{lo.zeta_cfd:.3g} → {hi.zeta_cfd:.3g} %, Eq. 6 {lo.zeta_eq6:.3g} → "
                   f"{hi.zeta_eq6:.3g} %.")
    wall = near_wall(responses)
    if wall:
        out.append(
            f"Near the wall: the tool joint's damping per length rises from "
            f"{wall['damping_wide']:.4g} N·s/m² at a {wall['gap_wide_mm']:.3g} mm gap to "
            f"{wall['damping_narrow']:.4g} N·s/m² at {wall['gap_narrow_mm']:.3g} mm, c' ∝ "
            f"h^−{wall['exponent']:.2f} (the squeeze-film limit of a narrow gap is h^−1.5). A "
            f"Newtonian fluid with the same damping at {wall['gap_wide_mm']:.3g} mm (ν = "
            f"{wall['newtonian_nu']:.3g} m²/s, exact eccentric solution) would give "
            f"{wall['newtonian_narrow']:.4g} N·s/m² at {wall['gap_narrow_mm']:.3g} mm "
            f"(h^−{wall['newtonian_exponent']:.2f}).")
    if "joint_share" in table:
        d = table[(table["factor"] == "dmin") & (table["done"] > 0)].sort_values("level")
        shares = ", ".join(f"{100 * r.joint_share:.0f} % at d_min {r.level:g} mm"
                           for r in d.itertuples() if np.isfinite(r.joint_share))
        if shares:
            out.append(f"The joint is 5 % of the unit's length but carries {shares} of its modal "
                       "damping (its mode weight ∫φ² is 0.47 m of the unit's 3.86 m, and its "
                       "gap is the narrowest).")
    return out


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
