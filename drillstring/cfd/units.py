"""The responses table of a campaign of pipe-unit runs, with every run's quality state.

A unit campaign (``campaign.json`` method ``"unit"``) has one folder per run of the run
sheet, ``cases/<case>/``, holding the run's ``unit.json`` (:mod:`drillstring.cfd.resonance`)
and its sub-cases. :func:`unit_responses` reads every ``unit.json`` into one row per run:

* the factors as the run sheet gives them (dmin mm, tau Pa, kappa Pa·sⁿ, rho kg/m³, v m/s)
  and ``dmin_simulated`` (mm, the joint's meshed gap);
* the unit's free-decay ζ (``zeta`` fraction, ``zeta_percent``; the paper's log-decrement
  ζ, NaN when overdamped) and ``f_n`` (Hz), the harmonic reading beside them
  (``zeta_harmonic``, ``f_n_harmonic``);
* the unit's modal values (φ(L/2) = 1): ``modal_stiffness`` N/m, ``modal_mass`` kg
  (structure + bore fluid), ``modal_added_mass`` kg, ``modal_damping`` N·s/m,
  ``mode_weight`` m (∫φ² dz); their uniform equivalent per length
  (:func:`drillstring.zeta_convention.uniform_equivalent`): ``added_mass_per_length`` kg/m,
  ``damping_per_length`` N·s/m², and ``element_damper`` N·s/m (= damping_per_length × the
  unit length: the damper a lumped element standing for the unit carries);
* per part (``body_``, ``joint_``): local gap (mm), forcing amplitude (mm), added mass
  (kg/m), damping (N·s/m²), C_m, C_v at f_n, and its mode weight ∫_part φ² dz (m);
* ``state`` (done / suspect / failed / pending, :mod:`drillstring.cfd.quality`),
  ``reasons``, ``flags``, ``iterations``, ``wall_s`` (solver time of all sub-cases, s),
  ``error``, ``trace`` (the unit.json, relative to the campaign folder).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from drillstring.cfd.quality import judge
from drillstring.cfd.resonance import PARTS, UNIT_FILE, read_unit, reanalyse
from drillstring.cfd.unit import Part, PipeUnitModel
from drillstring.zeta_convention import element_damper, uniform_equivalent

#: units of the columns :func:`unit_responses` adds to the factors
UNIT_COLUMNS = {
    "dmin_simulated": "mm", "zeta": "1 (fraction of critical)", "zeta_percent": "%",
    "f_n": "Hz", "zeta_harmonic": "1", "f_n_harmonic": "Hz", "modal_stiffness": "N/m",
    "modal_mass": "kg", "modal_added_mass": "kg", "modal_damping": "N·s/m", "mode_weight": "m",
    "added_mass_per_length": "kg/m", "damping_per_length": "N·s/m^2", "element_damper": "N·s/m",
    **{f"{p}_{k}": u for p in PARTS for k, u in (
        ("local_gap", "mm"), ("amplitude", "mm"), ("added_mass", "kg/m"),
        ("damping", "N·s/m^2"), ("c_m", "1"), ("c_v", "1"), ("weight", "m"))},
    "iterations": "1", "wall_s": "s",
}


def _unit_model(record: dict) -> PipeUnitModel:
    u = record["unit"]
    return PipeUnitModel(body=Part(**u["body"]), joint=Part(**u["joint"]), mass_kg=u["mass_kg"],
                         youngs_modulus_pa=u["youngs_modulus_pa"],
                         wellbore_radius_m=u["wellbore_radius_m"])


def unit_row(folder: Path) -> dict:
    """The responses of one unit run's folder (the columns of :data:`UNIT_COLUMNS` plus
    ``state``, ``reasons``, ``flags``, ``error``); ``state`` pending when it has not ended."""
    record = read_unit(folder)
    result = reanalyse(folder)
    if not result:
        return {"state": "pending", "reasons": "", "flags": "", "error": ""}
    unit = _unit_model(record)
    rho = float(record["factors"]["rho_kg_m3"])
    state, reasons = judge(result, unit.frequency_without_annulus_hz(rho))
    row = {"dmin_simulated": record.get("d_min_simulated_mm", math.nan), "state": state,
           "reasons": "; ".join(reasons) if state != "failed" else "",
           "flags": ";".join(result.get("flags") or ()), "error": result.get("error", ""),
           "iterations": len(result.get("iterations") or ()),
           "wall_s": float(result.get("wall_s") or 0.0)}
    if result.get("state") != "done":
        return row
    modal = result["modal"]
    eq = uniform_equivalent(modal["stiffness"], modal["structural_mass"], modal["added_mass"],
                            modal["damping"], modal["weight"])
    row.update({
        "zeta": result["zeta"], "zeta_percent": 100.0 * result["zeta"], "f_n": result["f_n"],
        "zeta_harmonic": result["zeta_harmonic"], "f_n_harmonic": result["f_n_harmonic"],
        "modal_stiffness": modal["stiffness"], "modal_mass": modal["structural_mass"],
        "modal_added_mass": modal["added_mass"], "modal_damping": modal["damping"],
        "mode_weight": modal["weight"], "added_mass_per_length": eq.added_mass_per_length,
        "damping_per_length": eq.damping_per_length,
        "element_damper": element_damper(eq.damping_per_length, unit.length_m)})
    for p in PARTS:
        part = result["parts"][p]
        row.update({f"{p}_local_gap": 1e3 * part["local_gap_m"],
                    f"{p}_amplitude": 1e3 * part["amplitude_m"],
                    f"{p}_added_mass": part["added_mass"], f"{p}_damping": part["damping"],
                    f"{p}_c_m": part["c_m"], f"{p}_c_v": part["c_v"],
                    f"{p}_weight": part["weight_m"]})
    return row


def unit_responses(folder: str | Path, runs: pd.DataFrame, factors: tuple[str, ...],
                   cases: str = "cases") -> pd.DataFrame:
    """One row per run of ``runs`` (columns run, case and the ``factors``) from the unit runs
    in ``folder/cases/<case>/`` (see the module docstring)."""
    folder = Path(folder)
    rows = []
    for rec in runs.to_dict("records"):
        case = folder / cases / rec["case"]
        row = {"run": rec["run"], "case": rec["case"], **{f: rec[f] for f in factors},
               "zeta": math.nan, "zeta_percent": math.nan, "f_n": math.nan}
        row.update(unit_row(case))
        row["trace"] = f"{cases}/{rec['case']}/{UNIT_FILE}"
        rows.append(row)
    table = pd.DataFrame(rows)
    table.attrs["units"] = dict(UNIT_COLUMNS)
    return table
