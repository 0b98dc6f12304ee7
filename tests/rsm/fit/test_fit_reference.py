"""rsm.fit reproduces the published analyses of ChemReact and Montgomery Example 11.2.

Sources (numbers copied into shared/reference/rsm-definitions.md):
- ChemReact: Myers, Montgomery & Anderson-Cook, Response Surface Methodology, 3rd ed.,
  Table 7.6; the same analysis in R package rsm (Lenth), `rsm(Yield ~ Block + SO(x1, x2))`.
- Montgomery, Design and Analysis of Experiments, Example 11.2 (CCD, alpha = sqrt 2).
"""

import numpy as np
import pandas as pd
import pytest

import rsm

TIME, TEMP = rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")


@pytest.fixture(scope="module")
def chemreact():
    data = pd.read_csv(rsm.datasets.path("chemreact"))
    return rsm.fit(data, "Yield", [TIME, TEMP], model="quadratic", block="Block")


@pytest.fixture(scope="module")
def montgomery():
    data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    return rsm.fit(data, "Yield", [TIME, TEMP], model="quadratic")


def test_chemreact_coefficients_match_r_rsm(chemreact):
    c = chemreact.coefficient_table()["coef"]
    # R rsm uses treatment coding (Block 1 is the baseline); we use sum-to-zero, so
    # R's intercept is ours + the Block 1 effect and R's Block2 is Block 2 - Block 1.
    assert c["Intercept"] + c["Block 1"] == pytest.approx(84.095427, abs=5e-7)  # R rsm
    assert c["Block 2"] - c["Block 1"] == pytest.approx(-4.457530, abs=5e-7)  # R rsm
    expected = {"Time": 0.932541, "Temp": 0.577712, "Time*Temp": 0.125000,
                "Time^2": -1.308555, "Temp^2": -0.933442}  # R rsm coded x1, x2
    for term, value in expected.items():
        assert c[term] == pytest.approx(value, abs=5e-7), term
    assert chemreact.coefficient_table().loc["Time*Temp", "p"] == pytest.approx(0.1694, abs=5e-5)


def test_chemreact_anova_partial_ss_residual_and_lack_of_fit(chemreact):
    a = chemreact.anova
    # Blocks removed first (sequential): 7·7/14 · (82.8143 − 78.3571)² = 69.53142857, the Block
    # row of R rsm's anova(CR2.rsm) (69.531; Lenth, JSS 32(7), the ChemReact example). The
    # partial SS 69.5435 differs: the axial runs at 92.07/77.93 are not exactly at 5·√2.
    assert a.loc["Block", "SS"] == pytest.approx(3.5 * (31.2 / 7) ** 2, abs=1e-9)
    assert a.loc["Block", "SS"] + a.loc["Model", "SS"] + a.loc["Residual", "SS"] == pytest.approx(
        a.loc["Cor Total", "SS"], rel=1e-12)
    # MMA-C Table 7.6 / R rsm: Type III (partial) SS of each term
    partial = {"Time": 6.956008, "Temp": 2.669608, "Time*Temp": 0.0625,
               "Time^2": 12.63922440, "Temp^2": 6.43148102}
    for term, ss in partial.items():
        assert a.loc[term, "SS"] == pytest.approx(ss, abs=5e-7), term
    assert a.loc["Residual", "SS"] == pytest.approx(0.18640455, abs=5e-9)
    assert a.loc["Residual", "df"] == 7
    assert a.loc["Lack of Fit", "df"] == 3
    assert a.loc["Lack of Fit", "SS"] == pytest.approx(0.053, abs=5e-4)
    assert a.loc["Lack of Fit", "F"] == pytest.approx(0.5307, abs=5e-5)
    assert a.loc["Lack of Fit", "p"] == pytest.approx(0.6851, abs=5e-5)
    assert a.loc["Pure Error", "df"] == 4
    assert a.loc["Pure Error", "SS"] == pytest.approx(0.133, abs=5e-4)
    assert np.isnan(a.loc["Block", "F"])  # blocks are not tested


def test_chemreact_type_iii_is_not_type_i(chemreact):
    # On this CCD the squares are correlated: the sequential (Type I) SS of Time^2
    # (fitted before Temp^2) is 11.3597, the partial SS 12.6392 (statsmodels typ=1 vs typ=3).
    assert chemreact.anova.loc["Time^2", "SS"] == pytest.approx(12.63922440, abs=5e-7)
    assert abs(chemreact.anova.loc["Time^2", "SS"] - 11.359712) > 1.0


def test_chemreact_stationary_point_and_eigenvalues(chemreact):
    c = chemreact.coefficients()
    b = np.array([c["Time"], c["Temp"]])
    B = np.array([[c["Time^2"], c["Time*Temp"] / 2], [c["Time*Temp"] / 2, c["Temp^2"]]])
    xs = -0.5 * np.linalg.solve(B, b)
    # R rsm canonical analysis: stationary point (coded) and eigenvalues
    np.testing.assert_allclose(xs, [0.3722954, 0.3343802], atol=5e-8)
    np.testing.assert_allclose([TIME.to_actual(xs[0]), TEMP.to_actual(xs[1])],
                               [86.86148, 176.67190], atol=5e-6)
    np.testing.assert_allclose(np.sort(np.linalg.eigvalsh(B))[::-1], [-0.9233027, -1.3186949],
                               atol=5e-8)


def test_chemreact_diagnostics(chemreact):
    d = chemreact.diagnostics
    # R rsm / MMA-C: hat values, rstudent, Cook's D and DFFITS of run 2
    np.testing.assert_allclose(d["leverage"].iloc[0:4], 0.696483, atol=5e-7)
    np.testing.assert_allclose(d["leverage"].iloc[4:7], 0.238124, atol=5e-7)
    np.testing.assert_allclose(d["leverage"].iloc[7:10], 0.238066, atol=5e-7)
    np.testing.assert_allclose(d["leverage"].iloc[10:14], 0.696375, atol=5e-7)
    assert d.loc[2, "ext_studentized"] == pytest.approx(1.536577, abs=5e-7)
    assert d.loc[2, "cooks_d"] == pytest.approx(0.647998, abs=5e-7)
    assert d.loc[2, "dffits"] == pytest.approx(2.327650, abs=5e-7)


def test_montgomery_11_2_anova(montgomery):
    a = montgomery.anova
    # Montgomery, DAE Example 11.2, partial-SS ANOVA (printed to 2 decimals)
    printed = {"Model": 28.25, "Time": 7.92, "Temp": 2.12, "Time^2": 13.18, "Temp^2": 6.97,
               "Time*Temp": 0.25, "Residual": 0.50, "Lack of Fit": 0.28, "Pure Error": 0.21,
               "Cor Total": 28.74}
    for source, ss in printed.items():
        assert a.loc[source, "SS"] == pytest.approx(ss, abs=0.005), source
    assert a.loc["Model", "df"] == 5 and a.loc["Residual", "df"] == 7
    assert a.loc["Lack of Fit", "df"] == 3 and a.loc["Pure Error", "df"] == 4
    assert a.loc["Model", "F"] == pytest.approx(79.85, abs=0.005)
    assert a.loc["Time*Temp", "F"] == pytest.approx(3.53, abs=0.005)
    assert a.loc["Time*Temp", "p"] == pytest.approx(0.1022, abs=5e-5)
    assert a.loc["Lack of Fit", "F"] == pytest.approx(1.78, abs=0.005)
    # exact sqrt(2) axial points give 0.2897 (the rounded 1.414 gives 0.2886)
    assert a.loc["Lack of Fit", "p"] == pytest.approx(0.2897, abs=5e-5)


def test_montgomery_fit_statistics_follow_design_expert_definitions(montgomery):
    a, s = montgomery.anova, montgomery.stats
    ss_m, ss_r = a.loc["Model", "SS"], a.loc["Residual", "SS"]
    # rsm-definitions.md: R² = SSm/(SSm+SSr); adj R²; C.V.; adequate precision with p = 6
    assert s["r2"] == pytest.approx(ss_m / (ss_m + ss_r), rel=1e-12)
    assert s["adj_r2"] == pytest.approx(1 - (ss_r / 7) / ((ss_m + ss_r) / 12), rel=1e-12)
    assert s["std_dev"] == pytest.approx(np.sqrt(ss_r / 7), rel=1e-12)
    assert s["cv_percent"] == pytest.approx(100 * s["std_dev"] / s["mean"], rel=1e-12)
    d = montgomery.diagnostics
    press = float(((d["residual"] / (1 - d["leverage"])) ** 2).sum())
    assert s["press"] == pytest.approx(press, rel=1e-12)
    assert s["pred_r2"] == pytest.approx(1 - press / (ss_m + ss_r), rel=1e-12)
    spread = d["predicted"].max() - d["predicted"].min()
    assert s["adeq_precision"] == pytest.approx(spread / np.sqrt(6 * ss_r / 7 / 13), rel=1e-12)


def test_fit_summary_suggests_quadratic_and_flags_aliased_cubic(montgomery):
    summary = montgomery.fit_summary()
    assert summary.loc["Quadratic", "remark"] == "Suggested"
    assert summary.loc["Cubic", "remark"] == "Aliased"  # a CCD cannot separate x^3 from x
    # Sequential (Type I) SS "Quadratic vs 2FI" = SSres(2FI) - SSres(quadratic); on this CCD
    # it is not the sum of the two partial (Type III) SS of the squares.
    data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    two_fi = rsm.fit(data, "Yield", [TIME, TEMP], model="2fi")
    a = montgomery.anova
    seq = two_fi.anova.loc["Residual", "SS"] - a.loc["Residual", "SS"]
    assert summary.loc["Quadratic", "SS"] == pytest.approx(seq, rel=1e-12)
    assert abs(seq - (a.loc["Time^2", "SS"] + a.loc["Temp^2", "SS"])) > 0.1


def test_print_shows_design_expert_blocks(chemreact):
    text = str(chemreact)
    for piece in ("Source", "Sum of Squares", "Block", "Model", "Lack of Fit", "Pure Error",
                  "Cor Total", "Fit Statistics", "Adeq Precision", "Predicted R²"):
        assert piece in text



def test_equations_coded_letters_and_actual(chemreact):
    coded = chemreact.equation(coded=True, style="letter").splitlines()
    assert coded[0] == "Yield =" and coded[1] == "  +81.8667"  # 84.095427 − 4.457530/2
    assert coded[2:] == ["  +0.932541 * A", "  +0.577712 * B", "  +0.125 * AB",
                         "  -1.30856 * A²", "  -0.933442 * B²"]
    actual = chemreact.coefficients(coded=False)
    # exact expansion of the coded model in Time, Temp (x1 = (Time − 85)/5, x2 = (Temp − 175)/5)
    assert actual["Time*Temp"] == pytest.approx(0.125 / 25, rel=1e-12)
    assert actual["Time^2"] == pytest.approx(-1.308555 / 25, abs=5e-8)
    probe = pd.DataFrame({"Time": [83.0, 88.5], "Temp": [171.0, 179.0]})
    lin = chemreact.model.linear_predictor(probe)
    X = np.column_stack([np.ones(2), probe["Time"], probe["Temp"], probe["Time"] * probe["Temp"],
                         probe["Time"] ** 2, probe["Temp"] ** 2])
    np.testing.assert_allclose(X @ actual.to_numpy(), lin, rtol=1e-12)
