"""Stage 7 of the case study: report.md, report.html and figures/*.png from the stage files.

The report is built as a list of blocks (headings, paragraphs, key figures,
preformatted text, tables, figures) rendered twice, as Markdown and as a
self-contained HTML page whose images are the PNG files in ``figures/`` (at
print resolution). An overview comes first (the refitted model, its key
statistics, the equation and the main figure); tables show Design-Expert's
p-values and labelled columns with units, never internal names. Every number in
it is read from the files of this run.

Examples
--------
>>> blocks = [("h2", "Fit"), ("facts", {"R²": "0.99"}), ("table", pd.DataFrame({"a": [1.5]}))]
>>> print(to_markdown(blocks))
## Fit
<BLANKLINE>
- **R²**: 0.99
<BLANKLINE>
| a |
|---|
| 1.5 |
<BLANKLINE>
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.casestudy import figures
from drillstring.casestudy.cfd_source import describe, is_campaign
from drillstring.casestudy.design import CASE_FACTORS
from drillstring.casestudy.findings import (
    FLUCTUATION,
    INTERACTION,
    RULE,
    check_findings,
    simulation_notes,
)
from drillstring.casestudy.simulations import FIXED_DAMPING_NS_M, FLUID, TRANSIENT_S, result_path
from rsm.design.runsheet import RunSheet
from rsm.errors import RsmError
from rsm.fileio import write_text_atomic
from rsm.tablecells import cell_text

Block = tuple


def _fmt(v) -> str:
    """A table cell: 4 significant digits, whole numbers from 10⁴ up (no ``1e+04``).

    >>> [_fmt(v) for v in (35820.4, 0.0015, 2.5e-5, True, float("nan"))]
    ['35820', '0.0015', '2.5e-05', 'yes', '']
    """
    return cell_text(v, number=lambda x: f"{x:.0f}" if abs(x) >= 1e4 else f"{x:.4g}")


def to_markdown(blocks: list[Block]) -> str:
    """Markdown of the blocks (pipe tables, images by relative path)."""
    out = []
    for kind, *rest in blocks:
        if kind in ("h1", "h2", "h3"):
            out.append("#" * int(kind[1]) + " " + rest[0])
        elif kind == "p":
            out.append(rest[0])
        elif kind == "facts":
            out.append("\n".join(f"- **{k}**: {v}" for k, v in rest[0].items()))
        elif kind == "pre":
            out.append(f"```\n{rest[0]}\n```")
        elif kind == "table":
            frame = rest[0]
            cols = [str(c) for c in frame.columns]
            lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
            lines += ["| " + " | ".join(_fmt(v).replace("|", "\\|") for v in row) + " |"
                      for row in frame.itertuples(index=False)]
            out.append("\n".join(lines))
        elif kind == "figure":
            out.append(f"![{rest[1]}]({rest[0]})\n\n*{rest[1]}*")
    return "\n\n".join(out) + "\n"


def to_html(blocks: list[Block]) -> str:
    """A standalone HTML page of the blocks (rsm.report's building blocks, figures embedded).

    The ``h1`` block is the page title; each ``h2`` opens a section.
    """
    from rsm import report

    title, sections, body, heading = "", [], [], None
    for kind, *rest in blocks:
        if kind == "h1":
            title = rest[0]
        elif kind == "h2":
            if heading is not None:
                sections.append(report.section(heading, "\n".join(body)))
            elif body:  # the introduction, before the first section
                sections.append("\n".join(body))
            heading, body = rest[0], []
        elif kind == "h3":
            body.append(f"<h3>{report.esc(rest[0])}</h3>")
        elif kind == "p":
            body.append(f"<p>{report.esc(rest[0])}</p>")
        elif kind == "facts":
            body.append(report.facts_html(rest[0]))
        elif kind == "pre":
            body.append(report.text_html(rest[0]))
        elif kind == "table":
            body.append(report.table_html(rest[0].map(_fmt), index=False))
        elif kind == "figure":
            body.append(report.figure_html(rest[2], f"{rest[1]} ({rest[0]})"))
    sections.append(report.section(heading, "\n".join(body)) if heading is not None
                    else "\n".join(body))
    return report.page(title, sections)


#: Columns of the comparison with Eq. 6 as the report names them.
COMPARISON_COLUMNS = {
    "term": "Term", "published": "Eq. 6 (published)", "refit": "Refit",
    "rel_diff_percent": "Relative difference [%]", "ci_low": "95% CI Low",
    "ci_high": "95% CI High",
    "t": "t-value", "kept": "Kept", "within_tolerance": "Within tolerance",
}
#: metrics.csv columns of the simulation tables, labelled with their units.
BENDING_COLUMNS = {
    "case": "Case", "rpm": "Speed [rpm]", "lateral_damping_mean": "Mean lateral damping R [N·s/m]",
    "dmin_mean_mm": "Mean gap d_min [mm]", FLUCTUATION: "M_b joint 10 std [N·m]",
    "bending_moment_j10_p2p": "M_b joint 10 peak-to-peak [N·m]",
    INTERACTION: "Wellbore contact onsets [count]", "contact_duration": "Contact duration [s]",
    "end_displacement_max_mm": "Largest end-point displacement [mm]",
    "clearance_mm": "Radial clearance [mm]",
}
LOAD_COLUMNS = {
    "case": "Case", "rpm": "Speed [rpm]", "hook_load_mean": "Hook load mean [N]",
    "hook_load_std": "Hook load std [N]", "wob_mean": "WOB mean [N]", "wob_std": "WOB std [N]",
}


def anova_table(anova: pd.DataFrame) -> pd.DataFrame:
    """anova.csv (``source`` column) as Design-Expert prints it: ``< 0.0001``, notes, headers.

    >>> a = pd.DataFrame({"source": ["Model"], "SS": [2360.0], "df": [23], "MS": [102.6],
    ...                   "F": [12690.0], "p": [1.05e-92], "note": [""]})
    >>> anova_table(a).iloc[0].tolist()
    ['Model', '2360', '23', '102.6', '12690', '< 0.0001', 'significant']
    """
    from rsm.fit.result import anova_display

    shown = anova_display(anova.set_index("source").fillna({"note": ""}))
    shown.columns = [c or "Note" for c in shown.columns]
    return shown.rename_axis("Source").reset_index()


def _fit_notes(result) -> list[str]:
    from rsm.report import interpretation

    notes = interpretation(result)
    return [notes[k] for k in ("model", "lack_of_fit", "r2", "precision") if k in notes]


def _read_optional(path: Path) -> pd.DataFrame | None:
    return pd.read_csv(path) if path.is_file() else None


def _decay_examples(out: Path, responses: pd.DataFrame, fig_dir: Path,
                    truth: pd.DataFrame | None) -> list[Block]:
    """Decay plots (trace + fitted envelope) of the runs with the lowest, median and highest ζ."""
    import rsm.decay

    good = responses[np.isfinite(responses["zeta_percent"])].sort_values("zeta_percent")
    if good.empty:
        return [("p", "No trace gave a damping ratio; see the flags in responses.csv.")]
    picks = good.iloc[[0, len(good) // 2, len(good) - 1]].drop_duplicates("run")
    blocks: list[Block] = []
    for _, row in picks.iterrows():
        # the virtual lab's traces are mid-span deflections in m (traces/README.md); a user's
        # own traces are plotted in the unit their files declare
        unit = {"unit": "m"} if truth is not None else {}
        result = rsm.decay.analyze(rsm.decay.read(out / "traces" / row["trace"], **unit))
        name = f"decay_run{int(row['run']):03d}.png"
        fig = figures.save_png(rsm.decay.plot(result), fig_dir / name)
        blocks.append(("figure", f"figures/{name}",
                       f"Run {int(row['run'])}: ζ = {row['zeta_percent']:.3g} %, "
                       f"f_n = {row['f_n']:.3g} Hz ({result.method})", fig))
    return blocks


def _forced_examples(out: Path, responses: pd.DataFrame, fig_dir: Path) -> list[Block]:
    """Force histories (with the fitted harmonic) of the lowest, median and highest ζ runs."""
    from drillstring.casestudy.cfd_source import example_fits_figure

    good = responses[np.isfinite(responses["zeta_percent"])]
    if good.empty:
        return [("p", "No CFD run gave a damping ratio; see the errors in responses.csv.")]
    if str(responses["method"].iloc[0]) not in ("forced", "unit"):
        return _decay_examples(out, responses, fig_dir, None)
    fig = example_fits_figure(out / "traces", responses, fig_dir / "forced_fits.png")
    return [("figure", "figures/forced_fits.png", "Fluid force per length on the sections "
             "(prescribed x = A sin ωt) and its first harmonic: the in-phase part is the added "
             "mass, the out-of-phase part the damping", fig)]


def _cfd_comparison_blocks(out: Path, responses: pd.DataFrame, fig_dir: Path) -> list[Block]:
    """Section 5 for a CFD source: the refitted CFD model against Eq. 6 over the box."""
    import rsm
    from drillstring.casestudy import cfd_comparison as cc

    model = rsm.load_model(out / "zeta_model.json")
    points = cc.point_table(responses, model)
    regions = cc.region_table(model)
    effects = cc.effect_table(model)
    for name, frame in (("cfd_vs_eq6.csv", points), ("cfd_vs_eq6_regions.csv", regions),
                        ("cfd_vs_eq6_effects.csv", effects)):
        write_text_atomic(out / name, frame.to_csv(index=False), force=True)
    fig = cc.comparison_figure(points, model, fig_dir / "cfd_vs_eq6.png")
    axial = cc.axial_points(responses)
    write_text_atomic(out / "cfd_axial_points.csv", axial.to_csv(index=False), force=True)
    return ([("h2", "5. CFD model vs published Eq. 6 (d_min in mm)"),
             ("p", "Both sides are the same quantity: the log-decrement ζ (paper Eq. 1–2) of the "
                   "fixed–fixed pipe unit's first mode — two half pipe bodies (r = 44.45 mm) and "
                   "the NC38 tool joint (r = 63.5 mm, 0.47 m) at mid-span, d_min measured from "
                   "the joint's radius. The CFD measures each part's added mass and damping per "
                   "length in its own annulus (2-D OpenFOAM sections, forced at the unit's own "
                   "wet frequency with the paper's impulse amplitude), and the clamped–clamped "
                   "mode integrates them into the unit's free decay; Eq. 6 is the paper's model "
                   "of its ANSYS FSI runs of the same unit. The measured runs come first; the "
                   "refitted model interpolates between them.")]
            + [("p", v) for v in cc.findings(points, regions, effects)]
            + [("h3", "What the measured runs show")] + [("p", m) for m in cc.mechanisms(responses)]
            + [("h3", "One factor at a time: the axial runs and the centre (ζ in %)"),
               ("table", axial),
               ("figure", "figures/cfd_vs_eq6.png", "ζ of the CFD runs and of the refitted CFD "
                "model against Eq. 6, and each factor's main effect in both models", fig),
               ("h3", "Main effects of the two models (ζ in %, other factors at the box centre)"),
               ("table", effects),
               ("h3", f"Agreement within {cc.AGREE_PP:g} pp by region of the box (models)"),
               ("table", regions),
               ("h3", "Point by point at the design runs (ζ in %)"),
               ("table", points)])


def _design_blocks(out: Path, fig_dir: Path) -> list[Block]:
    design_csv = out / "design.csv"
    if not design_csv.is_file():
        return [("h2", "1. Design"), ("p", "The runs came with the user's traces (--runs); no "
                                           "design stage was run.")]
    sheet = RunSheet.read(design_csv)  # checked against design.design.json
    design = sheet.frame
    meta = json.loads((out / "design.design.json").read_text(encoding="utf-8"))
    factors = pd.DataFrame(meta["factors"]).rename(columns={
        "name": "Factor", "low": "Low (coded −1)", "high": "High (coded +1)", "unit": "Unit"})
    blocks = [("h2", "1. Design"),
              ("p", f"{len(design)} runs: a face-centred central composite design (full 2⁵ "
                    f"cube, 10 axial points, centre points) in block 1"
                    + (f", augmented by {int((design['block'] > 1).sum())} D-optimal runs "
                       "for the reduced cubic in block 2" if design["block"].max() > 1 else "")
                    + f". Design kind: {meta.get('kind')}."),
              ("table", factors)]
    fig = figures.design_figure(design, fig_dir / "design.png")
    blocks.append(("figure", "figures/design.png", "Design points", fig))
    return blocks


def _fit_blocks(out: Path, responses: pd.DataFrame, fig_dir: Path) -> list[Block]:
    import rsm
    from rsm.fit.result import stats_display

    result = rsm.load_model(out / "zeta_model.json")
    summary = json.loads((out / "fit.json").read_text(encoding="utf-8"))
    anova = anova_table(pd.read_csv(out / "anova.csv"))
    stats = stats_display(summary["fit_statistics"]).rename_axis("Statistic").reset_index()
    stats.columns = ["Statistic", "Value"]
    truth = _read_optional(out / "traces" / "truth.csv")
    good = responses[np.isfinite(responses["zeta_percent"])]
    fig = figures.zeta_fit_figure(good, result.predict(good), truth, fig_dir / "zeta_fit.png")
    blocks: list[Block] = [
        ("h2", "4. Refit of ζ: reduced cubic, backward elimination"),
        ("p", f"rsm.fit(model='reduced-cubic', select='backward', alpha_out=0.1, "
              f"hierarchy='enforce') on {summary['n_runs_used']} of {summary['n_runs_total']} "
              f"runs; {len(summary['terms'])} terms kept (intercept included)."
              + ("" if summary.get("transform", "none") == "none" else
                 f" The response is modelled as {summary['transform']} ζ: the ζ of these runs "
                 f"span {good['zeta_percent'].min():.3g}–{good['zeta_percent'].max():.3g} % "
                 "(more than a factor 10, Box–Cox λ = 0), and the model stays positive; the "
                 "ANOVA below is on that scale.")),
        ("h3", "ANOVA (Type III partial sum of squares)"), ("table", anova),
        *[("p", t) for t in _fit_notes(result)],
        ("h3", "Fit statistics"), ("table", stats),
        ("figure", "figures/zeta_fit.png", "Refitted ζ against the decay estimates", fig),
    ]
    if "state" in responses:
        blocks[1:1] = _quality_blocks(responses, summary)
    if "damper_model" in summary:
        blocks += _damper_blocks(out, responses, summary)
    if truth is not None:
        merged = responses.merge(truth, on="run", suffixes=("", "_truth"))
        err = (merged["zeta_percent"] - merged["zeta_percent_truth"]).dropna()
        blocks.insert(1, ("p", f"Decay-analysis error against the virtual lab's truth: mean "
                               f"{err.mean():+.3f} pp, standard deviation {err.std():.3f} pp, "
                               f"largest {err.abs().max():.3f} pp over {len(err)} runs."))
    return blocks


def _quality_blocks(responses: pd.DataFrame, summary: dict) -> list[Block]:
    """Done / suspect / failed counts and every suspect or failed run with its reasons."""
    from drillstring.cfd.quality import GATES, counts

    n = counts(responses["state"])
    keep = summary.get("keep_suspect", False)
    over = int((responses["state"].eq("done") & ~np.isfinite(responses["zeta_percent"])).sum())
    out: list[Block] = [("p", f"Quality gates (drillstring.cfd.quality): {n['done']} done, "
                              f"{n['suspect']} suspect, {n['failed']} failed. The refit uses the "
                              f"done runs{' and the suspect ones (--keep-suspect)' if keep else ''}"
                              f" that have a log-decrement ζ ({over} done runs are overdamped "
                              "units: no oscillatory free decay, so no ζ; their damper enters "
                              "the damper model).")]
    bad = responses[responses["state"].isin(("suspect", "failed"))]
    if len(bad):
        table = bad[["run", *[f.name for f in CASE_FACTORS], "state"]].copy()
        table["reasons"] = [r.reasons if r.state == "suspect" else r.error
                            for r in bad.itertuples(index=False)]
        out += [("table", table.reset_index(drop=True)),
                ("p", "Gates: " + "; ".join(f"{k}: {v}" for k, v in GATES.items()) + ".")]
    return out


def _damper_blocks(out: Path, responses: pd.DataFrame, summary: dict) -> list[Block]:
    """The damper model (ln N·s/m) the simulator uses, and how it reproduces the measured one."""
    import rsm
    from drillstring.casestudy.refit import DAMPER, usable

    info = summary["damper_model"]
    model = rsm.load_model(out / info["file"])
    used = usable(responses, DAMPER, summary.get("keep_suspect", False))
    ratio = model.predict(used[[f.name for f in CASE_FACTORS]]) / used[DAMPER].to_numpy()
    stats = info["fit_statistics"]
    return [("h3", "The damper model the simulator uses"),
            ("p", f"{DAMPER} (N·s/m): the damper of a lumped element standing for the unit, "
                  "c'_eq × 9.32 m with c'_eq the unit's modal damping over its mode weight ∫φ² "
                  "(drillstring.zeta_convention: a uniform string of these per-length values has "
                  "the unit's first-mode ζ and f_n). Modelled as ln, reduced cubic, backward "
                  f"elimination on {info['n_runs_used']} runs, {len(info['terms'])} terms; "
                  f"R² {stats.get('r2', float('nan')):.4f}, Predicted R² "
                  f"{(stats.get('pred_r2') or float('nan')):.4f}. At the runs it was fitted to "
                  f"the model gives {np.median(ratio):.4f} × the measured damper in the median "
                  f"({ratio.min():.3f}–{ratio.max():.3f}); the simulator's damper is the "
                  "model's value (the round trip CFD → model → simulator is tested in "
                  "tests/drillstring/casestudy/test_damper_round_trip.py).")]


def _overview_blocks(out: Path, metrics: pd.DataFrame | None, main: Block) -> list[Block]:
    """The summary a reader needs first: the refitted model, its statistics, equation, main plot."""
    import rsm
    from rsm.fit.result import format_number, format_p

    result = rsm.load_model(out / "zeta_model.json")
    summary = json.loads((out / "fit.json").read_text(encoding="utf-8"))
    a, s = result.anova, result.stats
    facts = {"Runs used": f"{summary['n_runs_used']} of {summary['n_runs_total']}",
             "Terms kept": f"{len(summary['terms']) - 1} + intercept"}
    for row, limit in (("Model", 0.05), ("Lack of Fit", 0.10)):
        if row in a.index and not math.isnan(a.loc[row, "p"]):
            p = a.loc[row, "p"]
            facts[row] = f"p {format_p(p)} ({'significant' if p < limit else 'not significant'})"
        elif row == "Lack of Fit" and row in a.index:
            facts[row] = "not computable (pure error is zero: the replicated runs are identical)"
    # the residual standard deviation is on the fitted scale: pp only without a transform
    spread = ("Std. Dev. [pp]" if result.model.transform.kind == "none"
              else f"Std. Dev. (of {result.model.transform.label(result.response)})")
    for key, label in (("r2", "R²"), ("adj_r2", "Adjusted R²"), ("pred_r2", "Predicted R²"),
                       ("adeq_precision", "Adeq Precision"), ("std_dev", spread)):
        facts[label] = "undefined" if s.get(key) is None else format_number(s[key])
    gap, tol = summary["max_prediction_gap_pp"], summary["prediction_tolerance_pp"]
    if is_campaign(out / "traces"):  # another experiment than Eq. 6's: measured runs only
        import numpy as np

        from drillstring.casestudy import cfd_comparison as cc

        points = cc.point_table(pd.read_csv(out / "responses.csv"), result)
        measured = points[np.isfinite(points["zeta_cfd"])]
        if "state" in measured:
            measured = measured[measured["state"] == "done"]
        facts["Measured runs vs Eq. 6"] = (
            f"{int(measured['agree'].sum())} of {len(measured)} within {cc.AGREE_PP:g} pp; "
            f"CFD/Eq. 6 {measured['cfd_over_eq6'].min():.2g}–"
            f"{measured['cfd_over_eq6'].max():.2g} (section 5)" if len(measured) else "none")
    else:
        facts["Refit vs Eq. 6"] = (f"max {gap:.3f} pp (tolerance {tol:g} pp): "
                                   + ("PASS" if gap <= tol else "FAIL"))
    if metrics is not None:
        for finding, name in zip(check_findings(metrics), ("Finding 1", "Finding 2a", "Finding 2b"),
                                 strict=True):
            notes = simulation_notes(metrics, finding)
            facts[name] = finding.outcome + (f" ({len(notes)} simulation note(s) beside it under "
                                             "Findings)" if notes else "")
    return [
        ("h2", "Overview"),
        ("p", "Damping ratio ζ in percent of critical"
              + ("" if summary.get("transform", "none") == "none" else
                 f" (modelled as {summary['transform']} ζ)")
              + ", refitted as a reduced cubic in d_min "
              f"(mm), τ (Pa), κ (Pa·s^n), ρ (kg/m³) and v (m/s) by backward elimination "
              f"(alpha out 0.1, hierarchy enforced); the findings are judged on "
              f"{'the simulations below' if metrics is not None else 'no simulation (not run)'}."),
        ("facts", facts),
        ("p", "Refitted equation (actual factors, d_min in mm):"),
        ("pre", result.equation(coded=False)),
        main,
    ]


def _comparison_blocks(out: Path) -> list[Block]:
    summary = json.loads((out / "fit.json").read_text(encoding="utf-8"))
    table = pd.read_csv(out / "refit_vs_published.csv", keep_default_na=False,
                        na_values=[""])
    pub = table[table["in_published"]]
    large = pub[pub["large_t"]]
    dropped_large = large[~large["kept"]]["term"].tolist()
    outside = pub[~pub["within_tolerance"]]
    unexplained = outside[outside["reason"].fillna("") == "UNEXPLAINED"]["term"].tolist()
    extra = table[~table["in_published"]]["term"].tolist()
    gap, tol = summary["max_prediction_gap_pp"], summary["prediction_tolerance_pp"]
    verdicts = [
        f"Kept terms: {len(large)} of the {len(pub) - 1} published terms have |t| ≥ "
        f"{summary['large_t']:g} (Eq. 6 terms fitted to these data as is); "
        + ("all of them are kept." if not dropped_large else
           f"NOT kept: {', '.join(dropped_large)}.")
        + (f" Terms kept that Eq. 6 does not have: {', '.join(extra)}." if extra else ""),
        f"Coefficients: {len(pub) - len(outside)} of {len(pub)} within "
        f"{100 * summary['coefficient_tolerance']:g} % of the published value; "
        + ("every other one has a reason in the table." if not unexplained else
           f"without an explanation: {', '.join(unexplained)}."),
        f"Predictions: the refit differs from Eq. 6 by at most {gap:.3f} percentage points "
        f"over the box (20,000 random points and the 32 corners; tolerance {tol:g} pp): "
        + ("PASS." if gap <= tol else "FAIL."),
    ]
    shown = table.assign(rel_diff_percent=100 * table["rel_diff"])[list(COMPARISON_COLUMNS)]
    shown = shown.rename(columns=COMPARISON_COLUMNS)
    reasons = [("p", f"{row.term}: {row.reason}.") for row in table.itertuples()
               if isinstance(row.reason, str) and row.reason]
    return ([("h2", "5. Refit vs published Eq. 6 (d_min in mm)")]
            + [("p", v) for v in verdicts] + [("table", shown)]
            + ([("h3", "Coefficients outside the tolerance band")] + reasons if reasons else []))


def _convention_note() -> str:
    """The file's ζ → damper rule against the damper the same ζ means for the unit."""
    from drillstring.casestudy import cfd_comparison as cc
    from drillstring.casestudy.published import zeta_eq6_mm

    centre = {"dmin": 18.25, **FLUID}
    zeta = float(zeta_eq6_mm().predict(pd.DataFrame([centre]))[0])
    conv = cc.file_convention(zeta, FLUID["rho"], centre["dmin"])
    return (f"Preset reference-2022 keeps the 20-sim file's rule R = ζ/100 · C_c with C_c = "
            f"2√(m/C_S) = 57,633 N·s/m (the dry element mass on the stiff joint shear spring; "
            f"reference model Quirk 14), so that Eq. 6 reproduces the paper's simulations. At "
            f"the box centre Eq. 6 gives ζ = {zeta:.3g} % and the file a damper of "
            f"{conv['file_damper']:,.0f} N·s/m per element. Read as the log-decrement ζ of the "
            f"unit's free decay (what the paper measured), the same ζ is a damper of "
            f"{conv['unit_damper']:,.0f} N·s/m (2ζω_wet(M + M_a) over the clamped–clamped mode, "
            f"f_wet = {conv['f_wet']:.3g} Hz, drillstring.zeta_convention): the file's rule "
            f"makes it {conv['file_damper'] / conv['unit_damper']:.2g} times larger. The CFD "
            "model enters the simulator as the damper the CFD measured (N·s/m), not through "
            "this rule.")


def _simulation_blocks(out: Path, metrics: pd.DataFrame, fig_dir: Path) -> list[Block]:
    runs = {}
    for row in metrics.itertuples(index=False):
        frame = pd.read_parquet(result_path(out / "simulations", row.case, row.rpm),
                                columns=["t", "bending_moment_j10", "hook_load"])
        runs[(row.case, row.rpm)] = frame
    fig19 = figures.comparison_figure(runs, "bending_moment_j10", "M_b joint 10 [N·m]",
                                      "Bending moment at joint 10 (cf. paper Fig. 19)",
                                      fig_dir / "fig19_bending_moment.png")
    fig20 = figures.comparison_figure(runs, "hook_load", "hook load [N]",
                                      "Apparent weight of the string (cf. paper Fig. 20)",
                                      fig_dir / "fig20_apparent_weight.png")
    vs_rpm = figures.metrics_figure(metrics, FLUCTUATION, INTERACTION,
                                    fig_dir / "metrics_vs_rpm.png")
    shown = metrics.sort_values(["rpm", "case"])
    bending = shown[list(BENDING_COLUMNS)].rename(columns=BENDING_COLUMNS)
    loads = shown[list(LOAD_COLUMNS)].rename(columns=LOAD_COLUMNS)
    fluid = ", ".join(f"{k} = {v:g}" for k, v in FLUID.items())
    return [
        ("h2", "7. Simulations of the reference string"),
        ("p", f"22-element reference model (presets.reference_2022) at "
              f"{', '.join(f'{r:g}' for r in sorted(metrics['rpm'].unique()))} rpm for "
              f"{metrics['t_end_s'].iloc[0]:g} s each. 'fixed': lateral R = "
              f"{FIXED_DAMPING_NS_M:,.0f} N·s/m, no drag, no buoyancy. 'model': "
              + ("the CFD damper model (damper_model.json: the element damper the CFD "
                 "measured, N·s/m, entering the simulator as that damper)"
                 if (out / "damper_model.json").is_file() else
                 "the refitted ζ model (zeta_model.json, through the file's R = ζ·C_c)")
              + ", published drag Eq. 7 and buoyancy, inputs converted "
              f"to the units the models declare (d_min in mm). Fluid held constant at the box "
              f"centre ({fluid}; SI units). Metrics use t ≥ {TRANSIENT_S:g} s."),
        ("figure", "figures/fig19_bending_moment.png", "Joint bending moment, fixed vs model",
         fig19),
        ("figure", "figures/fig20_apparent_weight.png",
         "Apparent weight (hook load), fixed vs model", fig20),
        ("figure", "figures/metrics_vs_rpm.png", "Metrics against rotary speed", vs_rpm),
        ("h3", "What the reference preset's ζ convention does"),
        ("p", _convention_note()),
        ("h3", "Lateral damping, bending moment and wellbore contact"),
        ("p", "Contact duration is summed over the 44 element end points; the largest "
              "end-point displacement is the lateral distance of an element end point from the "
              "wellbore axis (contact where it reaches the radial clearance). Note that, as in "
              "the paper's two 20-sim files, the cases differ in buoyancy and drag as well as in "
              "damping."),
        ("table", bending),
        ("h3", "Hook load and weight on bit"),
        ("table", loads),
    ]


def build_blocks(out: Path) -> list[Block]:
    """All report blocks from the files in ``out`` (figures are written on the way)."""
    fig_dir = out / "figures"
    responses = pd.read_csv(out / "responses.csv")
    metrics = _read_optional(out / "metrics.csv")
    truth = _read_optional(out / "traces" / "truth.csv")
    cfd = is_campaign(out / "traces")
    source = ("SYNTHETIC traces from the virtual FSI lab (drillstring.casestudy.virtual_lab: "
              "Eq. 6 with d_min in mm, clamped–clamped beam with fluid added mass, 0.03 s step, "
              "measurement noise; assumptions in traces/README.md)" if truth is not None
              else "the user's own traces (--traces/--runs)")
    if cfd:
        source = ("REAL CFD: the shipped " + describe(out / "traces") + " (datasets/"
                  "openfoam_campaign, provenance in its README; traces/cases/*/case.json holds "
                  "every setting of each run)")
    n_failed = int((~np.isfinite(responses["zeta_percent"])).sum())
    blocks: list[Block] = [
        ("h1", "drillrsm case study: fluid damping and drag in a drill-string model"),
        ("p", "The workflow of Galagedarage Don & Rideout (2022), MCMDS 28(1):197–228, "
              "doi:10.1080/13873954.2022.2143531, end to end: design → decay traces → damping "
              "ratio → reduced-cubic refit → generated code → simulations, fixed damping vs the "
              "fitted model."),
    ]
    fit = _fit_blocks(out, responses, fig_dir)
    simulations = _simulation_blocks(out, metrics, fig_dir) if metrics is not None else []
    main = [b for b in simulations + fit if b[0] == "figure"
            and b[1] in ("figures/metrics_vs_rpm.png", "figures/zeta_fit.png")][0]
    blocks += _overview_blocks(out, metrics, main)
    if metrics is not None:
        blocks.append(("h2", "Findings"))
        for f in check_findings(metrics):
            blocks.append(("p", f"{f.claim} Here: {f.evidence} → {f.verdict}."))
            blocks += [("p", note) for note in simulation_notes(metrics, f)]
        blocks.append(("p", RULE))
    blocks += _design_blocks(out, fig_dir)
    blocks += [("h2", "2. Traces"), ("p", f"{len(responses)} runs, {source}.")]
    method = str(responses["method"].iloc[0]) if cfd else ""
    how = ("from each unit run: its body and joint sections forced at the unit's own wet "
           "frequency (drillstring.cfd.resonance), their added mass and damping per length "
           "integrated over the clamped–clamped mode into the unit's free-decay root (the "
           "paper's log-decrement ζ, Eq. 1–2)" if method == "unit" else
           "from the forced-oscillation analysis of every OpenFOAM force history "
           "(drillstring.cfd.forced: added mass and damping per length → ζ and f_n of the "
           "section)" if method == "forced" else "from rsm.decay for every trace")
    blocks += [("h2", "3. Damping analysis" if cfd else "3. Decay analysis"),
               ("p", f"ζ (percent of critical) and f_n {how}; "
                     f"{n_failed} trace(s) gave no damping ratio. ζ ranges "
                     f"{responses['zeta_percent'].min():.3g}–"
                     f"{responses['zeta_percent'].max():.3g} %, f_n "
                     f"{responses['f_n'].min():.3g}–{responses['f_n'].max():.3g} Hz.")]
    blocks += _forced_examples(out, responses, fig_dir) if cfd else \
        _decay_examples(out, responses, fig_dir, truth)
    blocks += fit
    blocks += _cfd_comparison_blocks(out, responses, fig_dir) if cfd else _comparison_blocks(out)
    generated = sorted(p.name for p in out.glob("zeta_model.*") if p.suffix != ".json")
    blocks += [("h2", "6. Generated code"),
               ("p", "From zeta_model.json by rsm.codegen: " + ", ".join(generated) + ".")]
    return blocks + simulations


def write_report(out: str | Path, force: bool = False) -> Path:
    """Write ``report.md`` and ``report.html`` (+ figures) into ``out``; returns the HTML path."""
    out = Path(out)
    existing = [p for p in (out / "report.md", out / "report.html", out / "figures")
                if p.exists()]
    if existing and not force:
        raise RsmError(f"{existing[0]} exists; pass --force to overwrite the report")
    blocks = build_blocks(out)
    write_text_atomic(out / "report.md", to_markdown(blocks), force=force)
    return write_text_atomic(out / "report.html", to_html(blocks), force=force)
