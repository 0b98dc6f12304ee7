"""The fit report's analysis sections: canonical analysis, point prediction, confirmation and
optimisation (Design-Expert's Post Analysis and Optimization nodes).

Each function returns one section of HTML (built with :mod:`rsm.report`'s blocks), or ``""``
when there is nothing to show. :func:`rsm.report.html` calls them after the coefficient
tables: the canonical analysis always (a first- or second-order model), the others when the
caller hands it the result objects (the CLI's ``fit --at``, ``--confirm-at`` and ``--goal``).

Examples
--------
>>> import rsm
>>> data = rsm.datasets.load("montgomery_11_2")
>>> fit = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)])
>>> "Stationary (actual)" in canonical_section(fit)
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pandas as pd

from rsm.report_blocks import (
    facts_html,
    figures_html,
    paragraphs_html,
    section,
    table_html,
    text_html,
)

if TYPE_CHECKING:
    from rsm.fit.confirm import Confirmation
    from rsm.fit.prediction import PointPrediction
    from rsm.fit.result import FitResult
    from rsm.optimization.result import OptimizationResult
    from rsm.report_blocks import FigureWriter

#: Up to this many points a prediction table has one column per point (a row per quantity),
#: so its width does not grow with the number of intervals (readable at 900 px).
TRANSPOSE_POINTS = 6
#: Interval columns of a point prediction, as the report heads them.
INTERVAL_HEADERS = {"se_mean": "SE Mean", "ci_low": "CI low", "ci_high": "CI high",
                    "se_pred": "SE Pred", "pi_low": "PI low", "pi_high": "PI high",
                    "ti_low": "TI low", "ti_high": "TI high"}


def _unit(text: str) -> str:
    return f" [{text}]" if text else ""


def canonical_section(result: FitResult) -> str:
    """Stationary point, eigen-analysis and nature (second order), or the direction of steepest
    ascent (first order); a one-line note for a model with cubic terms."""
    from rsm.errors import RsmError
    from rsm.fit.canonical import canonical, summary_text, surface_parts

    title = "Canonical analysis"
    try:
        _, _, B = surface_parts(result.model)
    except RsmError as exc:
        return section(title, paragraphs_html([f"Not available: {exc}."]))
    region = result.design_region()
    if not B.any():
        text = summary_text(result.model, region)
        return section("Steepest ascent", text_html(text)) if text else ""
    can = canonical(result.model, region)
    m = result.model
    labels = [f.label() for f in m.factors]
    points = pd.DataFrame({"Stationary (coded)": can.stationary(coded=True).to_numpy(),
                           "Stationary (actual)": can.stationary().to_numpy()}, index=labels)
    if can.ridge_point_coded is not None:
        points["Ridge point (coded)"] = can.ridge_point(coded=True).to_numpy()
        points["Ridge point (actual)"] = can.ridge_point().to_numpy()
    eigen = can.eigen_table()
    eigen.index = labels
    eigen.loc["eigenvalue"] = can.eigenvalues
    blocked = " (blocks averaged)" if m.statistics.get("blocks") else ""
    facts = {"Nature": can.nature,
             f"Predicted {m.response} at the stationary point{blocked}":
                 f"{can.predicted:.6g} {m.response_unit}".rstrip(),
             "Distance from the centre": f"{can.distance:.4g} coded units ("
                                         + ("inside" if can.inside else "outside")
                                         + " the design region)"}
    if can.ridge_predicted is not None:
        facts[f"Predicted {m.response} at the ridge point"] = (
            f"{can.ridge_predicted:.6g} {m.response_unit}".rstrip())
    note = (f"Eigenvalues with |λ| below {can.threshold:.4g} (0.1 × the largest, R rsm's "
            "default) count as zero. On a ridge the stationary point is far away or "
            "meaningless; the ridge point (R rsm's altered stationary point) is the centre of the "
            "surviving canonical directions nearest the design centre, and `drillrsm canonical "
            "--ridge` gives the path of Hoerl's ridge analysis.")
    return section(title, facts_html(facts) + table_html(points.rename_axis("Factor"))
                   + table_html(eigen.rename_axis("Eigenvectors (coded)"))
                   + paragraphs_html([note]))


def prediction_table(pp: PointPrediction) -> pd.DataFrame:
    """Settings (actual and coded), ŷ and the intervals of a point prediction, one row per
    point, headed for the report."""
    m = pp.model
    frame = pp.points.copy()
    frame.columns = [f.label() for f in m.factors]
    coded = pp.coded
    for f in m.factors:
        frame[f"{f.name} (coded)"] = coded[f.name].to_numpy()
    frame[f"Predicted {m.response}{_unit(m.response_unit)}"] = pp.predicted
    if pp.se_mean is not None:
        pct = f"{100 * pp.level:g}% "
        for key, head in INTERVAL_HEADERS.items():
            frame[(pct + head) if "SE" not in head else head] = getattr(pp, key)
    return frame


def prediction_section(pp: PointPrediction) -> str:
    """Design-Expert's Point Prediction at the given settings."""
    notes = []
    if pp.se_mean is None:
        notes.append("No intervals: the model carries no covariance matrix or residual SD.")
    else:
        notes.append(f"CI: the mean response; PI: one new run; TI: "
                     f"{100 * pp.confidence:g}% confidence that it covers "
                     f"{100 * pp.proportion:g}% of the runs. Bounds are computed on the fitted "
                     "scale and back-transformed.")
    return section("Point prediction", _upright(prediction_table(pp), "Point")
                   + paragraphs_html(notes))


def _upright(table: pd.DataFrame, what: str) -> str:
    """A few rows as columns (one per row, headed ``<what> 1``, ...), else the table as is."""
    if len(table) > TRANSPOSE_POINTS:
        return table_html(table.rename_axis(what))
    wide = table.T
    wide.columns = [f"{what} {i}" for i in table.index]
    return table_html(wide.rename_axis("Quantity"))


def confirmation_section(c: Confirmation) -> str:
    """Design-Expert's Confirmation: the PI for the mean of n runs, the TI and the verdict."""
    m = c.model
    row = {**{f.label(): c.point[f.name] for f in m.factors},
           **{f"{f.name} (coded)": f.to_coded(c.point[f.name]) for f in m.factors},
           f"Predicted {m.response}{_unit(m.response_unit)}": c.predicted,
           "SE Mean": c.se_mean, "n": c.n,
           f"{100 * c.level:g}% PI low": c.pi_low, f"{100 * c.level:g}% PI high": c.pi_high,
           f"{100 * c.level:g}% TI low": c.ti_low, f"{100 * c.level:g}% TI high": c.ti_high}
    if c.observed_mean is not None:
        row[f"Data mean{_unit(m.response_unit)}"] = c.observed_mean
    notes = [f"The mean of {c.n} confirmation run(s) should fall inside the "
             f"{100 * c.level:g}% prediction interval; the tolerance interval covers "
             f"{100 * c.proportion:g}% of single runs with {100 * c.confidence:g}% confidence."]
    if c.confirmed is not None:
        notes.append(f"The data mean {c.observed_mean:.6g} lies "
                     + ("inside the prediction interval: the model is confirmed."
                        if c.confirmed else "OUTSIDE the prediction interval: the model is not "
                        "confirmed at this setting."))
    table = pd.DataFrame({"Value": pd.Series(row, dtype=object)}).rename_axis("Quantity")
    return section("Confirmation", table_html(table) + paragraphs_html(notes))


def optimization_section(opt: OptimizationResult, figures: FigureWriter | None = None,
                         axes: tuple[str, str] | None = None) -> str:
    """Goals, the ranked solutions with the CI and PI at each, and (with ``figures`` and two
    factors) the desirability contour."""
    from rsm.optimization import plots

    units = {f.name: f.unit for f in opt.factors}
    units.update({m.response: m.response_unit for m in opt.models})
    goals = paragraphs_html([g.describe(units.get(g.name, "")) for g in opt.goals])
    if not opt.found:
        unmet = opt.unmet()
        return section("Optimization", goals + paragraphs_html([
            "No solution found: the overall desirability is 0 at every point searched, so no "
            "setting in the region meets " + (f"the limits of {', '.join(unmet)}" if unmet
                                              else "all the goals") + "."]))
    shown = opt.solutions[[c for c in opt.solutions.columns if not c.startswith("d_")]]
    intervals = opt.intervals()
    heads = {"ci_low": "95% CI low", "ci_high": "95% CI high", "pi_low": "95% PI low",
             "pi_high": "95% PI high"}
    intervals = intervals.rename(columns={f"{m.response}_{k}": f"{m.response} {head}"
                                          for m in opt.models for k, head in heads.items()})
    shown = shown.join(intervals)
    shown = shown.rename(columns={**{f.name: f.label() for f in opt.factors},
                                  **{m.response: m.response + _unit(m.response_unit)
                                     for m in opt.models}, "desirability": "Desirability"})
    body = goals + table_html(shown.rename_axis("Solution")) + paragraphs_html([
        f"Solution 1 is selected (highest desirability, {opt.desirability:.3f}). CI/PI: 95% "
        "confidence interval of the mean and prediction interval of one run at each solution; "
        f"{opt.starts} local searches from a random screen, seed {opt.seed}."])
    if figures is not None and len(opt.factors) >= 2:
        x, y = axes or (opt.factors[0].name, opt.factors[1].name)
        body += figures_html([figures.html(plots.desirability_contour(opt, x, y),
                                           f"Desirability: {x} × {y}")])
    return section("Optimization", body)
