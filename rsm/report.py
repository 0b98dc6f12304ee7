"""The fit report: a standalone HTML page of a :class:`rsm.FitResult`, in Design-Expert's order.

:func:`html` writes the overview, ANOVA, fit statistics, coefficients and equations, the
canonical analysis, point prediction, confirmation and optimisation sections
(:mod:`rsm.report_analyses`), the selection steps, the fit summary and the graphs. The HTML
building blocks live in :mod:`rsm.report_blocks` and are importable from here too (the
drill-string reports use them).

Examples
--------
>>> import pandas as pd
>>> print(table_html(pd.DataFrame({"<b>": [1.5]})))  # doctest: +ELLIPSIS
<div class="scroll"><table class="dataframe data">...&lt;b&gt;...
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from rsm.errors import RsmError
from rsm.report_blocks import (
    CSS_PX_PER_INCH,
    LONG_CELL,
    STYLE,
    FigureWriter,
    display_table,
    esc,
    facts_html,
    figure_html,
    figures_folder,
    figures_html,
    page,
    paragraphs_html,
    section,
    slug,
    table_html,
    text_html,
    write_page,
)

if TYPE_CHECKING:
    from rsm.fit.confirm import Confirmation
    from rsm.fit.prediction import PointPrediction
    from rsm.fit.result import FitResult
    from rsm.optimization.result import OptimizationResult

__all__ = [
    "html", "interpretation", "esc", "table_html", "display_table", "figure_html",
    "figures_html", "slug", "FigureWriter", "text_html", "paragraphs_html", "facts_html",
    "section", "page", "write_page", "figures_folder", "STYLE", "LONG_CELL",
    "CSS_PX_PER_INCH",
]


COEF_HEADERS = {"coef": "Coefficient Estimate", "df": "df", "std_error": "Standard Error",
                "ci_low": "95% CI Low", "ci_high": "95% CI High", "t": "t-value",
                "p": "p-value", "vif": "VIF"}
ACTUAL_HEADERS = {"coef": "Coefficient", "std_error": "Standard Error", "ci_low": "95% CI Low",
                  "ci_high": "95% CI High"}
SUMMARY_HEADERS = {"SS": "Sum of Squares", "df": "df",
                   "F": "F-value", "p": "Sequential p-value", "lof_p": "Lack of Fit p-value",
                   "adj_r2": "Adjusted R²", "pred_r2": "Predicted R²", "remark": ""}
STEP_HEADERS = {"action": "Action", "term": "Term", "p": "p-value", "criterion": "Criterion"}
#: At most this many one-factor and interaction plots in a report.
MAX_MODEL_GRAPHS = 6


def _pct(p: float) -> str:
    return f"{100 * p:.2f}%" if p >= 1e-4 else "0.01%"


def interpretation(result: FitResult) -> dict[str, str]:
    """Design-Expert's plain-language notes on the Model, Lack of Fit, R² agreement and precision.

    >>> import rsm
    >>> data = rsm.datasets.load("montgomery_11_2")
    >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)])
    >>> print(interpretation(res)["model"])  # doctest: +NORMALIZE_WHITESPACE
    The Model F-value of 79.85 implies the model is significant. There is only a 0.01%
    chance that an F-value this large could occur due to noise.
    """
    a, s, out = result.anova, result.stats, {}
    if "Model" in a.index and not math.isnan(a.loc["Model", "p"]):
        f, p = a.loc["Model", "F"], a.loc["Model", "p"]
        if p < 0.05:
            out["model"] = (f"The Model F-value of {f:.2f} implies the model is significant. "
                            f"There is only a {_pct(p)} chance that an F-value this large could "
                            "occur due to noise.")
        else:
            out["model"] = (f"The Model F-value of {f:.2f} implies the model is not significant "
                            f"relative to the noise (a {_pct(p)} chance that an F-value this "
                            "large could occur due to noise).")
    if "Lack of Fit" in a.index and math.isnan(a.loc["Lack of Fit", "p"]):
        out["lack_of_fit"] = ("The Lack of Fit is not computable: the pure error is zero (the "
                              "replicated runs gave identical responses), so there is no noise "
                              "to test the model's misfit against.")
    elif "Lack of Fit" in a.index:
        f, p = a.loc["Lack of Fit", "F"], a.loc["Lack of Fit", "p"]
        verdict = "significant" if p < 0.10 else "not significant"
        out["lack_of_fit"] = (
            f"The Lack of Fit F-value of {f:.2f} implies the Lack of Fit is {verdict} relative to "
            f"the pure error (a {_pct(p)} chance that a Lack of Fit F-value this large could "
            "occur due to noise)" + ("; a model that fits is wanted." if p < 0.10
                                     else "; good: we want the model to fit."))
    adj, pred = s.get("adj_r2"), s.get("pred_r2")
    if adj is not None and pred is not None:
        if abs(adj - pred) < 0.2:
            out["r2"] = (f"The Predicted R² of {pred:.4f} is in reasonable agreement with the "
                         f"Adjusted R² of {adj:.4f}; i.e. the difference is less than 0.2.")
        else:
            out["r2"] = (f"The Predicted R² of {pred:.4f} is not as close to the Adjusted R² of "
                         f"{adj:.4f} as one might normally expect (difference above 0.2): "
                         "consider model reduction, a response transformation or outliers.")
    elif s.get("note"):
        out["r2"] = s["note"] + "."
    adeq = s.get("adeq_precision")
    if adeq is not None and math.isfinite(adeq):
        out["precision"] = (f"Adeq Precision measures the signal to noise ratio; a ratio "
                            f"greater than 4 is desirable. The ratio of {adeq:.3f} indicates "
                            + ("an adequate signal." if adeq > 4 else "an inadequate signal."))
    return out


def _overview_facts(result: FitResult) -> dict[str, str]:
    from rsm.fit.result import format_number, format_p

    a, s, facts = result.anova, result.stats, {}
    if "Model" in a.index and not math.isnan(a.loc["Model", "p"]):
        p = a.loc["Model", "p"]
        facts["Model"] = (f"F {a.loc['Model', 'F']:.4g}, p {format_p(p)} "
                          f"({'significant' if p < 0.05 else 'not significant'})")
    if "Lack of Fit" in a.index:
        p = a.loc["Lack of Fit", "p"]
        verdict = "significant" if p < 0.10 else "not significant"
        facts["Lack of Fit"] = ("not computable (pure error is zero)" if math.isnan(p)
                                else f"p {format_p(p)} ({verdict})")
    labels = {"r2": "R²", "adj_r2": "Adjusted R²", "pred_r2": "Predicted R²",
              "adeq_precision": "Adeq Precision", "std_dev": "Std. Dev.", "cv_percent": "C.V. %"}
    for key, label in labels.items():
        if key in s:
            facts[label] = "undefined" if s[key] is None else format_number(s[key])
    if "n_runs" in result.model.statistics:
        facts["Runs"] = str(result.model.statistics["n_runs"])
    facts["Terms"] = str(len(result.terms) - 1) + " + intercept"
    return facts


def _main_pair(result: FitResult) -> list[str]:
    """The factors of the strongest model terms (largest F), strongest first."""
    from rsm.terms import parse_term

    names = result.model.factor_names
    score = dict.fromkeys(names, 0.0)
    a = result.anova
    for term in result.terms[1:]:
        f = a.loc[term, "F"] if term in a.index and "F" in a.columns else 0.0
        for name, e in zip(names, parse_term(term, names), strict=True):
            if e:
                score[name] = max(score[name], 0.0 if f != f else float(f))
    return sorted(names, key=lambda n: -score[n])


def _is_two_level(result: FitResult) -> bool:
    """Every run at the factorial corners (coded ±1) or at the centre: effects make sense."""
    import numpy as np

    x = result.data.coded
    corner = np.all(np.isclose(np.abs(x), 1.0), axis=1)
    centre = np.all(np.isclose(x, 0.0), axis=1)
    return bool(np.all(corner | centre)) and int(corner.sum()) >= 4


def _graph_sections(result: FitResult, figures: FigureWriter) -> list[str]:
    from rsm import effect_graphs, model_graphs, plots
    from rsm.fit.boxcox import box_cox_of
    from rsm.terms import parse_term

    out = []
    diag = [figures.html(f, name) for name, f in plots.diagnostic_figures(result).items()]
    out.append(section("Diagnostics", paragraphs_html([
        "Externally studentized residuals on the fitted scale; runs beyond ±3 are outliers "
        "(red dashed lines). Leverage above 2p/n and Cook's distance above 1 mark influential "
        "runs."]) + figures_html(diag)))
    try:
        bc = box_cox_of(result)
    except RsmError as exc:
        out.append(section("Box-Cox plot for power transforms", paragraphs_html([
            f"Not available: {exc}."])))
    else:
        out.append(section("Box-Cox plot for power transforms", paragraphs_html([str(bc)])
                           + figures_html([figures.html(plots.box_cox_plot(bc), "Box-Cox")])))
    names = result.model.factor_names
    graphs = [figures.html(model_graphs.perturbation(result), "Perturbation")]
    graphs += [figures.html(model_graphs.one_factor(result, n), f"One factor: {n}")
               for n in _main_pair(result)[:MAX_MODEL_GRAPHS]]
    pairs = [t for t in result.terms[1:] if sum(1 for e in parse_term(t, names) if e) == 2
             and max(parse_term(t, names)) == 1]
    for term in pairs[:MAX_MODEL_GRAPHS]:
        x, trace = (n for n, e in zip(names, parse_term(term, names), strict=True) if e)
        graphs.append(figures.html(model_graphs.interaction(result, x, trace),
                                   f"Interaction: {x} × {trace}"))
    if len(names) >= 2:
        x, y = _main_pair(result)[:2]
        graphs.append(figures.html(plots.surface(result, x, y), f"Surface: {x} × {y}"))
    out.append(section("Model graphs", paragraphs_html([
        "Predictions (back-transformed) with 95 % confidence bands; factors not shown are held "
        "at their centre."]) + figures_html(graphs)))
    if _is_two_level(result):
        from rsm.fit.effects import effects

        try:
            eff = effects(pd.DataFrame(result.data.actual, columns=list(names))
                          .assign(**{result.response: result.data.y}), result.response,
                          result.model.factors, response_unit=result.model.response_unit)
        except RsmError:
            eff = None
        if eff is not None:
            table = display_table(eff.table, {"effect": "Effect", "coefficient": "Coefficient",
                                              "t": "t-value (effect / PSE)",
                                              "contribution_percent": "Contribution %"})
            out.append(section("Effects (two-level factorial, Lenth's method)", paragraphs_html([
                f"PSE {eff.pse:.4g}, margin of error ME {eff.me:.4g}, simultaneous margin SME "
                f"{eff.sme:.4g} (alpha {eff.alpha:g}); likely active: "
                f"{', '.join(eff.active()) or 'none'}."]) + table_html(table)
                + figures_html([figures.html(effect_graphs.half_normal(eff), "Half-normal plot"),
                                figures.html(effect_graphs.pareto(eff), "Pareto chart")])))
    return out


def html(result: FitResult, path: str | os.PathLike, title: str | None = None, force: bool = False,
         plots: bool = True, figures_dir: str | os.PathLike | None = None,
         predictions: PointPrediction | None = None, confirmation: Confirmation | None = None,
         optimization: OptimizationResult | None = None, progress: bool = False) -> Path:
    """Write the fit report of a :class:`rsm.FitResult` to ``path`` and return the path.

    An overview first (the model, its key statistics, the equation in actual units
    and the main contour plot), then the ANOVA with Design-Expert's notes, fit
    statistics, coefficients, equations, the canonical analysis (a first- or second-order
    model), the point prediction, confirmation and optimisation when their results are
    given (:func:`rsm.fit.prediction.point_prediction`, :meth:`rsm.FitResult.confirm`,
    :func:`rsm.optimize`), selection steps, the fit summary, diagnostics, Box–Cox, model
    graphs and (for two-level factorials) effects. ``progress`` counts the figures on
    standard error as they are drawn.
    Figures need the runs, so a result loaded from a model file gets the tables
    only. Each figure is also written as a PNG (``figures_dir``, default
    ``<stem>_figures/`` beside the page); nothing is overwritten without ``force``.

    Examples
    --------
    >>> import pathlib, re, tempfile, rsm
    >>> data = rsm.datasets.load("montgomery_11_2")
    >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     doc = html(res, pathlib.Path(tmp) / "yield.html", plots=False).read_text()
    >>> re.findall("<h2>(.*?)</h2>", doc)[:3]
    ['Overview', 'ANOVA (Type III partial sum of squares)', 'Fit statistics']
    """
    from rsm import report_analyses as analyses
    from rsm.fit.result import ANOVA_HEADERS, anova_display, stats_display
    from rsm.plots import contour

    m = result.model
    out = Path(path)
    if out.exists() and not force:
        raise RsmError(f"{out} exists; pass force=True (CLI: --force) to overwrite it")
    drawn = plots and result.has_data
    figures = FigureWriter(figures_folder(out) if figures_dir is None else figures_dir,
                           force=force, progress=progress) if drawn else FigureWriter(None)
    figures.check()
    title = title or f"Response surface for {m.response}"
    head = str(result).split("\n\n", 1)[0]
    overview = [text_html(head)]
    if result.stats or not result.anova.empty:
        overview.append(facts_html(_overview_facts(result)))
    overview.append(text_html(result.equation(coded=False)))
    if drawn and len(m.factors) >= 2:
        x, y = _main_pair(result)[:2]
        overview.append(figures_html([figures.html(contour(result, x, y),
                                                   f"Contour: {x} × {y}")]))
    notes = interpretation(result)
    anova_body = ""
    if not result.anova.empty:
        shown = anova_display(result.anova)
        shown.columns = [c or "Note" for c in ANOVA_HEADERS.values()]
        anova_body = table_html(shown.rename_axis("Source")) + paragraphs_html(
            [notes[k] for k in ("model", "lack_of_fit") if k in notes])
    parts = [
        section("Overview", "".join(overview)),
        section("ANOVA (Type III partial sum of squares)", anova_body) if anova_body else "",
        section("Fit statistics", table_html(stats_display(result.stats).rename(
            columns={"value": "Value"})) + paragraphs_html(
            [notes[k] for k in ("r2", "precision") if k in notes])) if result.stats else "",
        section("Coefficients in terms of coded factors",
                table_html(display_table(result.coefficient_table(), COEF_HEADERS)))
        if m.coefficients_coded is not None else "",
        section("Coefficients in terms of actual factors",
                table_html(display_table(result.coefficient_table(coded=False), ACTUAL_HEADERS,
                                         digits=10))),
        section("Final equations", "".join(
            f"<h3>In terms of {'coded' if c else 'actual'} factors</h3>"
            + text_html(result.equation(coded=c)) for c in (True, False)
            if not c or m.coefficients_coded is not None)),
        analyses.canonical_section(result),
        analyses.prediction_section(predictions) if predictions is not None else "",
        analyses.confirmation_section(confirmation) if confirmation is not None else "",
        analyses.optimization_section(optimization, figures if plots else None)
        if optimization is not None else "",
    ]
    if len(result.steps):
        # p-value selection leaves the criterion (AIC/BIC) empty, criterion selection the p
        headers = {k: v for k, v in STEP_HEADERS.items()
                   if k in ("action", "term") or result.steps[k].notna().any()}
        parts.append(section("Selection steps", table_html(
            display_table(result.steps, headers).rename_axis("Step"))))
    if result.aliased:
        aliased = pd.DataFrame({"Aliased with": {t: ", ".join(f"{c:+.4g} {k}" for k, c in combo)
                                                 for t, combo in result.aliased.items()}})
        parts.append(section("Aliased terms (removed before fitting)", table_html(aliased)))
    if result.has_data:
        summary = result.fit_summary().set_index("source").rename_axis("Sequential test")
        parts.append(section("Fit summary (sequential model comparison)", table_html(
            display_table(summary, SUMMARY_HEADERS, p_columns=("p", "lof_p")))))
    if drawn:
        parts += _graph_sections(result, figures)
    prov = m.provenance
    subtitle = (f"drillrsm {prov.get('version', '')}, {prov.get('created', '')}, "
                f"data sha256 {str(prov.get('data_sha256', ''))[:12]}")
    figures.close()
    return write_page(out, page(title, parts, subtitle), force=force)
