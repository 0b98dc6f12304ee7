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
