"""Perturbation, one-factor and interaction plots, leverage and residuals-vs-factor plots:
the plotted numbers are the model's, the published diagnostics, and every axis has its unit."""

import numpy as np
import pandas as pd
import pytest

import rsm
from rsm import model_graphs, plots
from rsm.fit.boxcox import box_cox_of

FACTORS = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]


@pytest.fixture(scope="module")
def chem():
    return rsm.fit(rsm.datasets.load("chemreact"), "Yield", FACTORS, block="Block",
                   response_unit="%")


def test_perturbation_lines_pass_through_the_reference_point(chem):
    ax = model_graphs.perturbation(chem).axes[0]
    centre = chem.predict({"Time": [85.0], "Temp": [175.0]})[0]
    for line, f in zip(ax.lines, FACTORS, strict=True):
        x, y = line.get_xdata(), line.get_ydata()
        assert y[len(y) // 2] == pytest.approx(centre, abs=1e-12)
        hi = {"Time": [85.0], "Temp": [175.0]} | {f.name: [f.high]}
        assert x[-1] == 1.0 and y[-1] == pytest.approx(chem.predict(hi)[0], abs=1e-12)
    assert ax.get_xlabel() == "Deviation from reference point (coded units) [1]"
    assert ax.get_ylabel() == "Yield [%]"


def test_one_factor_band_is_the_confidence_interval(chem):
    ax = model_graphs.one_factor(chem, "Temp", hold={"Time": 87.0}).axes[0]
    x = ax.lines[0].get_xdata()
    expected = chem.predict(pd.DataFrame({"Time": 87.0, "Temp": x}), interval="confidence")
    assert ax.lines[0].get_ydata() == pytest.approx(expected["prediction"].to_numpy())
    band = ax.collections[0].get_paths()[0].vertices
    assert band[:, 1].max() == pytest.approx(expected["upper"].max())
    assert band[:, 1].min() == pytest.approx(expected["lower"].min())
    # the axial runs widen the plotted range to the data's Temp 167.93..182.07 degF (MMA Table 7.6)
    assert (x[0], x[-1]) == pytest.approx((167.93, 182.07))
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("Temp [degF]", "Yield [%]")


def test_interaction_lines_differ_by_the_published_interaction(chem):
    ax = model_graphs.interaction(chem, "Time", "Temp").axes[0]
    low, high = ax.lines[0], ax.lines[1]
    x = low.get_xdata()
    i_lo, i_hi = np.argmin(np.abs(x - 80)), np.argmin(np.abs(x - 90))
    assert (x[i_lo], x[i_hi]) == pytest.approx((80, 90), abs=0.5)
    xc = (x[[i_lo, i_hi]] - 85) / 5
    contrast = ((high.get_ydata()[i_hi] - high.get_ydata()[i_lo])
                - (low.get_ydata()[i_hi] - low.get_ydata()[i_lo]))
    # R rsm on ChemReact: x1:x2 = 0.125, so the slopes differ by 2 * 0.125 per coded unit
    assert contrast == pytest.approx(2 * 0.125 * (xc[1] - xc[0]), abs=1e-10)
    assert low.get_label() == "Temp = 170 degF (low)"


def test_leverage_plot_shows_the_published_leverages(chem):
    ax = plots.leverage(chem).axes[0]
    h = ax.lines[0].get_ydata()
    # R rsm (ChemReact): 0.696483 (runs 1-4), 0.238124 (5-7), 0.238066 (8-10), 0.696375 (11-14)
    assert h[[0, 4, 7, 10]] == pytest.approx([0.696483, 0.238124, 0.238066, 0.696375], abs=5e-7)
    assert ax.lines[1].get_ydata()[0] == pytest.approx(7 / 14)  # p/n, 7 fitted columns


def test_residuals_vs_factor_plots_the_studentized_residuals(chem):
    ax = plots.residuals_vs_factor(chem, "Time").axes[0]
    assert ax.lines[0].get_xdata() == pytest.approx(chem.data.actual[:, 0])
    assert ax.lines[0].get_ydata()[1] == pytest.approx(1.536577, abs=5e-7)  # R rsm, run 2
    assert ax.get_xlabel() == "Time [min]"
    with pytest.raises(rsm.RsmError, match="not a factor"):
        plots.residuals_vs_factor(chem, "Pressure")


UNITLESS = {"Run Number", "Term (red: positive, blue: negative effect)"}


def test_every_axis_of_the_report_figures_has_a_unit(chem):
    figs = list(plots.diagnostic_figures(chem).values()) + [
        model_graphs.perturbation(chem), model_graphs.one_factor(chem, "Time"),
        model_graphs.interaction(chem, "Temp", "Time"), plots.contour(chem, "Time", "Temp"),
        plots.box_cox_plot(box_cox_of(chem))]
    for fig in figs:
        for ax in fig.axes:
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                if label:
                    assert "[" in label or label in UNITLESS, label
        assert any(ax.get_ylabel() for ax in fig.axes)


def test_a_transformed_model_labels_the_fitted_scale():
    rng = np.random.default_rng(3)
    data = pd.DataFrame({"A": np.repeat([-1.0, 0.0, 1.0], 4)})
    data["F"] = np.exp(1 + 0.5 * data["A"] + rng.normal(0, 0.05, 12))
    res = rsm.fit(data, "F", [rsm.Factor("A", -1, 1, "Pa")], model="quadratic",
                  transform=rsm.Transform("ln"), response_unit="N")
    assert plots.residuals_vs_predicted(res).axes[0].get_xlabel() == "Predicted ln(F) (F in N)"
    assert model_graphs.one_factor(res, "A").axes[0].get_ylabel() == "F [N]"
