"""``drillrsm cfd coefficients``: the geometry campaign to the coefficient models, one command.

Stages, each resumable (a finished stage's files are reused; run the command again after
an interruption):

1. ``campaign/`` — the geometry campaign's design and cases
   (:func:`drillstring.cfd.geometry_campaign.prepare`), run by the CFD stage's runner
   (:func:`drillstring.cfd.execute.run_campaign`; done cases are never rerun);
2. ``campaign/sections.csv`` — every run's C_m, C_v (:func:`drillstring.cfd.collect.collect`),
   its quality state (done / suspect / failed with reasons), its groups, and the exact
   Newtonian coefficients at its groups with the CFD's ratios to them (:func:`responses`);
3. ``models/`` — the Newtonian table (:mod:`drillstring.cfd.newtonian_table`; built when
   missing, about an hour of one core) and the ratio models fitted by ``rsm.fit`` to the
   trusted runs (:func:`drillstring.cfd.coefficients.fit_ratios`), with their generated
   Python code (``rsm.codegen``);
4. ``heldout/`` — the held-out combination's unit runs and their comparison with the
   models' predictions (:mod:`drillstring.cfd.heldout`);
5. ``modifying-factor.png`` / ``.csv`` — the paper's modifying factor per pipe size
   (:mod:`drillstring.cfd.modifying_factor`).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from drillstring.errors import SimulationError

__all__ = ["responses", "fit_models", "run_all", "export", "shipped_folders",
           "RESPONSES_FILE"]

RESPONSES_FILE = "sections.csv"
#: Section gates (those of :func:`drillstring.cfd.quality.judge` that a single forced case
#: can fail): flags of the force analysis that make a run suspect.
SUSPECT_FLAGS = ("sideways", "not-periodic")


def _section_state(row) -> tuple[str, str]:
    from drillstring.cfd.quality import RESIDUAL_LIMIT

    if row.state in ("pending", "running"):
        return row.state, ""
    if row.state != "done" or not math.isfinite(row.c_v):
        return "failed", str(row.error or "no coefficients")
    reasons = [f for f in str(row.flags or "").split(";") if f.strip() in SUSPECT_FLAGS]
    if math.isfinite(row.residual) and row.residual > RESIDUAL_LIMIT:
        reasons.append(f"harmonic-residual {row.residual:.2g}")
    if row.c_m < 0:
        reasons.append(f"negative-added-mass C_m = {row.c_m:.3g}")
    return ("suspect" if reasons else "done"), "; ".join(r.strip() for r in reasons)


#: An extended run is accepted when the run half as long gave the same coefficients: damping
#: and added mass each within 2 % (the pipe-unit rule, which measures the added mass against
#: the whole moving mass, is looser).
EXTENSION_RTOL = 0.02


def _resolve_extensions(table: pd.DataFrame) -> pd.DataFrame:
    """One trusted row per realisation: the longest run of a not-periodic run's extensions;
    accepted when periodic, or when it equals the run half as long (:data:`EXTENSION_RTOL`).
    The shorter runs of a chain become ``superseded``."""
    from drillstring.cfd.geometry_campaign import hole_name

    table = table.copy()
    table["extension"] = table["extension"].fillna(0).astype(int) if "extension" in table \
        else 0
    key = ["unit", "hole", "part", "unit_dmin", "tau", "kappa", "rho", "v", "n"]
    holes = table["hole"].map(hole_name)
    for _, group in table.assign(hole=holes).groupby(key, sort=False):
        if len(group) == 1:
            continue
        group = group.sort_values("extension")
        finished = group[group["state"] == "done"]
        if not len(finished):
            continue
        last, shorter = finished.index[-1], finished.index[:-1]
        table.loc[group.index.difference([last]), "quality"] = "superseded"
        if len(shorter) and "not-periodic" in table.loc[last, "reasons"]:
            prev = shorter[-1]
            same = all(abs(table.loc[last, c] - table.loc[prev, c])
                       <= EXTENSION_RTOL * abs(table.loc[last, c])
                       for c in ("damping", "added_mass"))
            if same:
                rest = [r for r in table.loc[last, "reasons"].split("; ")
                        if r != "not-periodic"]
                table.loc[last, "reasons"] = "; ".join(rest)
                table.loc[last, "quality"] = "suspect" if rest else "done"
    return table


def responses(campaign: str | Path, *, write: bool = True) -> pd.DataFrame:
    """The campaign's responses with the groups, quality state and Newtonian ratios."""
    from drillstring.cfd.collect import collect
    from drillstring.cfd.folder import Campaign
    from drillstring.cfd.newtonian_table import exact

    camp = Campaign.open(campaign)
    table = collect(campaign, write=False)
    design = camp.runs.set_index("run")
    extra = [c for c in design.columns if c not in table.columns]
    table = table.join(design[extra], on="run")
    states = [_section_state(r) for r in table.itertuples(index=False)]
    table["quality"] = [s for s, _ in states]
    table["reasons"] = [r for _, r in states]
    table = _resolve_extensions(table)
    exact_cols = [exact(r.log_gap, r.eccentricity, r.log_stokes) if r.quality != "failed"
                  else (math.nan, math.nan) for r in table.itertuples(index=False)]
    table["c_m_newtonian"] = [c for c, _ in exact_cols]
    table["c_v_newtonian"] = [c for _, c in exact_cols]
    table["ratio_c_m"] = table["c_m"] / table["c_m_newtonian"]
    table["ratio_c_v"] = table["c_v"] / table["c_v_newtonian"]
    if write:
        from rsm.fileio import write_text_atomic

        write_text_atomic(Path(campaign) / RESPONSES_FILE, table.to_csv(index=False),
                          force=True)
    return table


def fit_models(table: pd.DataFrame, models: str | Path, *, newtonian_table: str | Path,
               progress: bool = True) -> dict:
    """Fit the ratio models to the trusted runs of ``table``; write them, their code and the
    Newtonian table into ``models``. Returns {coef: FitResult}."""
    import shutil

    from drillstring.cfd.coefficients import RATIO_FILES, fit_ratios
    from drillstring.cfd.newtonian_table import TABLE_FILE, build_table
    from rsm.codegen import write_module

    models = Path(models)
    models.mkdir(parents=True, exist_ok=True)
    target = models / TABLE_FILE
    if not target.is_file():
        source = Path(newtonian_table)
        if source.is_file():
            shutil.copyfile(source, target)
        else:
            build_table(target, progress=progress)
    trusted = table[table["quality"] == "done"]
    if len(trusted) < 20:
        raise SimulationError(f"only {len(trusted)} trusted campaign runs; the ratio models "
                              "need at least 20 (run the campaign to its end)")
    fits = fit_ratios(trusted)
    for coef, res in fits.items():
        path = models / RATIO_FILES[coef]
        res.save(path, force=True)
        write_module(res.model, models / f"ratio_{coef}.py", force=True)
    return fits


def run_all(work: str | Path, *, jobs: int = 1, timeout_s: float | None = 3600.0,
            newtonian_table: str | Path | None = None, progress: bool = True,
            heldout: bool = True) -> dict:
    """Every stage of the module docstring in ``work``; returns the stages' outputs."""
    from drillstring.cfd import heldout as held
    from drillstring.cfd.coefficients import CoefficientModel
    from drillstring.cfd.execute import run_campaign
    from drillstring.cfd.geometry_campaign import prepare
    from drillstring.cfd.modifying_factor import (
        model_uncertainty,
        modifying_factor,
        modifying_factor_figure,
    )

    work = Path(work)
    campaign = prepare(work / "campaign")
    summary = run_campaign(campaign, jobs=jobs, timeout_s=timeout_s, progress=progress)
    while extend(campaign):          # not-periodic runs: twice, then four times the periods
        summary = run_campaign(campaign, jobs=jobs, timeout_s=timeout_s, progress=progress)
    table = responses(campaign)
    default_table = Path(__file__).resolve().parents[2] / "datasets" / "coefficient_models" \
        / "newtonian_table.csv"
    fits = fit_models(table, work / "models", newtonian_table=newtonian_table or default_table,
                      progress=progress)
    model = CoefficientModel.read(work / "models")
    out = {"summary": summary, "responses": table, "fits": fits}
    if heldout:
        held.run(work / "heldout", timeout_s=timeout_s, progress=progress)
        out["heldout"] = held.compare(work / "heldout", model)
    factor = modifying_factor(model)
    factor.to_csv(work / "modifying-factor.csv", index=False)
    error = model_uncertainty(out["heldout"]) if heldout else math.nan
    modifying_factor_figure(factor, work / "modifying-factor.png", model_error=error)
    out["modifying_factor"] = factor
    return out


def shipped_folders(target: str | Path) -> dict[str, Path]:
    """Where :func:`export` writes: ``models`` (``target`` itself: the model folder
    :meth:`CoefficientModel.read` takes, the modifying factor, the README), ``campaign`` and
    ``heldout`` (siblings ``<target>_campaign``, ``<target>_heldout``: each a trace set of
    :mod:`rsm.datasets`, its ``runs.csv`` naming every run's record)."""
    target = Path(target)
    return {"models": target, "campaign": target.with_name(f"{target.name}_campaign"),
            "heldout": target.with_name(f"{target.name}_heldout")}


def export(work: str | Path, target: str | Path) -> dict[str, Path]:
    """Copy what ships (:func:`shipped_folders`; an earlier export's files are replaced):
    the model files (table and ratio JSONs) and the modifying factor (CSV, PNG) with a
    README; the campaign
    (records and force histories, :func:`drillstring.cfd.export.export`) with its
    ``sections.csv``; the held-out runs (``runs.csv`` with each unit's ``unit.json`` as its
    trace and the factors' units, ``comparison.csv``, per unit its record and the sub-cases
    its readings come from, as a unit campaign exports them)."""
    import shutil

    from drillstring.cfd.coefficients import RATIO_FILES
    from drillstring.cfd.export import export as export_campaign
    from drillstring.cfd.newtonian_table import TABLE_FILE
    from rsm.fileio import write_text_atomic

    work = Path(work)
    out = shipped_folders(target)
    out["models"].mkdir(parents=True, exist_ok=True)
    export_campaign(work / "campaign", out["campaign"], force=True)
    shutil.copyfile(work / "campaign" / RESPONSES_FILE, out["campaign"] / RESPONSES_FILE)
    names = [TABLE_FILE, *RATIO_FILES.values()]   # the generated code stays in the work folder
    for name in names:
        if (work / "models" / name).is_file():
            shutil.copyfile(work / "models" / name, out["models"] / name)
    for name in ("modifying-factor.csv", "modifying-factor.png"):
        if (work / name).is_file():
            shutil.copyfile(work / name, out["models"] / name)
    if (work / "heldout" / "runs.csv").is_file():
        _export_heldout(work / "heldout", out["heldout"])
    fits = None
    if all((work / "models" / f).is_file() for f in RATIO_FILES.values()):
        from rsm.fit import load_model

        fits = {c: load_model(work / "models" / f) for c, f in RATIO_FILES.items()}
    write_text_atomic(out["models"] / "README.md", readme(work, fits, name=out["models"].name),
                      force=True)
    return out


def _export_heldout(folder: Path, target: Path) -> None:
    import shutil

    from drillstring.cfd.export import _export_unit
    from drillstring.cfd.geometry_campaign import SHEET_UNITS
    from drillstring.cfd.heldout import COMPARISON_FILE, RUNS_FILE
    from drillstring.cfd.resonance import UNIT_FILE
    from rsm.design.runsheet import RunSheet

    stage = target.with_name(f".{target.name}.export")
    shutil.rmtree(stage, ignore_errors=True)
    stage.mkdir(parents=True)
    runs = pd.read_csv(folder / RUNS_FILE)
    runs["trace"] = [f"cases/{c}/{UNIT_FILE}" for c in runs["case"]]
    RunSheet.from_frame(runs, units=SHEET_UNITS, run_column="run").write(stage / RUNS_FILE)
    if (folder / COMPARISON_FILE).is_file():
        shutil.copyfile(folder / COMPARISON_FILE, stage / COMPARISON_FILE)
    for case in runs["case"]:
        if (folder / "cases" / case / UNIT_FILE).is_file():
            _export_unit(folder / "cases" / case, stage / "cases" / case,
                         dictionaries=False)
    if target.exists():
        shutil.rmtree(target)
    stage.rename(target)


def _percentiles(x) -> str:
    import numpy as np

    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if not len(x):
        return "none"
    q = np.percentile(100 * x, [0, 50, 90, 100])
    return (f"median {q[1]:+.2f} %, 90th percentile of |error| "
            f"{np.percentile(100 * np.abs(x), 90):.2f} %, range {q[0]:+.2f} … {q[3]:+.2f} %")


def readme(work: str | Path, fits: dict | None = None, *, name: str = "coefficient_models") -> str:
    """The shipped folder's README from the work folder's records (numbers measured there);
    ``name`` the shipped folder's name (:func:`shipped_folders`)."""
    import json

    import numpy as np

    from drillstring.cfd.folder import CAMPAIGN_FILE, Campaign
    from drillstring.cfd.geometry_campaign import HELD_OUT, TRAINING

    work = Path(work)
    camp = Campaign.open(work / "campaign")
    record = json.loads((camp.path / CAMPAIGN_FILE).read_text(encoding="utf-8"))
    table = pd.read_csv(camp.path / RESPONSES_FILE)
    counts = table["quality"].value_counts().to_dict()
    wall = table["wall_s"].dropna()
    comp_path = work / "heldout" / "comparison.csv"
    comp = pd.read_csv(comp_path) if comp_path.is_file() else None
    not_ended = int(table["quality"].isin(["pending", "running"]).sum())
    held_open = 0 if comp is None else int(comp["state"].isin(["pending", "running"]).sum())
    partial = not_ended or held_open or comp is None
    title = "# Coefficient models over pipe and hole sizes — REAL CFD RUNS (issue 21)"
    if partial:
        title += (f" — PARTIAL ({len(table) - not_ended} of {len(table)} campaign runs ended"
                  + ("" if comp is None else
                     f", {len(comp) - held_open} of {len(comp)} held-out units") + ")")
    lines = [title, ""]
    if partial:
        lines += [f"PARTIAL: exported before every run ended ({not_ended} campaign runs and "
                  f"{'all' if comp is None else held_open} held-out units not run to their "
                  "end — not failures). The models are fitted to the trusted runs that had "
                  "ended and carry their factor ranges; `drillrsm cfd coefficients --work "
                  "<work folder>` resumes the runs and refits (the full cases live in the "
                  "work folder, which an export does not keep).", ""]
    lines += [
        "C_m and C_v of drill-pipe bodies, tool joints and drill collars in API holes from the "
        "2-D forced OpenFOAM section (`drillstring.cfd`), and the models fitted to them "
        "(`drillstring.cfd.coefficients`: exact Newtonian coefficient × the CFD's ratio).", "",
        f"## Campaign (`{name}_campaign/`)",
        f"* combinations: {', '.join(f'{u} in {h} in' for u, h in TRAINING)}; held out: "
        f"{HELD_OUT[0]} in {HELD_OUT[1]} in.",
        f"* {len(table)} runs ({(table['role'] == 'design').sum()} of the I-optimal design over "
        f"the groups, {(table['role'] == 'newtonian-check').sum()} Newtonian checks): "
        f"**{counts.get('done', 0)} done, {counts.get('suspect', 0)} suspect, "
        f"{counts.get('failed', 0)} failed**.",
        f"* solver wall time per finished run: median {wall.median():.0f} s, "
        f"{wall.min():.0f}–{wall.max():.0f} s, {wall.sum() / 3600:.2f} h in all, one solver "
        "process at a time for the campaign on a shared 2-core machine.",
        "* numerics: " + ", ".join(f"{k} = {v}" for k, v in record["numerics"].items()
                                   if k not in ("frequency_hz", "amplitude_m", "dt_s")) +
        f"; {record['slow_start_periods']:g} periods for a yield stress or an axial flow; "
        "forcing frequency and amplitude per run (`runs.csv`: the unit's potential-flow wet "
        "frequency, the paper's impulse amplitude of that part).", ""]
    bad = table[table["quality"].isin(["suspect", "failed"])]
    if len(bad):
        lines += ["| run | unit | hole | part | d_min mm | τ₀ Pa | κ Pa·sⁿ | ρ kg/m³ | v m/s | "
                  "state | reason |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in bad.itertuples(index=False):
            reason = (r.reasons if r.quality == "suspect" else r.error) or ""
            lines.append(f"| {r.run} | {r.unit} | {r.hole} | {r.part} | {r.dmin:.3g} | "
                         f"{r.tau:.3g} | {r.kappa:.3g} | {r.rho:.0f} | {r.v:.3g} | {r.quality} | "
                         f"{str(reason)[:110]} |")
        lines.append("")
    newt = table[(table["role"] == "newtonian-check") & (table["quality"] == "done")]
    if len(newt):
        lines += ["## Collapse of the Newtonian runs onto the exact theory",
                  f"* C_m / C_m^N: {_percentiles(newt['ratio_c_m'] - 1)}.",
                  f"* C_v / C_v^N: {_percentiles(newt['ratio_c_v'] - 1)} "
                  f"({len(newt)} runs over {newt['unit'].nunique()} geometries).", ""]
    if fits:
        lines += ["## Ratio models (this folder: `ratio_c_m.json`, `ratio_c_v.json`; their "
                  "generated code in the work folder's `models/`, or `rsm codegen` of the JSON)"]
        for coef, res in fits.items():
            s = res.stats
            lines.append(f"* ln({coef}/{coef}^N): {len(res.terms)} terms "
                         f"({', '.join(res.terms)}); R² {s['r2']:.3f}, predicted R² "
                         f"{s['pred_r2']:.3f}, residual sd {s['std_dev']:.3f} "
                         f"(×{np.exp(s['std_dev']):.3f}).")
        lines.append("")
    if comp is not None:
        c = comp
        ok = c[c["state"].isin(["done", "suspect"])]
        lines += [f"## Validation by prediction (`{name}_heldout/`)",
                  f"* {len(c)} unit runs of {HELD_OUT[0]} in {HELD_OUT[1]} in: "
                  + ", ".join(f"{k} {v}" for k, v in c["state"].value_counts().items()) + ".",
                  "* readings compared: the free-decay root (the paper's log decrement) "
                  "where the CFD unit has its frequency slope from two forcings at one "
                  "amplitude, else the harmonic one (column `reading`).",
                  f"* unit ζ error (model vs CFD): {_percentiles(ok['err_zeta'])}.",
                  f"* unit f_n error: {_percentiles(ok['err_f_n'])}.",
                  "* harmonic readings (C/(2ω_n M) at resonance, every unit has one): ζ "
                  f"{_percentiles(ok['err_zeta_harmonic'])}; f_n "
                  f"{_percentiles(ok['err_f_n_harmonic'])}.",
                  "* the issue's bar: ζ within 10 %, f_n within 1 % — "
                  f"{int((ok['err_zeta'].abs() <= 0.10).sum())} of {len(ok)} units meet the ζ "
                  f"bar, {int((ok['err_f_n'].abs() <= 0.01).sum())} of {len(ok)} the f_n bar.",
                  ""]
        if len(ok):
            lines += ["| run | d_min mm | τ₀ Pa | κ Pa·sⁿ | ρ kg/m³ | v m/s | reading | "
                      "f_n CFD Hz | f_n model | error | ζ CFD | ζ model | error |",
                      "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
            for r in ok.itertuples(index=False):
                key = "" if r.reading == "free decay" else "_harmonic"
                lines.append(
                    f"| {r.run} | {r.dmin:.3g} | {r.tau:.3g} | {r.kappa:.3g} | {r.rho:.0f} | "
                    f"{r.v:.3g} | {r.reading} | {getattr(r, 'f_n' + key):.4g} | "
                    f"{getattr(r, 'f_n' + key + '_pred'):.4g} | {100 * r.err_f_n:+.2f} % | "
                    f"{getattr(r, 'zeta' + key):.4g} | {getattr(r, 'zeta' + key + '_pred'):.4g}"
                    f" | {100 * r.err_zeta:+.1f} % |")
            lines.append("")
    factor_path = work / "modifying-factor.csv"
    if factor_path.is_file():
        from drillstring.cfd.modifying_factor import SIZES, model_uncertainty

        f = pd.read_csv(factor_path, dtype={"size": str})
        err = model_uncertainty(comp) if comp is not None else math.nan
        lines += ["## Modifying factor (`modifying-factor.png`, `.csv`)",
                  "ζ_size / ζ_3½ (harmonic unit ζ, both from the models) for the same fluid and "
                  "relative joint position, each size in its usual hole, over "
                  f"{f['tau'].nunique()} points of the fluid box; model uncertainty of a "
                  f"factor ±{100 * err:.0f} % (√2 × rms held-out ζ error).", "",
                  "| size | hole in | median | 10 % | 90 % |", "|---|---|---|---|---|"]
        for label, _, hole in SIZES:
            x = f.loc[f["size"] == label, "factor"].dropna()
            if len(x):
                lo, med, hi = np.percentile(x, [10, 50, 90])
                lines.append(f"| {label} in | {hole} | {med:.3g} | {lo:.3g} | {hi:.3g} |")
        lines.append("")
    lines += ["## Regenerate (needs OpenFOAM v1912)", "```bash",
              "drillrsm cfd coefficients --work coefficients-work --jobs 1",
              "```", "(resumable: run it again after an interruption; it writes this folder.)",
              ""]
    return "\n".join(lines)


def extend(campaign: str | Path) -> int:
    """Append the extension runs the finished not-periodic runs need; returns how many."""
    from drillstring.cfd.geometry_campaign import extensions, write_campaign

    rows = extensions(responses(campaign, write=False))
    if len(rows):
        write_campaign(rows, campaign)
    return len(rows)
