"""Validation by prediction: a pipe/hole combination no campaign run has seen.

The held-out combination (:data:`drillstring.cfd.geometry_campaign.HELD_OUT`, 5 in 19.50
lb/ft drill pipe with its 6⅝ in NC50 joint in an 8½ in hole) is run as the paper's
experiment — the unit at its own wet frequency, the CFD stage's resonance iteration
(:func:`drillstring.cfd.resonance.run_unit`) — over its own box of fluid and eccentricity
(:func:`design`: a 2^(5−2) fraction of d_min, τ₀, κ, ρ, v and the centre point, from
``rsm.design.factorial``), and predicted from the coefficient models alone
(:func:`drillstring.cfd.coefficients.predict_unit`). :func:`compare` gives the errors of the
unit's f_n and ζ run by run; the issue asks ζ within 10 % and f_n within 1 %.

Folder: ``runs.csv`` (the design in the case study's units), ``cases/runNNN/`` (one unit run
each: ``unit.json`` and its sub-cases), ``comparison.csv``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pandas as pd

from drillstring.cfd.geometry_campaign import (
    CAMPAIGN_NUMERICS,
    HELD_OUT,
    SHEET_UNITS,
    SLOW_START_PERIODS,
    unit_model,
)
from drillstring.errors import SimulationError

__all__ = ["design", "unit_spec", "run", "compare", "RUNS_FILE", "COMPARISON_FILE"]

RUNS_FILE = "runs.csv"
COMPARISON_FILE = "comparison.csv"
#: The held-out box: the case study's fluid box (κ from 0.01 Pa·sⁿ: the CFD cannot run the
#: near-ideal plastic of κ at its 1e-3 floor in a narrow gap, drillstring/docs/cfd.md) and
#: d_min over the joint's whole gap.
BOX = {"tau": (0.0, 10.0), "kappa": (0.01, 2.0), "rho": (800.0, 1500.0), "v": (0.0, 1.5)}


def design(seed: int = 21) -> pd.DataFrame:
    """The held-out runs: a 2^(5−2) fractional factorial of d_min (joint gap, mm), τ₀, κ, ρ,
    v plus its centre point, in the case study's units."""
    from rsm import Factor
    from rsm.design.factorial import factorial

    gap_mm = unit_model(*HELD_OUT).concentric_gap_m * 1e3
    factors = [Factor("dmin", 0.0, round(gap_mm, 3), "mm")] + [
        Factor(name, lo, hi, SHEET_UNITS[name]) for name, (lo, hi) in BOX.items()]
    d = factorial(factors, fraction="III", center=1, seed=seed)
    frame = pd.DataFrame(d.actual, columns=[f.name for f in factors])
    frame.insert(0, "run", range(1, len(frame) + 1))
    frame.insert(1, "case", [f"run{r:03d}" for r in frame["run"]])
    return frame


def unit_spec(row) -> object:
    """The unit run of a design row (:class:`drillstring.cfd.resonance.UnitSpec`)."""
    from drillstring.cfd.resonance import UnitSpec

    slow = row.tau > 0 or row.v > 0
    numerics = replace(CAMPAIGN_NUMERICS,
                       periods=SLOW_START_PERIODS if slow else CAMPAIGN_NUMERICS.periods)
    return UnitSpec(row.case, float(row.dmin), float(row.tau), float(row.kappa),
                    float(row.rho), float(row.v), unit=unit_model(*HELD_OUT), numerics=numerics)


def run(folder: str | Path, *, timeout_s: float | None = 3600.0, progress: bool = True) -> Path:
    """Run (or resume) every held-out unit run in ``folder`` (written on the first call)."""
    from tqdm.auto import tqdm

    from drillstring.cfd.resonance import read_unit, run_unit
    from rsm.fileio import write_text_atomic

    folder = Path(folder)
    if not (folder / RUNS_FILE).is_file():
        folder.mkdir(parents=True, exist_ok=True)
        write_text_atomic(folder / RUNS_FILE, design().to_csv(index=False), force=True)
    runs = pd.read_csv(folder / RUNS_FILE)
    for row in tqdm(list(runs.itertuples(index=False)), desc="held-out units", unit="unit",
                    disable=not progress):
        case = folder / "cases" / row.case
        if read_unit(case).get("result", {}).get("state") in ("done", "failed"):
            continue
        run_unit(case, unit_spec(row), timeout_s=timeout_s)
    return folder


def _judge(record: dict, result: dict, unit) -> tuple[str, str]:
    from drillstring.cfd.quality import judge

    if not result:
        return "pending", ""
    state, reasons = judge(result, unit.frequency_without_annulus_hz(record["factors"]
                                                                     ["rho_kg_m3"]))
    return state, "; ".join(reasons)


def compare(folder: str | Path, model, *, write: bool = True) -> pd.DataFrame:
    """Measured (CFD) against predicted (model) f_n and ζ of every held-out run.

    The CFD's readings are those of the current analysis of each unit's force histories
    (:func:`drillstring.cfd.resonance.reanalyse`), not the ones recorded when it ran.
    Columns: the run and its factors, ``state`` and ``reasons`` (quality gates), the CFD's
    ``f_n``, ``zeta`` (free-decay root; NaN when overdamped), ``f_n_harmonic``,
    ``zeta_harmonic``, the same predicted (``*_pred``) and the relative errors
    ``err_f_n``, ``err_zeta`` (free-decay readings where both have one and the CFD's has its
    frequency slope from two forcings at one amplitude, ``slope_partner``; else the harmonic
    readings: an overdamped unit has no log decrement), ``reading``, and the harmonic
    readings' errors ``err_f_n_harmonic``, ``err_zeta_harmonic`` of every judged run (the
    reading every unit has: a heavily damped unit's free-decay root rests on the slope of
    H(ω), which the CFD takes between its last two iterations' frequencies).
    """
    from drillstring.cfd.coefficients import errors, predict_unit
    from drillstring.cfd.resonance import read_unit, reanalyse, used_iterations

    folder = Path(folder)
    if not (folder / RUNS_FILE).is_file():
        raise SimulationError(f"{folder}: no held-out runs; run `drillrsm cfd coefficients` "
                              "first")
    unit = unit_model(*HELD_OUT)
    rows = []
    for row in pd.read_csv(folder / RUNS_FILE).itertuples(index=False):
        record = read_unit(folder / "cases" / row.case)
        res = reanalyse(folder / "cases" / row.case)   # the current analysis of its forces
        state, reasons = _judge(record, res, unit)
        out = {"run": row.run, "case": row.case, **{k: getattr(row, k) for k in
                                                     ("dmin", "tau", "kappa", "rho", "v")},
               "state": state, "reasons": reasons,
               **{k: res.get(k, math.nan) for k in ("f_n", "zeta", "f_n_harmonic",
                                                    "zeta_harmonic", "wall_s")}}
        if state in ("done", "suspect"):
            p = predict_unit(model, unit, float(row.dmin), tau=float(row.tau),
                             kappa=float(row.kappa), rho=float(row.rho), v=float(row.v))
            out.update(f_n_pred=p.f_n, zeta_pred=p.zeta, f_n_harmonic_pred=p.f_n_harmonic,
                       zeta_harmonic_pred=p.zeta_harmonic)
            # the CFD's free-decay root needs the frequency slope of two forcings at one
            # amplitude; without that pair it takes the coefficients as frequency-independent
            # while the model's root takes its own slope: then the harmonic readings compare
            out["slope_partner"] = len(used_iterations(res["iterations"])) > 1
            decay = out["slope_partner"] and all(math.isfinite(x) for x in (out["zeta"],
                                                                             p.zeta))
            key = "" if decay else "_harmonic"
            out["reading"] = "free decay" if decay else "harmonic"
            out["err_f_n"] = float(errors(p.f_n if decay else p.f_n_harmonic,
                                          out[f"f_n{key}"]))
            out["err_zeta"] = float(errors(p.zeta if decay else p.zeta_harmonic,
                                           out[f"zeta{key}"]))
            out["err_f_n_harmonic"] = float(errors(p.f_n_harmonic, out["f_n_harmonic"]))
            out["err_zeta_harmonic"] = float(errors(p.zeta_harmonic, out["zeta_harmonic"]))
        rows.append(out)
    table = pd.DataFrame(rows)
    if write:
        from rsm.fileio import write_text_atomic

        write_text_atomic(folder / COMPARISON_FILE, table.to_csv(index=False), force=True)
    return table
