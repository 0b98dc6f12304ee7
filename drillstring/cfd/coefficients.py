"""Dimensionless coefficient models of the fluid force: C_m and C_v of any section.

Form. For a section with groups x = (log_gap, eccentricity, log_stokes, plastic)
(:mod:`drillstring.cfd.groups`),

    C_m(x) = C_m^N(x) · r_m(x),     C_v(x) = C_v^N(x) · r_v(x),

with C^N the exact linear theory of a Newtonian fluid at the apparent viscosity
(:mod:`drillstring.cfd.newtonian_table`: Chen, Wambsganss & Jendrzejczyk 1976; Chen 1987)
and r the ratio the CFD measures, a response surface ``ln r = polynomial(x)`` fitted by
``rsm.fit`` (transform ``ln``, backward elimination) to the geometry campaign's trusted
runs. Why this split: the Newtonian dependence on b/a, ε and β is known exactly and spans
three decades of C_v, which no low-order polynomial follows (a full cubic in the three
Newtonian groups misses the exact C_v by 10 % at the 95th percentile over the campaign's
box, a quartic by 6 %); what the CFD adds — the shear-thinning and yield-stress fluid
beyond its apparent viscosity, the axial flow, the mesh — is a factor near 1 that a
quadratic describes. A Newtonian CFD run has r ≈ 1 by construction, the collapse the
tests check.

A model folder (``drillrsm cfd coefficients`` writes it) holds ``newtonian_table.csv``
and the two ratio models ``ratio_c_m.json`` and ``ratio_c_v.json`` (``drillrsm.model/1``,
generated code beside them).

The unit's readings from a model (:func:`predict_unit`) repeat the CFD's experiment
(:mod:`drillstring.cfd.resonance`) with the model in place of the CFD: the body and the
joint at the unit's wet frequency and at the paper's impulse amplitude, iterated to
resonance, the free-decay root from two frequencies (the slope of H(ω) the root needs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.cfd.groups import FACTORS, section_groups
from drillstring.cfd.newtonian_table import TABLE_FILE, NewtonianTable
from drillstring.errors import SimulationError

__all__ = ["RATIO_FILES", "CoefficientModel", "UnitPrediction", "predict_unit",
           "fit_ratios", "theory_columns"]

#: The ratio models' files in a model folder, by coefficient.
RATIO_FILES = {"c_m": "ratio_c_m.json", "c_v": "ratio_c_v.json"}
NAMES = tuple(name for name, _, _ in FACTORS)


def theory_columns(table: NewtonianTable, frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with the Newtonian C_m^N, C_v^N at its groups and the CFD's ratios to them
    (``ratio_c_m``, ``ratio_c_v``, where ``c_m``/``c_v`` columns exist)."""
    c_m, c_v = table(frame["log_gap"], frame["eccentricity"], frame["log_stokes"])
    out = frame.assign(c_m_newtonian=c_m, c_v_newtonian=c_v)
    if "c_m" in out and "c_v" in out:
        out = out.assign(ratio_c_m=out["c_m"] / c_m, ratio_c_v=out["c_v"] / c_v)
    return out


def fit_ratios(runs: pd.DataFrame, *, model: str = "quadratic", alpha_out: float = 0.1):
    """``rsm.fit`` of ln(C/C^N) for C_m and C_v over the groups of ``runs`` (trusted runs with
    ``ratio_c_m``/``ratio_c_v`` columns, :func:`theory_columns`); returns {coef: FitResult}."""
    from rsm import Factor, Transform
    from rsm.fit import fit

    factors = [Factor(name, float(runs[name].min()), float(runs[name].max()), unit)
               for name, unit, _ in FACTORS]
    return {coef: fit(runs, f"ratio_{coef}", factors, model=model, select="backward",
                      alpha_out=alpha_out, transform=Transform("ln"), response_unit="1")
            for coef in RATIO_FILES}


@dataclass
class CoefficientModel:
    """C_m and C_v of a section: the Newtonian table times the fitted ratios."""

    table: NewtonianTable
    ratios: dict   # coef -> rsm.model.ResponseModel

    @classmethod
    def read(cls, folder: str | Path) -> CoefficientModel:
        from rsm.model import ResponseModel

        folder = Path(folder)
        missing = [f for f in (TABLE_FILE, *RATIO_FILES.values()) if not (folder / f).is_file()]
        if missing:
            raise SimulationError(f"{folder}: no coefficient model ({missing} missing); write "
                                  "one with `drillrsm cfd coefficients`")
        return cls(NewtonianTable.read(folder / TABLE_FILE),
                   {c: ResponseModel.load(folder / f) for c, f in RATIO_FILES.items()})

    def box(self) -> dict[str, tuple[float, float]]:
        """The groups' range the ratio models were fitted over."""
        factors = self.ratios["c_v"].factors
        return {f.name: (f.low, f.high) for f in factors}

    def predict(self, frame: pd.DataFrame | dict) -> pd.DataFrame:
        """C_m, C_v (and the Newtonian parts and ratios) at the groups of ``frame``."""
        frame = pd.DataFrame(frame)
        out = theory_columns(self.table, frame[list(NAMES)])
        r_m = self.ratios["c_m"].predict(frame[list(NAMES)])
        r_v = self.ratios["c_v"].predict(frame[list(NAMES)])
        return out.assign(ratio_c_m=r_m, ratio_c_v=r_v, c_m=out["c_m_newtonian"] * r_m,
                          c_v=out["c_v_newtonian"] * r_v)

    def section(self, *, a: float, b: float, e: float, amplitude: float, frequency: float,
                rho: float, tau: float, kappa: float, n: float, v: float) -> tuple[float, float]:
        """(C_m, C_v) of one section from its dimensional description (SI units)."""
        g = section_groups(a=a, b=b, e=e, amplitude=amplitude, frequency=frequency, rho=rho,
                           tau=tau, kappa=kappa, n=n, v=v)
        row = self.predict({k: [v_] for k, v_ in g.factors().items()})
        return float(row["c_m"].iloc[0]), float(row["c_v"].iloc[0])


@dataclass(frozen=True)
class UnitPrediction:
    """A unit's readings from a coefficient model: free-decay ``f_n`` (Hz) and ``zeta``
    (NaN when overdamped), harmonic ``f_n_harmonic``, ``zeta_harmonic``, and per part the
    groups and coefficients at f_n."""

    f_n: float
    zeta: float
    f_n_harmonic: float
    zeta_harmonic: float
    parts: dict


#: The model's second frequency for the slope of H(ω), relative to f_n.
SLOPE_STEP = 0.01


def predict_unit(model: CoefficientModel, unit, d_min_mm: float, *, tau: float, kappa: float,
                 rho: float, v: float, n: float = 0.7, numerics=None,
                 max_iter: int = 20) -> UnitPrediction:
    """The unit's f_n and ζ with the model's coefficients in place of CFD runs.

    ``unit`` a :class:`drillstring.cfd.unit.PipeUnitModel`; ``d_min_mm`` the joint's wall
    gap (the CFD's 2 mm floor applies through ``numerics.min_gap_mm``, default the geometry
    campaign's). The forcing amplitude of each part follows the paper's impulse as in
    :func:`drillstring.cfd.resonance.amplitudes`, iterated with the wet frequency.
    """
    from drillstring.cfd.geometry_campaign import CAMPAIGN_NUMERICS
    from drillstring.cfd.resonance import UnitSpec, amplitudes, potential_flow
    from drillstring.cfd.unit import measured_coefficient

    spec = UnitSpec("prediction", d_min_mm, tau, kappa, rho, v, unit=unit,
                    numerics=numerics or CAMPAIGN_NUMERICS, n=n)
    start = potential_flow(spec)
    frequency, amp = start.f_n, amplitudes(spec, start)

    def points(f: float, amp: dict) -> tuple[dict, dict]:
        out, info = {}, {}
        for part in ("body", "joint"):
            p = unit.part(part)
            a, b, e = p.outer_radius_m, unit.wellbore_radius_m, spec.eccentricity_m
            rows = []
            for freq in (f * (1 - SLOPE_STEP), f):
                c_m, c_v = model.section(a=a, b=b, e=e, amplitude=amp[part], frequency=freq,
                                         rho=rho, tau=tau, kappa=kappa, n=n, v=v)
                ref = rho * p.fluid_reference_mass_kg_m
                rows.append((freq, ref * c_m, ref * 2 * math.pi * freq * c_v))
            out[part] = measured_coefficient(rows)
            g = section_groups(a=a, b=b, e=e, amplitude=amp[part], frequency=f, rho=rho,
                               tau=tau, kappa=kappa, n=n, v=v)
            info[part] = {**g.factors(), "amplitude_m": amp[part],
                          "c_m": rows[-1][1] / (rho * p.fluid_reference_mass_kg_m),
                          "c_v": rows[-1][2] / (rho * p.fluid_reference_mass_kg_m
                                                * 2 * math.pi * f)}
        return out, info

    for _ in range(max_iter):
        fluid, info = points(frequency, amp)
        harmonic = unit.harmonic(fluid, rho)
        new_amp = amplitudes(spec, harmonic)
        done = abs(harmonic.f_n / frequency - 1) < 1e-6 and all(
            abs(new_amp[p] / amp[p] - 1) < 1e-6 for p in amp)
        frequency, amp = harmonic.f_n, new_amp
        if done:
            break
    else:
        raise SimulationError(f"predict_unit: no fixed point of the frequency in {max_iter} "
                              "iterations")
    fluid, info = points(frequency, amp)
    harmonic = unit.harmonic(fluid, rho)
    root = unit.decay_root(fluid, rho)
    return UnitPrediction(root.f_n, root.zeta, harmonic.f_n, harmonic.zeta, info)


def errors(predicted: np.ndarray, measured: np.ndarray) -> np.ndarray:
    """Relative errors predicted/measured − 1 (NaN where either is missing)."""
    predicted, measured = np.asarray(predicted, float), np.asarray(measured, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return predicted / measured - 1.0


def unit_table(model: CoefficientModel, unit, runs: pd.DataFrame, *, n: float = 0.7,
               progress: bool = False) -> pd.DataFrame:
    """The model's readings of ``unit`` at every run of ``runs`` (columns dmin mm, tau Pa,
    kappa Pa·sⁿ, rho kg/m³, v m/s; κ = 0 is the CFD's floor 1e-3 Pa·sⁿ): ζ and f_n in both
    readings and each part's C_m, C_v — the responses a case study fits its models to."""
    from tqdm.auto import tqdm

    from drillstring.cfd.rheology import KAPPA_FLOOR_PA_SN

    rows = []
    for r in tqdm(list(runs.itertuples(index=False)), desc="model readings", unit="run",
                  disable=not progress):
        kappa = max(float(r.kappa), KAPPA_FLOOR_PA_SN)
        p = predict_unit(model, unit, float(r.dmin), tau=float(r.tau), kappa=kappa,
                         rho=float(r.rho), v=float(r.v), n=n)
        row = {"dmin": r.dmin, "tau": r.tau, "kappa": r.kappa, "rho": r.rho, "v": r.v,
               "zeta": p.zeta, "f_n": p.f_n, "zeta_harmonic": p.zeta_harmonic,
               "f_n_harmonic": p.f_n_harmonic}
        for part, info in p.parts.items():
            row.update({f"{part}_c_m": info["c_m"], f"{part}_c_v": info["c_v"],
                        **{f"{part}_{k}": info[k] for k in NAMES}})
        rows.append(row)
    return pd.DataFrame(rows)
