"""Canonical analysis, ridge analysis and steepest ascent reproduce R rsm's published output.

Sources (the printed numbers are copied below):
- Lenth, R. V. (2009), "Response-Surface Methods in R, Using rsm", J. Statistical Software 32(7),
  the rsm vignette "article-JSS" (rsm 2.10.6): ChemReact (MMA-C Table 7.6) `summary(CR2.rsm)`,
  `steepest(CR1.rsm, dist = c(0, 0.5, 1))`; the paper helicopter (Box, Hunter & Hunter 2005,
  Table 12.5) `summary(heli.rsm)` and `canonical.path(heli.rsm)`; the CO emissions rising ridge
  (BH² Table 10.17) `canonical(CO.rsm)` with and without threshold.
- Lenth, rsm vignette "illus" (rsm 2.10.6), the cake example: `steepest(anal1)`,
  `summary(anal5)` / `steepest(anal5)` (three blocks) and `summary(anal7)` (two blocks).
R predicts path responses at the first block and at coordinates rounded to 3 decimals; we
predict the block-averaged surface at the exact path, so yhat is compared at R's rounded
points plus R's block-1 offset.
"""

import numpy as np
import pandas as pd
import pytest

import rsm
from rsm.factors import to_actual

F = rsm.Factor


def matches_up_to_sign(ours, published, atol):
    ours, published = np.asarray(ours), np.asarray(published)
    return np.allclose(ours, published, atol=atol) or np.allclose(ours, -published, atol=atol)


def r_yhat(fit, coded_point):
    """What R prints as yhat: the prediction at R's rounded point, at the first block."""
    names = list(fit.model.factor_names)
    at = pd.DataFrame(to_actual(fit.model.factors, np.array([coded_point])), columns=names)
    return fit.predict(at)[0] + fit.coefficient_table().loc["Block 1", "coef"]


@pytest.fixture(scope="module")
def cake_ridge():
    data = rsm.datasets.load("cake_ridge")
    factors = [F("flour", 1.15, 1.35, "cup"), F("sugar", 0.35, 0.55, "cup"),
               F("butter", 0.15, 0.35, "cup")]
    return rsm.fit(data, "rating", factors, block="Block")


@pytest.fixture(scope="module")
def chemreact():
    data = rsm.datasets.load("chemreact")
    return data, [F("Time", 80, 90, "min"), F("Temp", 170, 180, "degF")]


@pytest.fixture(scope="module")
def heli():
    factors = [F("A", 11.8, 13.0, "in^2"), F("R", 2.26, 2.78), F("W", 1.0, 1.5, "in"),
               F("L", 1.5, 2.5, "in")]  # x1 ~ (A − 12.4)/0.6, ... (R rsm `heli` codings)
    return rsm.fit(rsm.datasets.load("heli"), "ave", factors, block="block")


def test_chemreact_canonical_analysis(chemreact):
    data, factors = chemreact
    can = rsm.fit(data, "Yield", factors, block="Block").canonical()
    # Lenth (2009), summary(CR2.rsm): stationary point and eigenanalysis
    np.testing.assert_allclose(can.stationary(coded=True), [0.3722954, 0.3343802], atol=5e-8)
    np.testing.assert_allclose(can.stationary(), [86.86148, 176.67190], atol=5e-6)
    np.testing.assert_allclose(can.eigenvalues, [-0.9233027, -1.3186949], atol=5e-8)
    assert matches_up_to_sign(can.eigenvectors[:, 0], [-0.1601375, -0.9870947], 5e-8)
    assert matches_up_to_sign(can.eigenvectors[:, 1], [-0.9870947, 0.1601375], 5e-8)
    # "both eigenvalues are negative, indicating that the stationary point is a maximum ...
    # well within the experimental region"
    assert can.nature == "maximum" and can.inside
    # ŷ at xs: the block-averaged surface b0 + ½ xsᵀb (MMA-C eq. 6.9)
    fit = rsm.fit(data, "Yield", factors, block="Block")
    c = fit.coefficients()
    half = 0.5 * (c["Time"] * 0.3722954 + c["Temp"] * 0.3343802)
    assert can.predicted == pytest.approx(c["Intercept"] + half, abs=1e-6)
    assert "Stationary point of response surface" in str(fit)


def test_chemreact_first_block_steepest_ascent(chemreact):
    data, factors = chemreact
    cr1 = rsm.fit(data[data["Block"] == 1], "Yield", factors, model="linear")
    path = cr1.steepest(dist=[0, 0.5, 1]).to_frame()
    # Lenth (2009), steepest(CR1.rsm, dist = c(0, 0.5, 1)): x1, x2 | Time, Temp | yhat
    np.testing.assert_allclose(path[["Time_coded", "Temp_coded"]], [[0, 0], [0.407, 0.291],
                                                                      [0.814, 0.581]], atol=5e-4)
    np.testing.assert_allclose(path["Yield"], [82.814, 83.352, 83.890], atol=2e-3)
    # Direction of steepest ascent (at radius 1): 0.8137335 0.5812382; increment 4.068667 min,
    # 2.906191 degF
    np.testing.assert_allclose(path.iloc[2, 1:3], [0.8137335, 0.5812382], atol=5e-8)
    assert "Time 4.068667 min  Temp 2.906191 degF" in str(cr1)


def test_cake_first_order_path():
    # Lenth, rsm vignette "illus": expt1 (2^(3-1) + 4 centres), steepest(anal1)
    cake = pd.DataFrame({"flour": [1.1, 1.0, 0.9, 1.1, 0.9, 1.0, 1.0, 1.0],
                         "sugar": [0.4, 0.5, 0.6, 0.6, 0.4, 0.5, 0.5, 0.5],
                         "butter": [0.15, 0.25, 0.15, 0.35, 0.35, 0.25, 0.25, 0.25],
                         "rating": [28.9, 25.5, 20.2, 27.1, 21.5, 24.7, 25.0, 24.7]})
    factors = [F("flour", 0.9, 1.1, "cup"), F("sugar", 0.4, 0.6, "cup"),
               F("butter", 0.15, 0.35, "cup")]
    path = rsm.fit(cake, "rating", factors, model="linear").steepest().to_frame()
    published = {2.5: (2.442, -0.529, -0.085, 33.851), 5.0: (4.884, -1.059, -0.171, 43.002)}
    for d, (x1, x2, x3, yhat) in published.items():
        row = path[np.isclose(path["dist"], d)].iloc[0]
        np.testing.assert_allclose(row[["flour_coded", "sugar_coded", "butter_coded"]],
                                   [x1, x2, x3], atol=5e-4)
        assert row["rating"] == pytest.approx(yhat, abs=2e-3)


def test_heli_blocked_saddle(heli):
    can = heli.canonical()
    # Lenth (2009), summary(heli.rsm): stationary point coded and in original units
    np.testing.assert_allclose(can.stationary(coded=True),
                               [0.8607107, -0.3307115, -0.8394866, -0.1161465], atol=5e-7)
    np.testing.assert_allclose(can.stationary(), [12.916426, 2.434015, 1.040128, 1.941927],
                               atol=5e-6)
    np.testing.assert_allclose(can.eigenvalues, [3.258222, -1.198324, -3.807935, -4.651963],
                               atol=5e-7)
    published_vectors = [[0.5177048, -0.4504231, -0.4517232, 0.5701289],
                         [0.04099358, 0.58176202, 0.37582195, 0.72015994],
                         [-0.7608371, -0.5056034, 0.1219894, 0.3880860],
                         [-0.38913772, 0.45059647, -0.79988915, 0.07557783]]
    for j, v in enumerate(published_vectors):
        assert matches_up_to_sign(can.eigenvectors[:, j], v, 5e-7), j
    assert can.nature == "saddle"  # "the eigenvalues are of mixed sign ... a saddle point"


def test_heli_canonical_path(heli):
    can = heli.canonical()
    path = can.path().to_frame()
    coded = ["A_coded", "R_coded", "W_coded", "L_coded"]
    # Lenth (2009), canonical.path(heli.rsm, dist = seq(-5, 5, by = 0.5)), rows -5, -2, 3.5, 5
    published = {-5.0: (-1.728, 1.921, 1.419, -2.967, 453.627),
                 -2.0: (-0.175, 0.570, 0.064, -1.256, 385.203),
                 3.5: (2.673, -1.907, -2.421, 1.879, 412.088),
                 5.0: (3.449, -2.583, -3.098, 2.734, 453.615)}
    sign = 1.0 if can.eigenvectors[0, 0] > 0 else -1.0  # R's eigenvector has x1 > 0
    for d, (*x, yhat) in published.items():
        row = path[np.isclose(path["dist"], sign * d)].iloc[0]
        np.testing.assert_allclose(row[coded], x, atol=5e-4)
        assert r_yhat(heli, x) == pytest.approx(yhat, abs=5e-4)


def test_cake_three_block_ridge_analysis(cake_ridge):
    fit = cake_ridge
    can = fit.canonical()
    # Lenth, "illus", summary(anal5): stationary point and eigenvalues
    np.testing.assert_allclose(can.stationary(coded=True), [1.0644952, -9.3180901, 0.2810583],
                               atol=5e-7)
    np.testing.assert_allclose(can.eigenvalues, [-0.03002067, -0.16052168, -1.27731479],
                               atol=5e-8)
    assert can.nature == "ridge" and not can.inside  # "nowhere near the experiment"
    # steepest(anal5): ridge analysis path (x1, x2, x3, yhat at block 1)
    published = {0.5: (-0.227, -0.417, 0.156, 27.484), 1.0: (-0.235, -0.922, 0.307, 27.817),
                 2.0: (-0.126, -1.939, 0.473, 28.358), 3.0: (0.020, -2.951, 0.536, 28.804),
                 5.0: (0.339, -4.961, 0.525, 29.481)}
    path = fit.ridge().to_frame()
    for d, (*x, yhat) in published.items():
        row = path[np.isclose(path["dist"], d)].iloc[0]
        np.testing.assert_allclose(row[["flour_coded", "sugar_coded", "butter_coded"]], x,
                                   atol=1e-3)  # R prints rounded values
        assert np.linalg.norm(row[["flour_coded", "sugar_coded", "butter_coded"]]) == (
            pytest.approx(d, abs=1e-9))
        assert r_yhat(fit, x) == pytest.approx(yhat, abs=5e-4)


def test_ridge_path_is_the_constrained_optimum(cake_ridge):
    # independent check: on each sphere no point beats the ridge point (dense random search)
    fit = cake_ridge
    rng = np.random.default_rng(1)
    u = rng.normal(size=(20000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    for descent in (False, True):
        path = fit.ridge(dist=[0.7, 1.6], descent=descent)
        for d, y in zip(path.dist, path.predicted, strict=True):
            cloud = pd.DataFrame(to_actual(fit.model.factors, d * u),
                                 columns=["flour", "sugar", "butter"])
            best = fit.predict(cloud)
            assert (y >= best.max() - 1e-9) if not descent else (y <= best.min() + 1e-9)


def test_cake_two_block_ccd_maximum():
    data = rsm.datasets.load("cake_ccd")
    factors = [F("flour", 1.15, 1.35, "cup"), F("sugar", 0.2, 0.4, "cup"),
               F("butter", 0.2, 0.4, "cup")]
    can = rsm.fit(data, "rating", factors, block="Block").canonical()
    # Lenth, "illus", summary(anal7)
    np.testing.assert_allclose(can.stationary(coded=True), [-0.3421914, -0.1772769, 0.6420873],
                               atol=5e-7)
    np.testing.assert_allclose(can.stationary(), [1.2157809, 0.2822723, 0.3642087], atol=5e-7)
    np.testing.assert_allclose(can.eigenvalues, [-0.3390336, -0.7534946, -1.1824718], atol=5e-7)
    assert can.nature == "maximum" and can.inside


def test_codata_rising_ridge_threshold():
    data = rsm.datasets.load("codata")
    fit = rsm.fit(data, "CO", [F("Ethanol", 0.1, 0.3), F("AF_ratio", 14, 16)])
    can = fit.canonical()
    # Lenth (2009), canonical(CO.rsm): thresholded point; canonical(CO.rsm, threshold = 0)
    assert can.nature == "ridge"
    np.testing.assert_allclose(can.ridge_point(coded=True), [-0.06302658, -0.05997463],
                               atol=5e-8)
    np.testing.assert_allclose(can.stationary(coded=True), [-14.81387, 15.44149], atol=5e-5)
    np.testing.assert_allclose(can.eigenvalues, [0.1868328, -8.8868328], atol=5e-7)
    assert fit.canonical(threshold=0).nature == "saddle"


def test_errors_name_the_fix():
    data = rsm.datasets.load("montgomery_11_2")
    factors = [F("Time", 80, 90, "min"), F("Temp", 170, 180, "degF")]
    linear = rsm.fit(data, "Yield", factors, model="linear")
    with pytest.raises(rsm.RsmError, match="steepest"):
        linear.canonical()
    with pytest.raises(rsm.RsmError, match="steepest"):
        linear.ridge()
    with pytest.raises(rsm.RsmError, match="dist"):
        linear.steepest(dist=[-1.0])
