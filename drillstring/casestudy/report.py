"""Stage 7 of the case study: report.md, report.html and figures/*.png from the stage files.

The report is built as a list of blocks (headings, paragraphs, tables,
figures) rendered twice, as Markdown and as a self-contained HTML page whose
images are the PNG files in ``figures/``. Every number in it is read from the
files of this run.

Examples
--------
>>> blocks = [("h2", "Fit"), ("p", "R² = 0.99"), ("table", pd.DataFrame({"a": [1.5]}))]
>>> print(to_markdown(blocks).splitlines()[0])
## Fit
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from drillstring.casestudy import figures
from drillstring.casestudy.cfd_source import describe, is_campaign
from drillstring.casestudy.findings import FLUCTUATION, INTERACTION, RULE, check_findings
from drillstring.casestudy.simulations import FIXED_DAMPING_NS_M, FLUID, TRANSIENT_S, result_path
from rsm.errors import RsmError
from rsm.fileio import write_text_atomic

Block = tuple


def _fmt(v) -> str:
    if isinstance(v, bool | np.bool_):
        return "yes" if v else "no"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        if math.isnan(v):
            return ""
        return f"{v:.4g}"
    return str(v)


def to_markdown(blocks: list[Block]) -> str:
    """Markdown of the blocks (pipe tables, images by relative path)."""
    out = []
    for kind, *rest in blocks:
        if kind in ("h1", "h2", "h3"):
            out.append("#" * int(kind[1]) + " " + rest[0])
        elif kind == "p":
            out.append(rest[0])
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
            if heading is not None or body:
                sections.append(report.section(heading or "", "\n".join(body)))
            heading, body = rest[0], []
        elif kind == "h3":
            body.append(f"<h3>{report.esc(rest[0])}</h3>")
        elif kind == "p":
            body.append(f"<p>{report.esc(rest[0])}</p>")
        elif kind == "table":
            body.append(report.table_html(rest[0], index=False))
        elif kind == "figure":
            body.append(report.figure_html(rest[2], rest[1]))
    sections.append(report.section(heading or "", "\n".join(body)))
    return report.page(title, sections)


def _read_optional(path: Path) -> pd.DataFrame | None:
    return pd.read_csv(path) if path.is_file() else None


def _decay_examples(out: Path, responses: pd.DataFrame, fig_dir: Path) -> list[Block]:
    """Decay plots (trace + fitted envelope) of the runs with the lowest, median and highest ζ."""
    import rsm.decay

    good = responses[np.isfinite(responses["zeta_percent"])].sort_values("zeta_percent")
    if good.empty:
        return [("p", "No trace gave a damping ratio; see the flags in responses.csv.")]
    picks = good.iloc[[0, len(good) // 2, len(good) - 1]].drop_duplicates("run")
    blocks: list[Block] = []
    for _, row in picks.iterrows():
        result = rsm.decay.analyze(rsm.decay.read(out / "traces" / row["trace"]))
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
    if str(responses["method"].iloc[0]) != "forced":
        return _decay_examples(out, responses, fig_dir)
    fig = example_fits_figure(out / "traces", responses, fig_dir / "forced_fits.png")
    return [("figure", "figures/forced_fits.png", "Fluid force per length on the section "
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
    return ([("h2", "5. CFD model vs published Eq. 6 (d_min in mm)"),
             ("p", "The refit above is a model of the OpenFOAM runs; Eq. 6 is the paper's model "
                   "of its ANSYS FSI runs. They are different experiments: a rigid 2-D section "
                   "of the upset on a spring (mass and stiffness of the pipe unit's first mode, "
                   "slab one cell deep, axial flow as a z-invariant mean flow, gaps below "
                   "2 mm meshed at 2 mm) against the paper's 3-D fixed–fixed beam. Where the "
                   "two disagree the factor effects below say which physics differs.")]
            + [("p", v) for v in cc.findings(points, regions, effects)]
            + [("h3", "Why they can differ")] + [("p", m) for m in cc.MECHANISMS]
            + [("figure", "figures/cfd_vs_eq6.png", "ζ of the CFD runs and of the refitted CFD "
                "model against Eq. 6, and each factor's main effect in both models", fig),
               ("h3", "Main effects (ζ in %, other factors at the box centre)"),
               ("table", effects),
               ("h3", f"Agreement within {cc.AGREE_PP:g} pp by region of the box"),
               ("table", regions),
               ("h3", "Point by point at the design runs (ζ in %)"),
               ("table", points)])


def _design_blocks(out: Path, fig_dir: Path) -> list[Block]:
    design_csv = out / "design.csv"
    if not design_csv.is_file():
        return [("h2", "1. Design"), ("p", "The runs came with the user's traces (--runs); no "
                                           "design stage was run.")]
    design = pd.read_csv(design_csv)
    meta = json.loads((out / "design.design.json").read_text(encoding="utf-8"))
    factors = pd.DataFrame(meta["factors"])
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

    result = rsm.load_model(out / "zeta_model.json")
    summary = json.loads((out / "fit.json").read_text(encoding="utf-8"))
    anova = pd.read_csv(out / "anova.csv")
    stats = pd.DataFrame([summary["fit_statistics"]]).drop(columns=["note", "pred_r2_base"],
                                                             errors="ignore")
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
        ("h3", "ANOVA (Type III)"), ("table", anova),
        ("h3", "Fit statistics"), ("table", stats),
        ("figure", "figures/zeta_fit.png", "Refitted ζ against the decay estimates", fig),
    ]
    if truth is not None:
        merged = responses.merge(truth, on="run", suffixes=("", "_truth"))
        err = (merged["zeta_percent"] - merged["zeta_percent_truth"]).dropna()
        blocks.insert(1, ("p", f"Decay-analysis error against the virtual lab's truth: mean "
                               f"{err.mean():+.3f} pp, standard deviation {err.std():.3f} pp, "
                               f"largest {err.abs().max():.3f} pp over {len(err)} runs."))
    return blocks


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
    shown = table[["term", "published", "refit", "rel_diff", "ci_low", "ci_high", "t", "kept",
                   "within_tolerance", "reason"]]
    return ([("h2", "5. Refit vs published Eq. 6 (d_min in mm)")]
            + [("p", v) for v in verdicts] + [("table", shown)])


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
    shown = metrics[["case", "rpm", "lateral_damping_mean", "dmin_mean_mm", FLUCTUATION,
                     "bending_moment_j10_p2p", INTERACTION, "contact_duration",
                     "end_displacement_max_mm", "clearance_mm", "hook_load_mean",
                     "hook_load_std", "wob_mean", "wob_std"]]
    fluid = ", ".join(f"{k} = {v:g}" for k, v in FLUID.items())
    return [
        ("h2", "7. Simulations of the reference string"),
        ("p", f"22-element reference model (presets.reference_2022) at "
              f"{', '.join(f'{r:g}' for r in sorted(metrics['rpm'].unique()))} rpm for "
              f"{metrics['t_end_s'].iloc[0]:g} s each. 'fixed': lateral R = "
              f"{FIXED_DAMPING_NS_M:,.0f} N·s/m, no drag, no buoyancy. 'model': the refitted "
              f"ζ model (zeta_model.json), published drag Eq. 7 and buoyancy, inputs converted "
              f"to the units the models declare (d_min in mm). Fluid held constant at the box "
              f"centre ({fluid}; SI units). Metrics use t ≥ {TRANSIENT_S:g} s."),
        ("figure", "figures/fig19_bending_moment.png", "Joint bending moment, fixed vs model",
         fig19),
        ("figure", "figures/fig20_apparent_weight.png",
         "Apparent weight (hook load), fixed vs model", fig20),
        ("figure", "figures/metrics_vs_rpm.png", "Metrics against rotary speed", vs_rpm),
        ("h3", "Lateral damping, bending moment, wellbore contact and WOB statistics"),
        ("p", "lateral_damping_mean: mean lateral damper R in N·s/m; dmin_mean_mm: mean gap "
              "d_min; bending moments in N·m; contact_duration in s summed over the 44 end "
              "points; end_displacement_max_mm: the largest lateral distance of an element end "
              "point from the wellbore axis (contact where it reaches clearance_mm); hook load "
              "and WOB in N. Note that, as in the paper's two 20-sim files, the cases differ in "
              "buoyancy and drag as well as in damping."),
        ("table", shown),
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
    if metrics is not None:
        blocks.append(("h2", "Findings"))
        blocks += [("p", f"{f.claim} Here: {f.evidence} → {f.verdict}.")
                   for f in check_findings(metrics)]
        blocks.append(("p", RULE))
    blocks += _design_blocks(out, fig_dir)
    blocks += [("h2", "2. Traces"), ("p", f"{len(responses)} runs, {source}.")]
    how = ("from the forced-oscillation analysis of every OpenFOAM force history "
           "(drillstring.cfd.forced: added mass and damping per length → ζ and f_n of the "
           "section)" if cfd and str(responses["method"].iloc[0]) == "forced" else
           "from rsm.decay for every trace")
    blocks += [("h2", "3. Damping analysis" if cfd else "3. Decay analysis"),
               ("p", f"ζ (percent of critical) and f_n {how}; "
                     f"{n_failed} trace(s) gave no damping ratio. ζ ranges "
                     f"{responses['zeta_percent'].min():.3g}–"
                     f"{responses['zeta_percent'].max():.3g} %, f_n "
                     f"{responses['f_n'].min():.3g}–{responses['f_n'].max():.3g} Hz.")]
    blocks += _forced_examples(out, responses, fig_dir) if cfd else \
        _decay_examples(out, responses, fig_dir)
    blocks += _fit_blocks(out, responses, fig_dir)
    blocks += _cfd_comparison_blocks(out, responses, fig_dir) if cfd else _comparison_blocks(out)
    generated = sorted(p.name for p in out.glob("zeta_model.*") if p.suffix != ".json")
    blocks += [("h2", "6. Generated code"),
               ("p", "From zeta_model.json by rsm.codegen: " + ", ".join(generated) + ".")]
    if metrics is not None:
        blocks += _simulation_blocks(out, metrics, fig_dir)
    return blocks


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
