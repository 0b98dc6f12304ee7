"""Uncertainty propagation on the case-study damping model: refit Eq. 6 on the case-study design
at two noise levels, sample the coefficients, simulate each sample."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from sweep_physics import BASE, FLUID, eq6_refits, fluid_damped_rotor

from drillstring.casestudy.published import zeta_eq6_mm
from drillstring.errors import SimulationError
from drillstring.sweeps.uncertainty import bootstrap_samples, coefficient_samples, propagate

N = 24
#: At resonance (rpm = 60 f_n) the amplitude e/(2ζ) depends on the damping only.
ROTOR = dict(BASE, **FLUID, rpm=120.0, periods=40)


@pytest.fixture(scope="module")
def fits():
    """Eq. 6's 24 terms refitted to Eq. 6 + white noise of σ = 0.5 and 0.05 percentage points."""
    return eq6_refits((0.5, 0.05), seed=2022)


def _run(fit, store):
    return propagate({**ROTOR, "damping": fit.model}, {"damping": fit}, N, store=store, seed=5,
                     point=fluid_damped_rotor, scheduler="serial", progress=False)


def test_intervals_shrink_with_the_fits_noise(fits, tmp_path):
    wide = _run(fits[0.5], tmp_path / "wide").intervals().set_index("metric")
    narrow = _run(fits[0.05], tmp_path / "narrow").intervals().set_index("metric")
    assert wide.loc["zeta", "n"] == narrow.loc["zeta", "n"] == N
    for metric in ("zeta", "amplitude_m"):
        # Coefficient covariance scales with σ² (cov = σ²(XᵀX)⁻¹), so the propagated
        # spread scales with σ: a tenth of the noise, about a tenth of the width.
        ratio = narrow.loc[metric, "width"] / wide.loc[metric, "width"]
        assert 0.05 < ratio < 0.2, (metric, ratio)
    # Each interval holds the nominal (fitted-model) prediction.
    nominal = fluid_damped_rotor({**ROTOR, "damping": fits[0.05].model})
    assert narrow.loc["amplitude_m", "lower"] < nominal["amplitude_m"] \
        < narrow.loc["amplitude_m", "upper"]


def test_sampled_spread_matches_the_fits_own_standard_error(fits, tmp_path):
    fit = fits[0.5]
    result = _run(fit, tmp_path / "s")
    zeta = result.frame["zeta"].to_numpy() * 100.0
    # Independent route: the fit's t-based confidence interval at the same point,
    # half-width = t(df) · se (Montgomery, Design and Analysis of Experiments §10.5).
    ci = fit.predict(pd.DataFrame([FLUID]), interval="confidence").iloc[0]
    se = (ci["upper"] - ci["lower"]) / (2 * stats.t.ppf(0.975, fit.residual_df))
    # The standard deviation of N normal draws has a relative spread of 1/√(2(N−1)) ≈ 0.15.
    assert np.std(zeta, ddof=1) == pytest.approx(se, rel=0.3)
    assert np.mean(zeta) == pytest.approx(ci["prediction"], abs=3 * se / np.sqrt(N) + 1e-12)
    # Resonance amplitude e/(2ζ) per sample (simulation-notes.md §5.7).
    amp = result.frame["amplitude_m"].to_numpy()
    assert amp == pytest.approx(BASE["e"] / (2 * zeta / 100.0), rel=1e-4)


def test_same_seed_same_draws_so_an_uncertainty_run_resumes(fits, tmp_path):
    first = _run(fits[0.5], tmp_path / "s")
    again = _run(fits[0.5], tmp_path / "s")
    assert again.sweep.summary.skipped == N and again.sweep.summary.succeeded == 0
    assert list(again.frame["sample"]) == list(range(N))
    pd.testing.assert_frame_equal(first.frame[["point_id", "zeta"]],
                                  again.frame[["point_id", "zeta"]])


def test_bootstrap_spread_agrees_with_the_covariance(fits):
    fit = fits[0.5]
    x = pd.DataFrame([FLUID])
    boot = np.array([m.predict(x)[0] for m in bootstrap_samples(fit, 40, seed=3)])
    draws = np.array([m.predict(x)[0] for m in coefficient_samples(fit, 400, seed=3)])
    # Residual bootstrap of an OLS fit has covariance σ̂²(n−p)/n (XᵀX)⁻¹ (Efron & Tibshirani
    # 1993 §9.5): a little narrower than the t-based covariance; both estimate the same spread.
    assert np.std(boot, ddof=1) == pytest.approx(np.std(draws, ddof=1), rel=0.3)


def test_a_published_model_has_no_covariance_to_sample():
    with pytest.raises(SimulationError, match="no coded coefficients with a covariance"):
        coefficient_samples(zeta_eq6_mm(), 4)
