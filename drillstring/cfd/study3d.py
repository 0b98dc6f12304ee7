"""The strip model checked in 3-D (issue 20): segment runs, strip sections, convergence, unit ζ.

For each :data:`CASES` entry (fluid, joint gap) and mesh (cross-section level,
axial level) the study runs

* the 3-D segment (:class:`~drillstring.cfd.case3d.SegmentCase`, the joint with
  its tapers and :data:`PROFILE`'s pipe body on both sides), and
* the strip model's 2-D sections at :data:`SLAB_FRACTIONS` of the way from the
  body to the joint radius, on the same cross-section mesh (one-layer slabs of
  the same generator), at the same time step, forcing and amplitude,

one OpenFOAM process at a time, and compares the segment's added mass and
damping with the strip integral of the sections (and, concentric Newtonian,
with the exact theory's strip integral). The forcing frequency is the unit's
potential-flow wet first-mode frequency (:func:`segment.unit_wet_frequency_hz`),
the amplitude the campaign's 0.5 mm. Finished case folders whose ``case.json``
is unchanged are re-analysed, not rerun, so the command resumes::

    nice -n 10 drillrsm cfd segment-study --workdir /scratch/cfd3d \\
        --out results/ --cases gap2-newtonian --meshes 0:0 1:0

``--out`` receives ``segment-study.csv`` (one row per case and mesh),
``layers-<case>-L<l>A<a>.csv`` (force per length along the segment, 3-D and
strip) and ``segment-study.md`` (the results table).
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.cfd.case import Numerics, read_record
from drillstring.cfd.case3d import CAMPAIGN_NUMERICS, SegmentCase, case_files, write_case
from drillstring.cfd.convergence import richardson
from drillstring.cfd.mesh import LEVELS
from drillstring.cfd.mesh3d import AXIAL_LEVELS, JointProfile
from drillstring.cfd.section import paper_pipe_unit
from drillstring.cfd.segment import (
    StripCoefficients,
    analyze_segment,
    strip_prediction,
    unit_wet_frequency_hz,
    unit_zeta_change,
)
from drillstring.cfd.segment_figures import (
    axial_flux,
    cut_plane_figure,
    force_profile_figure,
    quarter_period_times,
)
from drillstring.errors import SimulationError
from rsm.fileio import write_text_atomic

#: The paper's unit (drillstring.geometry): 3½ in 13.30 lb/ft body, r = 44.45 mm; NC38 joint,
#: r = 63.5 mm, 18½ in long (pin tong 8 in + box tong 10½ in, API Spec 5DP via GOST 32696);
#: tapers 35° on the pin side and 18° (the box's elevator shoulder); 0.4 m of body each side
#: (six decay lengths of the slowest 3-D pressure mode of the body's annulus, 71 mm).
PROFILE = JointProfile(body_radius_m=0.04445, joint_radius_m=0.0635, joint_length_m=0.4699,
                       pin_taper_deg=35.0, box_taper_deg=18.0, body_length_m=0.4)
#: Length of the clamped–clamped unit, m (reference model's element).
UNIT_LENGTH_M = 9.32
#: Strip sections between body (0) and joint (1) radius; denser near the joint, where the
#: narrow gap makes the damping rise steeply with the radius.
SLAB_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 0.875, 0.95, 1.0)


@dataclass(frozen=True)
class Fluid:
    """τ₀ (Pa), κ (Pa·sⁿ), ρ (kg/m³), n; τ₀ = 0 and n = 1 is Newtonian with μ = κ (Pa·s)."""

    tau_pa: float
    kappa_pa_sn: float
    rho_kg_m3: float
    n: float

    @property
    def newtonian_nu(self) -> float | None:
        """Kinematic viscosity (m²/s) when Newtonian, else None."""
        return self.kappa_pa_sn / self.rho_kg_m3 if self.tau_pa == 0 and self.n == 1 else None


#: ν = 1e-4 m²/s (the 2-D validation's "heavy" fluid: mesh-converged at level 0 in 2-D) and the
#: case study's centre-point mud (τ₀ 5 Pa, κ 1 Pa·s^0.7, ρ 1150 kg/m³).
FLUIDS = {"newtonian": Fluid(0.0, 0.1, 1000.0, 1.0), "hb": Fluid(5.0, 1.0, 1150.0, 0.7)}
FLUID_LABELS = {"newtonian": "Newtonian ν = 1e-4 m²/s",
                "hb": "Herschel–Bulkley τ₀ 5 Pa, κ 1 Pa·s^0.7, ρ 1150"}


@dataclass(frozen=True)
class StudyCase:
    name: str
    fluid: str
    joint_gap_mm: float | None


CASES = (StudyCase("concentric-newtonian", "newtonian", None),
         StudyCase("gap2-newtonian", "newtonian", 2.0),
         StudyCase("gap2-hb", "hb", 2.0))
#: (cross-section level, axial level) run by default, cheapest first.
MESHES = ((0, 0), (1, 0), (0, 1), (0, 2))


def _numerics(case: StudyCase, level: int) -> Numerics:
    fluid = FLUIDS[case.fluid]
    section = paper_pipe_unit()
    b, rj = section.wellbore_radius_m, PROFILE.joint_radius_m
    e = 0.0 if case.joint_gap_mm is None else b - rj - case.joint_gap_mm * 1e-3
    freq = unit_wet_frequency_hz(PROFILE, section, fluid.rho_kg_m3, e, UNIT_LENGTH_M)
    return replace(CAMPAIGN_NUMERICS, mesh_level=level, frequency_hz=round(freq, 6))


def segment_case(case: StudyCase, level: int, axial_level: int) -> SegmentCase:
    f = FLUIDS[case.fluid]
    return SegmentCase(f"{case.name}-L{level}A{axial_level}", PROFILE, case.joint_gap_mm,
                       f.tau_pa, f.kappa_pa_sn, f.rho_kg_m3, f.n,
                       numerics=_numerics(case, level), axial_level=axial_level)


def slab_radii() -> list[float]:
    rb, rj = PROFILE.body_radius_m, PROFILE.joint_radius_m
    return [rb + s * (rj - rb) for s in SLAB_FRACTIONS]


def slab_case(case: StudyCase, level: int, radius: float) -> SegmentCase:
    f = FLUIDS[case.fluid]
    return SegmentCase(f"{case.name}-L{level}-r{radius * 1e3:.2f}mm", PROFILE, case.joint_gap_mm,
                       f.tau_pa, f.kappa_pa_sn, f.rho_kg_m3, f.n,
                       numerics=_numerics(case, level), slab_radius_m=radius)


def _is_done(folder: Path, case: SegmentCase) -> bool:
    """Finished, and every file the case would write now is unchanged (the mesh by the
    SHA-256 that case.json records), so it is reused, not rerun."""
    from drillstring.cfd.runner import read_status

    status = read_status(folder)
    if not status or status.get("state") != "done":
        return False
    for rel, text in case_files(case).items():
        if rel.startswith("mesh/"):
            continue
        try:
            if (folder / rel).read_text(encoding="utf-8") != text:
                return False
        except OSError:
            return False
    return True


def ensure_run(case: SegmentCase, folder: Path, progress=print) -> dict:
    """Run ``case`` in ``folder`` unless it is already done there; return its status."""
    from drillstring.cfd.runner import read_status, run_case

    if not _is_done(folder, case):
        progress(f"{case.run_id}: running ({case.mesh().n_cells} cells) in {folder}")
        write_case(case, folder, force=True)
        outcome = run_case(folder)
        if not outcome.ok:
            raise SimulationError(f"{case.run_id}: {outcome.reason} — see {folder}/log.*")
    return read_status(folder) or {}


def solver_cpu_s(folder: Path) -> float | None:
    """pimpleFoam's own CPU time (its last ``ExecutionTime``), s; the wall time on a shared
    machine depends on the load, this does not."""
    try:
        text = (folder / "log.pimpleFoam").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None
    found = re.findall(r"^ExecutionTime = (\S+) s", text, re.M)
    return float(found[-1]) if found else None


_CHECKS = {"non_orthogonality_max_deg": r"Mesh non-orthogonality Max: (\S+)",
           "skewness_max": r"Max skewness = (\S+)",
           "aspect_ratio_max": r"Max aspect ratio[ :=]+(\S+)"}


def check_mesh_numbers(folder: Path) -> dict:
    """Max non-orthogonality (°), skewness and aspect ratio from the case's ``log.checkMesh``."""
    try:
        text = (folder / "log.checkMesh").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return {}
    out = {}
    for key, pattern in _CHECKS.items():
        found = re.findall(pattern, text)
        out[key] = float(found[-1].rstrip(",.")) if found else None
    out["check_mesh_ok"] = "Mesh OK." in text
    return out


def axial_escape(folder: Path, rec: dict) -> dict:
    """How much of the fluid the joint pushes aside leaves axially instead of around the pipe.

    At the instant of peak velocity towards the narrow gap, the pipe pushes
    2·r_joint·L_joint·Aω (m³/s) across its own mid-plane over the joint's length;
    ``axial_escape_pct`` is the largest axial flux through the half ahead of the pipe
    (x above its axis; the narrow-gap side when eccentric)
    within 3 cm of either joint end, summed over both ends, as a share of that;
    ``axial_w_max_ratio`` the largest axial velocity there over Aω.
    """
    q = axial_flux(folder, quarter_period_times(folder)[1])
    bounds = PROFILE.zone_bounds["joint"]
    amp_vel = rec["motion"]["amplitude_m"] * rec["motion"]["omega_rad_s"]
    escape, w_max = 0.0, 0.0
    for end in bounds:
        near = q[(q.z_m - end).abs() < 0.03]
        escape += float(near.q_narrow_m3_s.abs().max())
        w_max = max(w_max, float(near.w_max_m_s.max()))
    pushed = 2 * PROFILE.joint_radius_m * PROFILE.joint_length_m * amp_vel
    return {"axial_escape_pct": 100 * escape / pushed, "axial_w_max_ratio": w_max / amp_vel}


def slab_strip(case: StudyCase, level: int, workdir: Path, progress=print) -> StripCoefficients:
    """Run (or reuse) the strip sections of ``case`` at ``level``; their coefficients."""
    from drillstring.cfd.forced import analyze_forced_file

    radii, masses, damps = [], [], []
    for radius in slab_radii():
        sc = slab_case(case, level, radius)
        folder = workdir / "strip" / sc.run_id
        ensure_run(sc, folder, progress)
        rec = read_record(folder)
        res = analyze_forced_file(folder / rec["outputs"]["pipe"],
                                  amplitude=rec["motion"]["amplitude_m"],
                                  frequency=rec["frequency_hz"], section=sc.joint_section,
                                  density=sc.rho_kg_m3)
        factor = rec["symmetry_factor"]
        radii.append(radius)
        masses.append(factor * res.added_mass)
        damps.append(factor * res.damping)
    return StripCoefficients(tuple(radii), tuple(masses), tuple(damps),
                             source=f"2-D sections, level {level}")


def evaluate(case: StudyCase, level: int, axial_level: int, workdir: Path, out: Path,
             progress=print) -> dict:
    """Run (or reuse) one segment and its strip sections; compare; write its layer table."""
    seg = segment_case(case, level, axial_level)
    strip = slab_strip(case, level, workdir, progress)
    folder = workdir / "segment" / seg.run_id
    status = ensure_run(seg, folder, progress)
    res = analyze_segment(folder)
    rec = read_record(folder)
    layers_strip, zones_strip = strip_prediction(rec, strip)
    row = {"case": case.name, "fluid": case.fluid, "joint_gap_mm": case.joint_gap_mm,
           "level": level, "axial_level": axial_level, "cells": rec["mesh"]["n_cells"],
           "layers": rec["mesh"]["n_layers"], "wall_s": status.get("wall_time_s"),
           "cpu_s": solver_cpu_s(folder), **check_mesh_numbers(folder),
           "frequency_hz": res.frequency_hz,
           "added_mass_3d_kg": res.total["added_mass_kg"],
           "damping_3d_n_s_m": res.total["damping_n_s_m"],
           "added_mass_strip_kg": float(layers_strip["added_mass_kg"].sum()),
           "damping_strip_n_s_m": float(layers_strip["damping_n_s_m"].sum()),
           "residual": res.total["residual"], "flags": ";".join(res.flags)}
    # the two-part strip of drillstring.cfd.unit (body and joint, no tapers) over the segment
    (m_body, m_joint), (c_body, c_joint) = strip.at(np.array([PROFILE.body_radius_m,
                                                              PROFILE.joint_radius_m]))
    body_length = res.total["length_m"] - PROFILE.joint_length_m
    row["added_mass_strip2_kg"] = m_body * body_length + m_joint * PROFILE.joint_length_m
    row["damping_strip2_n_s_m"] = c_body * body_length + c_joint * PROFILE.joint_length_m
    for suffix in ("", "2"):
        for quantity, unit in (("added_mass", "kg"), ("damping", "n_s_m")):
            row[f"{quantity}_diff{suffix}_pct"] = 100 * (
                row[f"{quantity}_3d_{unit}"] / row[f"{quantity}_strip{suffix}_{unit}"] - 1)
    for zone in ("end0", "end1", "joint"):
        z3 = res.zones.set_index("zone").loc[zone]
        zs = zones_strip.loc[zone]
        row[f"{zone}_added_mass_ratio"] = z3.added_mass_kg / zs.added_mass_kg
        row[f"{zone}_damping_ratio"] = z3.damping_n_s_m / zs.damping_n_s_m
    nu = FLUIDS[case.fluid].newtonian_nu
    if nu is not None and case.joint_gap_mm is None:
        theory = StripCoefficients.from_theory(
            np.linspace(PROFILE.body_radius_m, PROFILE.joint_radius_m, 41),
            wellbore_radius_m=seg.wellbore_radius_m, frequency_hz=res.frequency_hz,
            kinematic_viscosity=nu, density=seg.rho_kg_m3)
        lt, _ = strip_prediction(rec, theory)
        row["added_mass_theory_kg"] = float(lt["added_mass_kg"].sum())
        row["damping_theory_n_s_m"] = float(lt["damping_n_s_m"].sum())
    section = paper_pipe_unit()
    z_nodes = np.asarray(rec["layers"]["z_nodes_m"])
    for suffix, tapers in (("", True), ("2", False)):
        unit = unit_zeta_change(section, seg.rho_kg_m3, UNIT_LENGTH_M, PROFILE, strip, z_nodes,
                                res.layers["added_mass_kg"].to_numpy(),
                                res.layers["damping_n_s_m"].to_numpy(), tapers=tapers)
        row.update({f"{k}{suffix}": unit[k] for k in (
            "zeta_strip", "zeta_3d", "zeta_change", "zeta_change_pct", "f_strip_hz", "f_3d_hz",
            "modal_damping_strip_n_s_m", "modal_damping_3d_n_s_m", "modal_mass_strip_kg",
            "modal_mass_3d_kg")})
    row.update(axial_escape(folder, rec))
    table = res.layers.copy()
    table["added_mass_strip_kg_m"] = layers_strip["added_mass_kg"] / (table.z1_m - table.z0_m)
    table["damping_strip_n_s_m2"] = layers_strip["damping_n_s_m"] / (table.z1_m - table.z0_m)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / f"layers-{seg.run_id}.csv",
                      table.to_csv(index=False, float_format="%.6g"), force=True)
    label = (f"{case.name}: {FLUID_LABELS[case.fluid]}, joint gap "
             f"{'concentric' if case.joint_gap_mm is None else f'{case.joint_gap_mm:g} mm'}; "
             f"section level {level}, axial level {axial_level}")
    force_profile_figure(table, out / f"fig-force-{seg.run_id}.png", title=label)
    cut_plane_figure(folder, quarter_period_times(folder), out / f"fig-cut-{seg.run_id}.png",
                     title=label)
    progress(f"{seg.run_id}: added mass 3-D {row['added_mass_3d_kg']:.4g} kg vs strip "
             f"{row['added_mass_strip_kg']:.4g} ({row['added_mass_diff_pct']:+.2f} %), damping "
             f"{row['damping_3d_n_s_m']:.4g} vs {row['damping_strip_n_s_m']:.4g} N·s/m "
             f"({row['damping_diff_pct']:+.2f} %); unit ζ {row['zeta_strip']:.4g} → "
             f"{row['zeta_3d']:.4g} ({row['zeta_change_pct']:+.2f} %)")
    return row


#: the markdown results tables: segment coefficients, then the unit; column → header
TABLE_COLUMNS = (
    {"case": "case", "level": "section level", "axial_level": "axial level", "cells": "cells",
     "cpu_s": "solver CPU (s)", "frequency_hz": "f (Hz)",
     "added_mass_3d_kg": "3-D added mass (kg)", "added_mass_strip_kg": "strip (kg)",
     "added_mass_diff_pct": "diff (%)", "added_mass_diff2_pct": "vs two-part (%)",
     "damping_3d_n_s_m": "3-D damping (N·s/m)", "damping_strip_n_s_m": "strip (N·s/m)",
     "damping_diff_pct": "diff (%)", "damping_diff2_pct": "vs two-part (%)"},
    {"case": "case", "level": "section level", "axial_level": "axial level",
     "zeta_strip2": "unit ζ, two-part strip", "zeta_3d2": "unit ζ, 3-D segment",
     "zeta_change_pct2": "change (%)", "zeta_strip": "unit ζ, tapered strip",
     "zeta_change_pct": "change (%)", "f_strip_hz2": "unit f, two-part strip (Hz)",
     "f_3d_hz2": "unit f, 3-D segment (Hz)", "axial_escape_pct": "axial escape (%)",
     "axial_w_max_ratio": "max axial w / Aω"},
)


def markdown_table(table: pd.DataFrame) -> str:
    """The results as GitHub markdown tables (segment coefficients, then the unit)."""
    parts = []
    for columns in TABLE_COLUMNS:
        cols = [c for c in columns if c in table]
        lines = ["| " + " | ".join(columns[c] for c in cols) + " |", "|" + "---|" * len(cols)]
        for row in table.itertuples(index=False):
            cells = []
            for c in cols:
                v = getattr(row, c)
                if isinstance(v, float):
                    signed = "diff" in c or "change" in c
                    cells.append(f"{v:+.2f}" if signed else f"{v:.4g}" if "_pct" in c
                                 else f"{v:.5g}")
                else:
                    cells.append(str(v))
            lines.append("| " + " | ".join(cells) + " |")
        parts.append("\n".join(lines) + "\n")
    return "\n".join(parts)


#: quantities whose mesh convergence the study reports
CONVERGED = {"added_mass_3d_kg": "3-D added mass (kg)", "damping_3d_n_s_m": "3-D damping (N·s/m)",
             "added_mass_diff_pct": "added mass, 3-D vs strip (%)",
             "damping_diff_pct": "damping, 3-D vs strip (%)",
             "zeta_change_pct2": "unit ζ change vs two-part strip (%)"}


def convergence_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per case, the cross-section sequence (levels at axial level 0) and the axial one
    (axial levels at level 0): each quantity's values, and with three levels the
    observed order and Richardson value (:func:`drillstring.cfd.convergence.richardson`).

    Cell sizes: across the gap ∝ 1/n_radial (16, 24, 40 cells at levels 0, 1, 2);
    axially ∝ the layer thickness at the tapers (÷1.5 per level).
    """
    rows = []
    for case, sub in table.groupby("case"):
        for direction, fixed, varied in (("cross-section", "axial_level", "level"),
                                         ("axial", "level", "axial_level")):
            seq = sub[sub[fixed] == 0].sort_values(varied)
            if len(seq) < 2:
                continue
            levels = seq[varied].astype(int).tolist()
            h = [1.0 / LEVELS[lv][0] if direction == "cross-section"
                 else AXIAL_LEVELS[lv][0] for lv in levels]
            for column, label in CONVERGED.items():
                values = seq[column].astype(float).tolist()
                row = {"case": case, "refined": direction, "quantity": label,
                       "levels": ", ".join(map(str, levels)),
                       "values": ", ".join(f"{v:.5g}" for v in values)}
                if len(values) >= 3:
                    r = richardson(h[-3:], values[-3:])
                    row.update(order=r.order, extrapolated=r.extrapolated)
                rows.append(row)
    return pd.DataFrame(rows)


def _convergence_markdown(conv: pd.DataFrame) -> str:
    lines = ["| case | refined | quantity | levels | values | observed order | extrapolated |",
             "|---|---|---|---|---|---|---|"]
    for r in conv.itertuples(index=False):
        order = getattr(r, "order", math.nan)
        extra = getattr(r, "extrapolated", math.nan)
        lines.append(f"| {r.case} | {r.refined} | {r.quantity} | {r.levels} | {r.values} | "
                     + (f"{order:.2f} | {extra:.5g} |" if math.isfinite(order)
                        else "– | – |"))
    return "\n".join(lines) + "\n"


def parse_mesh(text: str) -> tuple[int, int]:
    """``LEVEL:AXIAL`` of ``drillrsm cfd segment-study --meshes``.

    >>> parse_mesh("1:0")
    (1, 0)
    """
    try:
        level, axial = (int(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--meshes {text!r}: give LEVEL:AXIAL, e.g. 0:1") from None
    return level, axial


def run_study(workdir: Path, out: Path, cases: list[str] | None = None,
              meshes: list[tuple[int, int]] | None = None) -> list[str]:
    """Run (or re-analyse) each case on each mesh and write the study's tables to ``out``.

    The tables are rewritten after every run, keeping the rows of earlier invocations, so an
    interrupted study loses nothing finished. Returns the ``case L<l>A<a>`` names that failed
    (each reported on stderr; the study goes on past them).
    """
    by_name = {c.name: c for c in CASES}
    names = list(cases) if cases else list(by_name)
    rows, failed = [], []
    csv = out / "segment-study.csv"
    for level, axial in meshes or MESHES:
        for name in names:
            try:
                rows.append(evaluate(by_name[name], level, axial, workdir, out))
            except SimulationError as err:
                print(f"{name} L{level}A{axial}: {err}", file=sys.stderr)
                failed.append(f"{name} L{level}A{axial}")
                continue
            table = pd.DataFrame(rows)
            if csv.exists():                      # keep rows of earlier invocations
                old = pd.read_csv(csv)
                keys = ["case", "level", "axial_level"]
                old = old.merge(table[keys], on=keys, how="left", indicator=True)
                old = old[old["_merge"] == "left_only"].drop(columns="_merge")
                table = pd.concat([old, table], ignore_index=True)
            table = table.sort_values(["case", "level", "axial_level"])
            out.mkdir(parents=True, exist_ok=True)
            write_text_atomic(csv, table.to_csv(index=False, float_format="%.6g"), force=True)
            write_text_atomic(out / "segment-study.md", markdown_table(table), force=True)
            write_text_atomic(out / "segment-convergence.md",
                              _convergence_markdown(convergence_table(table)), force=True)
    return failed
