"""The geometry campaign: sections of API pipe, tool joints and collars in API holes.

The paper's further work asks for "a series of simulations for different diameters" so
that its 3½-in model can be carried to other pipe without new FSI runs. The campaign runs
the 2-D forced section of the CFD stage (:mod:`drillstring.cfd.case`) for pipe bodies,
tool joints and drill collars of the catalogue (:mod:`drillstring.geometry`) in the holes
they are drilled with, over a box of drilling fluids and eccentricities, and measures each
section's C_m and C_v. The design is made over the dimensionless box
(:data:`drillstring.cfd.groups.FACTORS`) by ``rsm.design.optimal_design`` (I-optimal for a
cubic model) among realisable candidates: every candidate is one part of one catalogue
unit in one hole at one d_min and one fluid, forced as the unit's own experiment forces it —
at the unit's potential-flow wet frequency and at the amplitude the paper's mid-span
impulse gives that part (:func:`drillstring.cfd.resonance.potential_flow`,
:func:`~drillstring.cfd.resonance.amplitudes`). Nuisance quantities (frequency, amplitude,
density, axial velocity) vary with the realisation, so the fit's residuals test whether the
groups collapse them.

One pipe/hole combination, :data:`HELD_OUT` (5 in 19.50 lb/ft NC50 drill pipe in an 8½ in
hole, the commonest pairing), never enters the campaign: it is the validation by
prediction (:mod:`drillstring.cfd.heldout`).

Folder: a campaign folder of the CFD stage (``campaign.json``, ``runs.csv`` with the
groups, the realisation and d_min, τ, κ, ρ, v in the case study's units,
``cases/<case>/``), so ``drillrsm cfd run|status|collect`` work on it.

Examples
--------
>>> [f"{u} in {h}" for u, h in TRAINING][:2]
['2.875in-10.40-NC31 in 6', '3.5in-13.30-NC38 in 7.875']
>>> unit_model("DC-8x2.8125-NC56", "12.25").joint.outer_radius_m   # a collar is uniform
0.1016
"""

from __future__ import annotations

import functools
import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.cfd.case import Numerics
from drillstring.cfd.groups import FACTORS, section_groups
from drillstring.cfd.unit import Part, PipeUnitModel
from drillstring.errors import SimulationError
from drillstring.geometry import HOLES, PAPER_WELLBORE, Wellbore, pipe_unit

__all__ = ["TRAINING", "HELD_OUT", "FluidBox", "CAMPAIGN_NUMERICS", "unit_model", "wellbore",
           "candidates", "choose", "newtonian_checks", "write_campaign"]

#: Pipe/hole combinations of the campaign: (catalogue unit, hole name); "7.875" for the
#: 3½ in unit is the paper's r_w = 0.1 m (7.874 in).
TRAINING = (("2.875in-10.40-NC31", "6"), ("3.5in-13.30-NC38", "7.875"),
            ("4in-14.00-NC40", "6.75"), ("4.5in-16.60-NC46", "8.5"),
            ("5.5in-21.90-FH", "9.875"), ("6.625in-25.20-FH", "12.25"),
            ("5in-19.50-NC50", "12.25"), ("5in-HWDP-NC50", "9.875"),
            ("DC-4.75x2-NC35", "6"), ("DC-6.5x2.25-NC46", "8.5"),
            ("DC-8x2.8125-NC56", "12.25"))
#: The pipe/hole combination kept out of the campaign for the validation by prediction.
HELD_OUT = ("5in-19.50-NC50", "8.5")
#: The campaign's numerics: the pipe-unit gate's (mesh level 0 with 96 cells around, 200
#: steps per period; drillstring/docs/cfd.md), 3 periods (6 with a yield stress or an axial
#: flow, whose start-up outlasts the first period), the last two fitted; 2 mm gap floor.
CAMPAIGN_NUMERICS = Numerics(mesh_level=0, steps_per_period=200, periods=3.0, min_gap_mm=2.0,
                             cells_around=96)
#: Periods of a case with a yield stress or an axial flow.
SLOW_START_PERIODS = 6.0
#: The case-study run sheet's units of d_min, τ, κ, ρ, v (runs.csv keeps them).
SHEET_UNITS = {"dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"}


def hole_name(hole) -> str:
    """A hole's catalogue name from its name or its size in inches (6.0 → "6")."""
    return f"{float(hole):g}"


def wellbore(hole: str) -> Wellbore:
    """The hole called ``hole``; "7.875" is the paper's 0.1 m wellbore."""
    hole = hole_name(hole)
    if hole == "7.875":
        return PAPER_WELLBORE
    try:
        return HOLES[hole]
    except KeyError:
        raise SimulationError(f"hole {hole!r} is not in the catalogue; known: "
                              f"{sorted(HOLES)}") from None


def unit_model(unit: str, hole: str) -> PipeUnitModel:
    """The clamped–clamped unit of catalogue unit ``unit`` in ``hole``; a drill collar has no
    upset, so its mid-span "joint" is a stretch of its own body (a uniform unit)."""
    u, w = pipe_unit(unit), wellbore(hole)
    if u.tool_joint is not None:
        return PipeUnitModel.from_geometry(u, w)
    body, joint_length = u.body, 0.4699
    return PipeUnitModel(
        body=Part("body", body.outer_radius_m, body.inner_radius_m, u.length_m - joint_length),
        joint=Part("joint", body.outer_radius_m, body.inner_radius_m, joint_length),
        mass_kg=u.mass_kg, youngs_modulus_pa=u.youngs_modulus_pa, wellbore_radius_m=w.radius_m)


@dataclass(frozen=True)
class FluidBox:
    """The drilling fluids of the campaign (the case study's box, paper §2.1.1): τ₀ in
    [0, tau] Pa (zero with probability ``p_no_yield``), κ log-uniform in kappa Pa·sⁿ, n,
    ρ on ``rho_levels`` kg/m³ levels, v in [0, v] m/s (zero with probability
    ``p_no_flow``); d_min at the wall with probability ``p_wall``, else on ``dmin_levels``
    fractions of the concentric gap (levels keep the units' eigen-solves few)."""

    tau: tuple[float, float] = (0.0, 10.0)
    kappa: tuple[float, float] = (1.0e-3, 2.0)
    rho_levels: tuple[float, ...] = (800.0, 1033.0, 1267.0, 1500.0)
    v: tuple[float, float] = (0.0, 1.5)
    n: float = 0.7
    p_no_yield: float = 0.3
    p_no_flow: float = 0.4
    p_wall: float = 0.25
    dmin_levels: tuple[float, ...] = (0.1, 0.3, 0.5, 0.7, 0.85, 1.0)

    def sample(self, rng: np.random.Generator) -> dict[str, float]:
        tau = 0.0 if rng.random() < self.p_no_yield else rng.uniform(*self.tau)
        kappa = math.exp(rng.uniform(*np.log(self.kappa)))
        v = 0.0 if rng.random() < self.p_no_flow else rng.uniform(*self.v)
        return {"tau": tau, "kappa": kappa, "rho": float(rng.choice(self.rho_levels)), "v": v,
                "n": self.n}


@functools.lru_cache(maxsize=4096)
def _first_forcing(combo: tuple[str, str], d_min_mm: float, rho: float):
    """The unit's potential-flow wet frequency and the impulse amplitude of each part (both
    depend on the geometry, d_min and ρ only)."""
    from drillstring.cfd.resonance import UnitSpec, amplitudes, potential_flow

    spec = UnitSpec("c", d_min_mm, 0.0, 1.0, rho, 0.0, unit=unit_model(*combo),
                    numerics=CAMPAIGN_NUMERICS)
    start = potential_flow(spec)
    return spec, start, amplitudes(spec, start)


def _realise(combo: tuple[str, str], d_min_mm: float, fluid: dict) -> list[dict]:
    """The candidate sections of one unit run: its parts at the unit's first forcing."""
    spec, start, amp = _first_forcing(combo, d_min_mm, fluid["rho"])
    unit = spec.unit
    collar = pipe_unit(combo[0]).tool_joint is None
    rows = []
    for part in ("body",) if collar else ("body", "joint"):
        p = unit.part(part)
        a, b, e = p.outer_radius_m, unit.wellbore_radius_m, spec.eccentricity_m
        g = section_groups(a=a, b=b, e=e, amplitude=amp[part], frequency=start.f_n,
                           rho=fluid["rho"], tau=fluid["tau"], kappa=fluid["kappa"],
                           n=fluid["n"], v=fluid["v"])
        rows.append({"unit": combo[0], "hole": combo[1], "part": part,
                     "dmin": spec.local_gap_m(part) * 1e3, "unit_dmin": d_min_mm,
                     "a": a, "b": b, "e": e, "frequency": start.f_n,
                     "amplitude": amp[part], **fluid, **g.as_dict()})
    return rows


def candidates(n_per_combo: int = 60, *, seed: int = 2021, fluid: FluidBox | None = None,
               combos: tuple = TRAINING) -> pd.DataFrame:
    """Realisable candidate sections: ``n_per_combo`` unit runs per combination, each at a
    d_min (the joint's; a quarter at the wall) and fluid of ``fluid``; one row per
    part with its groups (:func:`drillstring.cfd.groups.section_groups`)."""
    fluid = fluid or FluidBox()
    rng = np.random.default_rng(seed)
    rows = []
    for combo in combos:
        gap_mm = unit_model(*combo).concentric_gap_m * 1e3
        for _ in range(n_per_combo):
            d_min = 0.0 if rng.random() < fluid.p_wall else gap_mm * float(
                rng.choice(fluid.dmin_levels))
            rows += _realise(combo, d_min, fluid.sample(rng))
    return pd.DataFrame(rows)


def design_factors(table: pd.DataFrame):
    """The design's factors: the groups' box over ``table`` (rsm Factors, unit "1")."""
    from rsm import Factor

    return [Factor(name, float(table[name].min()), float(table[name].max()), unit)
            for name, unit, _ in FACTORS]


def choose(table: pd.DataFrame, n_runs: int, *, model: str = "cubic",
           seed: int = 2021) -> pd.DataFrame:
    """The I-optimal ``n_runs`` of ``table``'s candidates for ``model`` over the groups
    (``rsm.design.optimal_design`` with candidates); returns the chosen rows."""
    from rsm.design.optimal import optimal_design

    names = [name for name, _, _ in FACTORS]
    design = optimal_design(design_factors(table), model, n_runs, criterion="I",
                            candidates=table[names].reset_index(drop=True), seed=seed,
                            randomize=False)
    chosen = np.asarray(design.actual, dtype=float)
    pool = table[names].to_numpy()
    index = [int(np.argmin(np.abs(pool - row).sum(axis=1))) for row in chosen]
    if len(set(index)) != len(index):
        raise SimulationError("choose: the optimal design repeats a candidate; give more "
                              "candidates or fewer runs")
    return table.iloc[index].reset_index(drop=True)


def newtonian_checks(combos: tuple = TRAINING, viscosities: tuple = (0.02, 0.5)) -> pd.DataFrame:
    """Newtonian sections (τ₀ = 0, n = 1, κ = μ Pa·s, ρ = 1000, no axial flow) of the body of
    every fourth combination and of the 3½ in joint, concentric and at a quarter of the gap:
    the collapse onto the exact theory (Chen et al. 1976; eccentric: two-centre solution)."""
    rows = []
    picks = [(combos[i], "body") for i in range(0, len(combos), 4)] + [(combos[1], "joint")]
    for combo, part in picks:
        gap = unit_model(*combo).concentric_gap_m * 1e3
        for mu in viscosities:
            for d_min in (gap, 0.75 * gap):
                fluid = {"tau": 0.0, "kappa": mu, "rho": 1000.0, "v": 0.0, "n": 1.0}
                rows += [r for r in _realise(combo, d_min, fluid) if r["part"] == part]
    return pd.DataFrame(rows)


def base_periods(row) -> float:
    """Periods of a campaign run: 3, or 6 with a yield stress or an axial flow."""
    return SLOW_START_PERIODS if row.tau > 0 or row.v > 0 else CAMPAIGN_NUMERICS.periods


def run_periods(row) -> float:
    """Periods of a run: its base periods times 2^extension (:func:`extensions`)."""
    extension = getattr(row, "extension", 0)
    extension = 0 if extension is None or not math.isfinite(extension) else int(extension)
    return base_periods(row) * 2 ** extension


def extensions(table: pd.DataFrame, *, max_extensions: int = 2) -> pd.DataFrame:
    """New runs for the finished runs whose force is not periodic yet: the same section run
    over twice the periods (the fit always takes the last two), at most ``max_extensions``
    times — the pipe-unit runs' rule (:mod:`drillstring.cfd.resonance`). ``table`` is the
    campaign's responses (:func:`drillstring.cfd.coefficient_pipeline.responses`); a run
    whose extension exists already is skipped."""
    key = ["unit", "hole", "part", "unit_dmin", "tau", "kappa", "rho", "v", "n"]
    ext = table["extension"].fillna(0).astype(int) if "extension" in table else \
        pd.Series(0, index=table.index)
    have = {tuple(r) for r in table.assign(extension=ext)[key + ["extension"]].itertuples(
        index=False)}
    rows = []
    for i, r in table.iterrows():
        flags = str(r.get("flags") or "")
        if r["state"] != "done" or "not-periodic" not in flags or ext[i] >= max_extensions:
            continue
        nxt = (*(r[k] for k in key), ext[i] + 1)
        if nxt not in have:
            rows.append({**{c: r[c] for c in EXTENSION_COLUMNS if c in r},
                         "extension": ext[i] + 1})
    return pd.DataFrame(rows)


def _case(row, run_id: str):
    from drillstring.cfd.case import CaseSpec
    from drillstring.cfd.resonance import UnitSpec

    unit = unit_model(row.unit, row.hole)
    spec = UnitSpec(run_id, row.unit_dmin, row.tau, row.kappa, row.rho, row.v, unit=unit,
                    numerics=CAMPAIGN_NUMERICS, n=row.n)
    numerics = Numerics(**{**asdict(CAMPAIGN_NUMERICS), "frequency_hz": float(row.frequency),
                           "amplitude_m": float(row.amplitude), "min_gap_mm": 0.1,
                           "periods": run_periods(row)})
    return CaseSpec(run_id, spec.local_gap_m(row.part), row.tau, row.kappa, row.rho, row.v,
                    section=spec.section(row.part), method="forced", numerics=numerics, n=row.n)


def write_campaign(rows: pd.DataFrame, out: str | Path, *, force: bool = False) -> Path:
    """Write (or extend) the campaign folder ``out`` with one forced case per row.

    Rows already in the folder (same realisation) keep their case and result; new rows are
    appended as new runs, so a campaign grows without losing what is done.
    """
    from drillstring.cfd.case import write_case
    from drillstring.cfd.folder import CAMPAIGN_FILE, CASES, RUNS_FILE
    from rsm.design.runsheet import RunSheet
    from rsm.fileio import write_text_atomic

    out = Path(out)
    key = ["unit", "hole", "part", "unit_dmin", "tau", "kappa", "rho", "v", "n", "role",
           "extension"]
    old = pd.DataFrame()
    if (out / RUNS_FILE).is_file():
        old = RunSheet.read(out / RUNS_FILE).frame
        old["hole"] = [hole_name(h) for h in old["hole"]]   # CSV reads "6" back as 6.0
    elif out.exists() and any(p.name != CANDIDATES_FILE for p in out.iterdir()) and not force:
        raise SimulationError(f"{out} exists and is not a geometry campaign; choose another "
                              "folder or pass force")
    new = rows.copy()
    new["hole"] = [hole_name(h) for h in new["hole"]]
    new["extension"] = new["extension"].fillna(0).astype(int) if "extension" in new else 0
    if len(old):
        old["extension"] = old["extension"].fillna(0).astype(int) if "extension" in old else 0
        merged = new.merge(old[key], on=key, how="left", indicator=True)
        new = new[(merged["_merge"] == "left_only").to_numpy()]
    start = len(old)
    new = new.reset_index(drop=True)
    new.insert(0, "run", range(start + 1, start + 1 + len(new)))
    new.insert(1, "case", [f"run{r:03d}" for r in new["run"]])
    new = new.rename(columns={"dmin": "dmin_part"})
    new["dmin"] = new["dmin_part"]
    new["trace"] = [f"cases/{c}/postProcessing/forces/0/force.dat" for c in new["case"]]
    for row in new.itertuples(index=False):
        write_case(_case(row, row.case), out / CASES / row.case, force=True)
    table = pd.concat([old, new], ignore_index=True) if len(old) else new
    units = {**SHEET_UNITS, "a": "m", "b": "m", "e": "m", "frequency": "Hz",
             "amplitude": "m", "unit_dmin": "mm", "dmin_part": "mm", "n": "1",
             **{name: unit for name, unit, _ in FACTORS}}
    RunSheet.from_frame(table, units={k: v for k, v in units.items() if k in table}).write(
        out / RUNS_FILE, force=True)
    record = {"format": "drillrsm.cfd-campaign/1", "method": "forced", "kind": "geometry",
              "numerics": asdict(CAMPAIGN_NUMERICS), "slow_start_periods": SLOW_START_PERIODS,
              "held_out": list(HELD_OUT), "training": [list(c) for c in TRAINING],
              "n_cases": len(table), "units": units, "run_sheet": RUNS_FILE,
              "written": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    write_text_atomic(out / CAMPAIGN_FILE, json.dumps(record, indent=2) + "\n", force=True)
    return out


#: The columns of a run that its extension copies (the realisation and its groups).
EXTENSION_COLUMNS = ("unit", "hole", "part", "dmin", "unit_dmin", "a", "b", "e", "frequency",
                     "amplitude", "tau", "kappa", "rho", "v", "n", "radius_ratio",
                     "eccentricity", "stokes", "plastic", "shear_rate", "viscosity",
                     "log_gap", "log_stokes", "role")
#: Files of a geometry campaign's folder written by :func:`prepare`.
CANDIDATES_FILE = "candidates.csv"


def prepare(out: str | Path, *, n_runs: int = 52, n_per_combo: int = 60,
            seed: int = 2021) -> Path:
    """Write the campaign folder once: candidates, the I-optimal choice and the Newtonian
    checks (:func:`newtonian_checks`) as cases. A folder already written is left as it is
    (the campaign resumes), so the one command can be run again."""
    from drillstring.cfd.folder import RUNS_FILE
    from rsm.fileio import write_text_atomic

    out = Path(out)
    if (out / RUNS_FILE).is_file():
        return out
    if (out / CANDIDATES_FILE).is_file():      # written by an interrupted first call
        table = pd.read_csv(out / CANDIDATES_FILE, dtype={"hole": str, "unit": str})
    else:
        table = candidates(n_per_combo, seed=seed)
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / CANDIDATES_FILE, table.to_csv(index=False), force=True)
    chosen = choose(table, n_runs, seed=seed).assign(role="design")
    checks = newtonian_checks().assign(role="newtonian-check")
    return write_campaign(pd.concat([chosen, checks], ignore_index=True), out)
