"""Power at signal/noise 2 and the FDS curve of rsm.evaluate.

The power formula (noncentral F with λ = β²/[(XᵀX)⁻¹]ⱼⱼ, β = Δ/range of the term) is checked
against an independent simulation of the experiment itself: responses with only that term
present, OLS fits and t tests at α = 0.05 (binomial 3-sigma band).
"""

import numpy as np
import pytest
import scipy.stats

import rsm
from rsm.cli.main import main
from rsm.design.criteria import full_matrix
from rsm.terms import model_terms, parse_term

FACTORS = [rsm.Factor(n, -1, 1) for n in "ABC"]


def simulated_power(X: np.ndarray, j: int, beta: float, sims: int, seed: int) -> float:
    n, p = X.shape
    rng = np.random.default_rng(seed)
    y = beta * X[:, [j]] + rng.normal(size=(n, sims))
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    s2 = (resid**2).sum(axis=0) / (n - p)
    se = np.sqrt(s2 * np.linalg.inv(X.T @ X)[j, j])
    pval = 2 * scipy.stats.t.sf(np.abs(coef[j] / se), n - p)
    return float(np.mean(pval < 0.05))


@pytest.mark.parametrize("label,range_", [("A", 2.0), ("A*B", 2.0), ("A^2", 1.0)])
def test_power_matches_simulation(label, range_):
    design = rsm.box_behnken(FACTORS, seed=1)
    ev = rsm.evaluate(design, "quadratic", points=500)
    terms = model_terms("quadratic", design.names)
    X = full_matrix(design.coded, terms, design.block)
    j = terms.index(parse_term(label, design.names))
    sims = 6000
    mc = simulated_power(X, j, 2.0 / range_, sims, seed=5)
    p = ev.power[label]
    assert abs(mc - p) < 3 * np.sqrt(p * (1 - p) / sims), (label, mc, p)


def test_power_grows_with_signal_and_is_nan_without_residual_df():
    design = rsm.central_composite(FACTORS[:2], seed=0)
    small = rsm.evaluate(design, "quadratic", points=500, signal_noise=1.0).power
    big = rsm.evaluate(design, "quadratic", points=500, signal_noise=3.0).power
    assert all(big[t] > small[t] for t in small)
    saturated = rsm.factorial(FACTORS[:2], seed=0)  # 4 runs, 4 coefficients
    assert all(np.isnan(v) for v in rsm.evaluate(saturated, "2fi", points=500).power.values())
    with pytest.raises(rsm.RsmError, match="signal"):
        rsm.evaluate(design, "quadratic", points=500, signal_noise=0)


def test_fds_curve_is_the_quantile_curve():
    ev = rsm.evaluate(rsm.box_behnken(FACTORS, seed=1), "quadratic", points=5000)
    curve = ev.fds_curve
    assert curve["fraction"].iloc[0] == 0 and curve["fraction"].iloc[-1] == 1
    assert np.all(np.diff(curve["variance"]) >= 0)
    np.testing.assert_allclose(curve["std_error"], np.sqrt(curve["variance"]))
    np.testing.assert_allclose(curve["scaled_variance"], 15 * curve["variance"])
    for frac in (0.0, 0.25, 0.5, 0.75, 1.0):
        row = curve[np.isclose(curve["fraction"], frac)]
        assert row["variance"].iloc[0] == pytest.approx(ev.fds[frac], rel=1e-12)
    assert "Power at signal/noise 2" in str(ev)


def test_cli_design_evaluate_writes_fds_graph(tmp_path, capsys):
    out = tmp_path / "fds.png"
    code = main(["design", "bbd", "--factor", "a:0:1", "--factor", "b:0:1", "--factor", "c:0:1",
                 "--seed", "1", "-o", str(tmp_path / "runs.csv"), "--evaluate", "quadratic",
                 "--fds-plot", str(out)])
    assert code == 0
    assert "Power at signal/noise 2" in capsys.readouterr().out
    assert out.read_bytes()[:4] == b"\x89PNG"
