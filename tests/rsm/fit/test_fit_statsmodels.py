"""rsm.fit agrees with statsmodels (an independent implementation) to 1e-9 on random designs:
OLS coefficients, Type III ANOVA (anova_lm typ=3, sum-to-zero block coding; the Block row against
the sequential typ=1 table with blocks first) and OLSInfluence."""

import numpy as np
import pandas as pd
import pytest
import statsmodels.api as sm
import statsmodels.formula.api as smf
from statsmodels.stats.outliers_influence import OLSInfluence

import rsm

FACTORS = [rsm.Factor("a", -1, 1), rsm.Factor("b", -1, 1), rsm.Factor("c", -1, 1)]
FORMULA_TERMS = {"a": "a", "b": "b", "c": "c", "a*b": "a:b", "a*c": "a:c", "b*c": "b:c",
                 "a^2": "I(a ** 2)", "b^2": "I(b ** 2)", "c^2": "I(c ** 2)"}


def random_runs(seed: int, n: int, blocks: int) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (n, 3))
    y = (5 + x @ [1.0, -0.5, 0.3] + 0.8 * x[:, 0] * x[:, 1] - 0.6 * x[:, 2] ** 2
         + rng.normal(0, 0.3, n))
    d = pd.DataFrame(x, columns=["a", "b", "c"])
    d["block"] = np.arange(n) % blocks + 1
    d["y"] = y + 0.7 * d["block"]
    return d


@pytest.mark.parametrize("seed,n,blocks", [(1, 20, 1), (2, 24, 2), (3, 30, 3)])
def test_quadratic_matches_statsmodels(seed, n, blocks):
    d = random_runs(seed, n, blocks)
    block = "block" if blocks > 1 else None
    ours = rsm.fit(d, "y", FACTORS, model="quadratic", block=block)
    rhs = " + ".join(FORMULA_TERMS.values())
    formula = f"y ~ {'C(block, Sum) + ' if block else ''}{rhs}"
    ref = smf.ols(formula, d).fit()
    coef = ours.coefficient_table()["coef"]
    assert coef["Intercept"] == pytest.approx(ref.params["Intercept"], abs=1e-9)
    for ours_label, sm_label in FORMULA_TERMS.items():
        assert coef[ours_label] == pytest.approx(ref.params[sm_label], abs=1e-9)
        assert ours.coefficient_table().loc[ours_label, "std_error"] == pytest.approx(
            ref.bse[sm_label], abs=1e-9)
    typ3 = sm.stats.anova_lm(ref, typ=3)
    for ours_label, sm_label in FORMULA_TERMS.items():
        assert ours.anova.loc[ours_label, "SS"] == pytest.approx(typ3.loc[sm_label, "sum_sq"],
                                                                 abs=1e-9)
        assert ours.anova.loc[ours_label, "F"] == pytest.approx(typ3.loc[sm_label, "F"], rel=1e-9)
        assert ours.anova.loc[ours_label, "p"] == pytest.approx(typ3.loc[sm_label, "PR(>F)"],
                                                                abs=1e-9)
    if block:
        # blocks removed first: the sequential (Type I) SS with the blocks entered first
        typ1 = sm.stats.anova_lm(ref, typ=1)
        assert ours.anova.loc["Block", "SS"] == pytest.approx(
            typ1.loc["C(block, Sum)", "sum_sq"], abs=1e-9)
    assert ours.anova.loc["Residual", "SS"] == pytest.approx(ref.ssr, abs=1e-9)
    infl = OLSInfluence(ref)
    diag = ours.diagnostics
    np.testing.assert_allclose(diag["leverage"], infl.hat_matrix_diag, atol=1e-9)
    np.testing.assert_allclose(diag["int_studentized"], infl.resid_studentized_internal,
                               atol=1e-9)
    np.testing.assert_allclose(diag["ext_studentized"], infl.resid_studentized_external,
                               atol=1e-9)
    np.testing.assert_allclose(diag["cooks_d"], infl.cooks_distance[0], atol=1e-9)
    np.testing.assert_allclose(diag["dffits"], infl.dffits[0], atol=1e-9)
    dfb = pd.DataFrame(infl.dfbetas, columns=ref.params.index)
    for ours_label, sm_label in FORMULA_TERMS.items():
        np.testing.assert_allclose(diag[f"dfbetas[{ours_label}]"], dfb[sm_label], atol=1e-9)
    if not block:
        assert ours.stats["r2"] == pytest.approx(ref.rsquared, abs=1e-9)
        assert ours.stats["adj_r2"] == pytest.approx(ref.rsquared_adj, abs=1e-9)
        assert ours.anova.loc["Model", "F"] == pytest.approx(ref.fvalue, rel=1e-9)


def test_prediction_intervals_match_statsmodels():
    d = random_runs(7, 25, 1)
    ours = rsm.fit(d, "y", FACTORS, model="quadratic")
    ref = smf.ols("y ~ " + " + ".join(FORMULA_TERMS.values()), d).fit()
    new = pd.DataFrame({"a": [0.1, -0.7], "b": [0.5, 0.2], "c": [-0.3, 0.9]})
    frame = ref.get_prediction(new).summary_frame(alpha=0.05)
    conf = ours.predict(new, interval="confidence")
    pred = ours.predict(new, interval="prediction")
    np.testing.assert_allclose(conf["prediction"], frame["mean"], atol=1e-9)
    np.testing.assert_allclose(conf[["lower", "upper"]], frame[["mean_ci_lower", "mean_ci_upper"]],
                               atol=1e-9)
    np.testing.assert_allclose(pred[["lower", "upper"]], frame[["obs_ci_lower", "obs_ci_upper"]],
                               atol=1e-9)
