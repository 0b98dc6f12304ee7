"""Fit plots and the standalone HTML report (embedded PNGs, every user string escaped)."""

import base64
import re

import pandas as pd
import pytest
from matplotlib.figure import Figure

import rsm
from rsm import plots


@pytest.fixture(scope="module")
def chem():
    data = pd.read_csv(rsm.datasets.path("chemreact"))
    f = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]
    return rsm.fit(data, "Yield", f, block="Block")


def test_every_plot_is_a_figure(chem):
    data = pd.read_csv(rsm.datasets.path("chemreact"))
    bc = rsm.box_cox(data, "Yield", list(chem.model.factors), block="Block")
    figs = [plots.predicted_vs_actual(chem), plots.normal_probability(chem),
            plots.residuals_vs_predicted(chem), plots.residuals_vs_run(chem),
            plots.cooks_distance(chem), plots.box_cox_plot(bc),
            plots.contour(chem, "Time", "Temp", hold={}), plots.surface(chem, "Temp", "Time")]
    assert all(isinstance(f, Figure) for f in figs)
    # the residual plots show the externally studentized residuals (run 2: 1.536577, R rsm)
    y = figs[3].axes[0].lines[0].get_ydata()
    assert y[1] == pytest.approx(1.536577, abs=5e-7)
    with pytest.raises(rsm.RsmError, match="not a factor"):
        plots.contour(chem, "Time", "Pressure")


def test_report_embeds_pngs_and_escapes_user_strings(tmp_path):
    rng = pd.Series(range(12), dtype=float)
    data = pd.DataFrame({"a": (rng % 3) - 1, "b": ((rng // 3) % 4) / 1.5 - 1,
                         "y": 2 + (rng % 3) + 0.1 * rng})
    f = [rsm.Factor("a", -1, 1, "<i>kg</i>"), rsm.Factor("b", -1, 1, "m&s")]
    res = rsm.fit(data, "y", f, model="linear", response_unit="<script>x</script>")
    path = rsm.report.html(res, tmp_path / "r.html", title="<b>Title</b> & co")
    text = path.read_text()
    assert "<b>Title</b>" not in text and "&lt;b&gt;Title&lt;/b&gt; &amp; co" in text
    assert "<script>" not in text and "<i>kg</i>" not in text
    images = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)
    assert len(images) >= 5
    assert base64.b64decode(images[0])[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(rsm.RsmError, match="exists"):
        rsm.report.html(res, path)


def test_report_of_a_loaded_model_has_tables_only(chem, tmp_path):
    loaded = rsm.load_model(chem.save(tmp_path / "m.json"))
    text = rsm.report.html(loaded, tmp_path / "r.html").read_text()
    assert "ANOVA" in text and "data:image/png" not in text


def test_published_model_loads_prints_and_reports(tmp_path):
    # Galagedarage Don & Rideout (2022) Eq. 7: actual coefficients only, no statistics
    res = rsm.load_model(rsm.datasets.path("models/drag_eq7"))
    assert str(res).count("Final equation in terms of actual factors") == 1
    assert "coded factors" not in str(res)
    text = rsm.report.html(res, tmp_path / "eq7.html").read_text()
    assert "1/sqrt(F_axial + 6) =" in text
    with pytest.raises(rsm.RsmError, match="actual-unit coefficients only"):
        res.coefficients(coded=True)


def _visible_text(doc: str) -> str:
    """The page without its embedded images and markup."""
    return re.sub(r"<[^>]+>", " ", re.sub(r'src="data:[^"]*"', "", doc))


@pytest.fixture(scope="module")
def chem_report(tmp_path_factory):
    f = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]
    res = rsm.fit(rsm.datasets.load("chemreact"), "Yield", f, block="Block", response_unit="%")
    path = tmp_path_factory.mktemp("report") / "chem.html"
    return res, path, rsm.report.html(res, path).read_text()


def test_report_prints_p_values_and_notes_as_design_expert(chem_report):
    _, _, doc = chem_report
    text = _visible_text(doc)
    assert "&lt; 0.0001" in text  # Model p 3.3e-8 (R rsm) is printed as Design-Expert does
    assert not re.search(r"\d\.\d+e-\d", text)  # no 1e-8 style numbers anywhere
    anova = doc.split('id="anova', 1)[1].split("</section>", 1)[0]
    assert re.search(r"Model</td>.*?significant</td>", anova, re.S)
    # ChemReact lack of fit p 0.6851 (R rsm): not significant
    assert re.search(r"Lack of Fit</td>.*?0\.6851</td>\s*<td[^>]*>not significant", anova, re.S)
    assert "The Model F-value of" in text and "implies the model is significant" in text


def test_report_has_no_internal_names(chem_report):
    _, _, doc = chem_report
    text = _visible_text(doc)
    for internal in ("adj_r2", "pred_r2", "std_error", "ci_low", "lof_p", "cv_percent",
                     "adeq_precision", "None", "nan", "Block[", "remark"):
        assert internal not in text, internal


def test_report_opens_with_an_overview_of_model_statistics_equation_and_plot(chem_report):
    res, _, doc = chem_report
    sections = re.findall(r'<section id="([^"]+)"><h2>(.*?)</h2>(.*?)</section>', doc, re.S)
    slug, title, body = sections[0]
    assert title == "Overview"
    assert "R²" in body and "Predicted R²" in body and "Adeq Precision" in body
    assert "Yield =" in body and "* Time^2" in body  # the equation in actual factors
    assert body.count("data:image/png") == 1 and "Contour" in body
    assert '<nav class="toc">' in doc and 'href="#overview"' in doc


def test_report_tables_scroll_and_figures_fit_the_column(chem_report):
    _, _, doc = chem_report
    assert doc.count("<table") == doc.count('<div class="scroll"><table')
    assert "figure img { max-width: 100%; height: auto;" in doc
    assert 'name="viewport"' in doc


def test_report_writes_every_figure_as_a_print_resolution_png(chem_report):
    from PIL import Image

    _, path, doc = chem_report
    folder = path.with_name("chem_figures")
    pngs = sorted(folder.glob("*.png"))
    assert len(pngs) == doc.count("data:image/png")
    names = {p.stem for p in pngs}
    assert {"box-cox", "perturbation", "leverage-vs-run", "residuals-vs-time",
            "interaction-time-temp", "contour-time-temp"} <= names
    for p in pngs:
        dpi = Image.open(p).info["dpi"]
        assert min(dpi) >= 199.9, (p.name, dpi)


def test_report_refuses_to_overwrite_its_figures(chem_report, tmp_path):
    res, _, _ = chem_report
    (tmp_path / "r_figures").mkdir()
    (tmp_path / "r_figures" / "mine.png").write_bytes(b"x")
    with pytest.raises(rsm.RsmError, match="already holds figures"):
        rsm.report.html(res, tmp_path / "r.html")
    assert not (tmp_path / "r.html").exists()
    rsm.report.html(res, tmp_path / "r.html", force=True)
    assert (tmp_path / "r_figures" / "mine.png").read_bytes() == b"x"


def test_report_of_a_two_level_factorial_shows_effects(tmp_path):
    f = [rsm.Factor(n, -1, 1) for n in "ABCD"]
    runs = rsm.factorial(f, randomize=False).to_frame()
    # Montgomery (8th ed.) Example 6.2 filtration rate; the reduced model A, C, D, AC, AD
    runs["rate"] = [45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96]
    res = rsm.fit(runs, "rate", f, model="A,C,D,A:C,A:D", response_unit="gal/h")
    doc = rsm.report.html(res, tmp_path / "f.html").read_text()
    effects = doc.split('id="effects', 1)[1]
    assert "PSE 2.625" in effects and "ME 6.748" in effects and "SME 13.7" in effects
    assert "Half-normal plot" in effects and "Pareto chart" in effects


def _section(doc, title):
    start = doc.index(f"<h2>{title}</h2>")
    return doc[start:doc.index("</section>", start)]


def test_report_sections_for_canonical_prediction_confirmation_and_optimization(chem, tmp_path):
    from rsm.fit.prediction import point_prediction

    pp = point_prediction(chem.model, {"Time": [86.86147699], "Temp": [176.671901]})
    conf = chem.confirm({"Time": 86.9, "Temp": 176.7}, n=3, observed=[82.4, 81.9, 82.6])
    opt = rsm.optimize([chem], ["Yield:maximize"])
    doc = rsm.report.html(chem, tmp_path / "r.html", predictions=pp, confirmation=conf,
                          optimization=opt).read_text()
    heads = re.findall("<h2>(.*?)</h2>", doc)
    assert heads.index("Final equations") < heads.index("Canonical analysis") < heads.index(
        "Point prediction") < heads.index("Confirmation") < heads.index("Optimization")
    # R rsm canonical(ChemReact, Block + SO): xs 0.3722953975 0.3343802034 (coded),
    # Time 86.86147699, Temp 176.671901; eigenvalues -0.923302713 -1.318694893
    can = _section(doc, "Canonical analysis")
    for text in ("0.372295", "0.33438", "86.8615", "176.672", "-0.923303", "-1.31869",
                 "maximum", "blocks averaged"):
        assert text in can, text
    # R at the stationary point (tests/rsm/reference/interval_reference.R): fit 82.13684042,
    # CI 81.98023021–82.29345062, PI 81.72039995–82.55328088
    pred = _section(doc, "Point prediction")
    for text in ("82.1368", "81.9802", "82.2935", "81.7204", "82.5533"):
        assert text in pred, text
    confirmation = _section(doc, "Confirmation")
    assert "inside the prediction interval: the model is confirmed" in confirmation
    optimization = _section(doc, "Optimization")
    assert "maximize [75.6, 84.3]" in optimization  # the observed range, MMA-C Table 7.6
    assert "Yield 95% PI low" in optimization and "81.7204" in optimization
    assert "desirability-time-temp.png" in optimization


def test_report_of_a_cubic_says_why_there_is_no_canonical_analysis(tmp_path):
    eq6 = rsm.load_model(rsm.datasets.path("models/zeta_eq6"))
    doc = rsm.report.html(eq6, tmp_path / "eq6.html").read_text()
    assert "Not available: the model of &#x27;zeta&#x27; has actual-unit coefficients" in doc


def test_lack_of_fit_with_zero_pure_error_is_not_computable():
    # a deterministic computer experiment: the replicated centre runs are identical, so the
    # pure error is zero and the Lack of Fit has no F test (Design-Expert: "not computable")
    import math

    import numpy as np

    from rsm.fit.anova import NOT_COMPUTABLE
    from rsm.report import interpretation

    x1, x2 = np.meshgrid([-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0])
    frame = pd.DataFrame({"A": np.append(x1.ravel(), [0.0, 0.0]),
                          "B": np.append(x2.ravel(), [0.0, 0.0])})
    frame["y"] = 3 + frame["A"] + 0.5 * frame["B"] ** 2 + 0.2 * frame["A"] ** 3
    res = rsm.fit(frame, "y", [rsm.Factor("A", -1, 1), rsm.Factor("B", -1, 1)], model="linear")
    lof = res.anova.loc["Lack of Fit"]
    assert math.isnan(lof["F"]) and math.isnan(lof["p"]) and lof["note"] == NOT_COMPUTABLE
    assert res.anova.loc["Pure Error", "SS"] == 0.0
    assert "not computable" in interpretation(res)["lack_of_fit"]
    assert "F-value" not in interpretation(res)["lack_of_fit"]


def test_report_counts_its_figures_on_stderr_when_asked(chem, tmp_path, capsys):
    rsm.report.html(chem, tmp_path / "r.html", progress=True)
    err = capsys.readouterr().err
    assert re.search(r"report: \d+figure", err)
