"""Two-level factorial effects and Lenth's margins against published examples, and their plots."""

import numpy as np
import pandas as pd
import pytest
import scipy.stats

import rsm
from rsm import effect_graphs
from rsm.fit.effects import lenth

FACTORS = [rsm.Factor(n, -1, 1) for n in "ABCD"]
# Montgomery, Design and Analysis of Experiments (8th ed.), Example 6.2: filtration rate (gal/h)
# of an unreplicated 2^4 in standard order (1), a, b, ab, ..., abcd.
RATE = [45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96]
# Montgomery Table 6.11 (effect estimates of Example 6.2)
PUBLISHED = {"A": 21.625, "B": 3.125, "C": 9.875, "D": 14.625, "A*B": 0.125, "A*C": -18.125,
             "A*D": 16.625, "B*C": 2.375, "B*D": -0.375, "C*D": -1.125, "A*B*C": 1.875,
             "A*B*D": 4.125, "A*C*D": -1.625, "B*C*D": -2.625, "A*B*C*D": 1.375}


@pytest.fixture(scope="module")
def filtration():
    runs = rsm.factorial(FACTORS, randomize=False).to_frame()
    runs["rate"] = RATE
    return runs, rsm.effects(runs, "rate", FACTORS, response_unit="gal/h")


def test_filtration_effects_match_montgomery(filtration):
    _, eff = filtration
    assert dict(eff.table["effect"]) == pytest.approx(PUBLISHED, abs=1e-9)
    assert list(eff.table.index[:3]) == ["A", "A*C", "A*D"]  # largest |effect| first


def test_filtration_lenth_margins_match_montgomery(filtration):
    _, eff = filtration
    # Montgomery Sec. 6.5 (Lenth's method on Example 6.2): PSE = 1.5 * 1.75 = 2.625,
    # ME = t(0.025, 5) * PSE = 6.75, SME = t(gamma, 5) * PSE = 13.70
    assert eff.pse == pytest.approx(2.625, abs=1e-12)
    assert eff.me == pytest.approx(6.75, abs=0.005)
    assert eff.sme == pytest.approx(13.70, abs=0.005)
    # independent check of the t quantiles (scipy.stats, d = m/3 = 5 df)
    gamma = (1 + 0.95 ** (1 / 15)) / 2
    assert eff.me == pytest.approx(scipy.stats.t.ppf(0.975, 5) * 2.625, rel=1e-12)
    assert eff.sme == pytest.approx(scipy.stats.t.ppf(gamma, 5) * 2.625, rel=1e-12)
    # Montgomery's conclusion: A, C, D, AC and AD are active
    assert eff.active() == ["A", "C", "D", "A*C", "A*D"]


def test_lenth_pse_of_box_hunter_hunter_shrinkage_effects():
    # BH^2 (2nd ed.) p. 267 shrinkage effects as in Lenth's R package unrepx (shnkEff);
    # its documentation prints PSE(shnkEff, method = "Lenth") = 8.9625
    shnk = [6.3375, 6.2125, 2.5875, -5.7375, 0.0375, 7.5125, 0.5375, 6.8875, 4.1625, 24.3875,
            2.9125, 9.0875, 6.7125, -14.1625, 0.7125]
    assert lenth(shnk)[0] == pytest.approx(8.9625, abs=1e-12)


def test_effects_agree_with_statsmodels_saturated_fit(filtration):
    smf = pytest.importorskip("statsmodels.formula.api")
    runs, eff = filtration
    params = smf.ols("rate ~ A*B*C*D", data=runs).fit().params
    for term, value in eff.table["effect"].items():
        assert value == pytest.approx(2 * params[term.replace("*", ":")], abs=1e-9)


def test_a_resolution_v_fraction_estimates_mains_and_two_factor_interactions():
    f = [rsm.Factor(n, -1, 1) for n in "ABCDE"]
    runs = rsm.factorial(f, fraction="V", randomize=False).to_frame()
    x = runs[list("ABCDE")].to_numpy()
    runs["y"] = 10 + 3 * x[:, 0] - 2 * x[:, 1] * x[:, 2] + np.sin(np.arange(16))
    eff = rsm.effects(runs, "y", f)
    assert len(eff.table) == 15  # 16 runs: 5 mains + 10 two-factor interactions
    assert {t.count("*") for t in eff.table.index} == {0, 1}
    assert eff.table.loc["A", "effect"] == pytest.approx(
        2 * np.linalg.lstsq(np.column_stack([np.ones(16), x[:, 0]]), runs["y"], rcond=None)[0][1])


def test_too_few_effects_is_a_clear_error():
    f = [rsm.Factor("A", -1, 1)]
    with pytest.raises(rsm.RsmError, match="Lenth's method needs 3"):
        rsm.effects(pd.DataFrame({"A": [-1.0, 1, -1, 1], "y": [1.0, 2, 1.5, 2.5]}), "y", f)


def test_half_normal_and_pareto_plot_the_effects_and_margins(filtration):
    _, eff = filtration
    hn = effect_graphs.half_normal(eff).axes[0]
    xs = sorted(np.asarray(hn.collections[0].get_offsets())[:, 0].tolist())
    assert xs == pytest.approx(sorted(abs(v) for v in PUBLISHED.values()))
    vlines = [line.get_xdata()[0] for line in hn.lines[1:]]
    assert vlines == pytest.approx([eff.me, eff.sme])
    assert hn.get_xlabel() == "|Effect| on rate [gal/h]"
    assert hn.get_ylabel() == "Half-Normal Probability [%]"
    par = effect_graphs.pareto(eff).axes[0]
    heights = [b.get_height() for b in par.patches]
    assert heights == pytest.approx(list(np.abs(eff.table["effect"]) / 2.625))
    assert [line.get_ydata()[0] for line in par.lines] == pytest.approx(
        [eff.me / eff.pse, eff.sme / eff.pse])
