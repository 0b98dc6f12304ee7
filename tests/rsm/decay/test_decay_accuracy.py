"""Estimator accuracy on synthetic decays with known truth (issue 4, "Done when").

Truth is the generator's ζ; the tolerances are the issue's acceptance
numbers. The pitfall cases and their failure modes are those measured in
the project reference notes, decay-analysis.md §1.3.
"""

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit

from rsm.decay import analyze, synthetic
from rsm.decay.modal import Mode, zeta_from_delta

SEEDS = range(50)


def _zetas(noise):
    return np.array([analyze(synthetic(zeta=0.02, f_n=5.0, samples_per_cycle=40, noise=noise,
                                       seed=s)).zeta for s in SEEDS])


def test_five_percent_noise_bias_and_scatter():
    # Issue 4: ζ=0.02, 5 Hz, 40 samples/cycle, noise 5 % of A0 → |bias| ≤ 1 %, CV ≤ 3 %
    # over ≥ 50 seeds (the notes measured NLS at −0.1 %, CV 1.2 %).
    z = _zetas(0.05)
    assert abs(z.mean() / 0.02 - 1) <= 0.01
    assert z.std(ddof=1) / z.mean() <= 0.03


def test_ten_percent_noise_bias():
    # Issue 4: at 10 % noise |bias| ≤ 2 % (notes: NLS 0.0 %, CV 2.1 %).
    z = _zetas(0.10)
    assert abs(z.mean() / 0.02 - 1) <= 0.02


@pytest.mark.parametrize("zeta", [0.01, 0.03, 0.1, 0.2])
def test_coarse_sampling_auto(zeta):
    # Paper's FSI step 0.03 s for a ~4.5 Hz pipe: ~7 samples/cycle; issue: auto within 2 %.
    res = analyze(synthetic(zeta=zeta, f_n=4.5, dt=0.03, duration=10.0, phase=0.7))
    assert res.zeta == pytest.approx(zeta, rel=0.02)
    assert res.f_n == pytest.approx(4.5, rel=1e-3)
    assert "coarse-sampling" in res.flags
    assert res.samples_per_cycle == pytest.approx(1 / (0.03 * 4.5 * math.sqrt(1 - zeta**2)),
                                                  rel=1e-3)


@pytest.mark.parametrize("zeta", [0.01, 0.02, 0.05, 0.1, 0.2])
def test_coarse_sampling_logdec_refined_vs_raw(zeta):
    # Peak sampling error is up to 1 − cos(π/N) (~9 % at 7.4 samples/cycle) against a
    # per-cycle decay of 1 − e^{−2πζ} (6 % at ζ=0.01): raw single-cycle log-dec is
    # meaningless (notes §1.3: even negative), sub-sample refinement fixes it (issue: ≤ 3 %).
    tr = synthetic(zeta=zeta, f_n=4.5, dt=0.03, duration=10.0, phase=0.7)
    for n in (1, 2):
        refined = analyze(tr, method="logdec", n_peaks=n).zeta
        assert refined == pytest.approx(zeta, rel=0.03)
    raw = analyze(tr, method="logdec", n_peaks=1, refine="none").zeta
    assert abs(raw / zeta - 1) > 0.03


def test_offset_and_drift_removed_and_flagged():
    # Notes §1.3: plain log-dec gives 0.00385 (offset) and 0.00059 (drift); issue: within 2 %.
    res = analyze(synthetic(zeta=0.02, offset=0.3, drift=0.05))
    assert res.zeta == pytest.approx(0.02, rel=0.02)
    assert {"offset-removed", "drift"} <= set(res.flags)
    assert res.offset == pytest.approx(0.3, rel=0.01)
    assert res.drift == pytest.approx(0.05, rel=0.01)


@pytest.mark.parametrize("method", ["auto", "pencil"])
def test_two_modes_beating(method):
    # Notes §1.3: 5.0 + 5.3 Hz (2nd at 0.5 A) biases log-dec/Hilbert/1-mode NLS; pencil is exact.
    res = analyze(synthetic(zeta=0.02, f_n=5.0, modes=[(5.3, 0.03, 0.5)], noise=0.005, seed=3),
                  method=method)
    assert "beating" in res.flags
    by_f = sorted(res.modes[:2], key=lambda m: m.f_n)
    assert by_f[0].f_n == pytest.approx(5.0, rel=1e-3)
    assert by_f[1].f_n == pytest.approx(5.3, rel=1e-3)
    assert by_f[0].zeta == pytest.approx(0.02, rel=0.02)
    assert by_f[1].zeta == pytest.approx(0.03, rel=0.02)


@pytest.mark.parametrize("noise", [0.0, 0.01])
def test_coulomb_decay_is_not_given_a_viscous_zeta(noise):
    # Dry friction: amplitude falls linearly by ΔA = 4F/k per cycle (notes §1.5 #8); every
    # viscous estimator "finds" ζ≈0.014 — the result must say it is not meaningful.
    res = analyze(synthetic(zeta=0.0, coulomb=0.04, noise=noise, seed=1))
    assert "linear-decay" in res.flags
    assert math.isnan(res.zeta) and math.isnan(res.zeta_logdec)
    assert res.coulomb_decrement == pytest.approx(0.04, rel=0.02)


def test_free_decay_start_after_impulse():
    res = analyze(synthetic(zeta=0.02, impulse=1.0, noise=0.01, seed=3))
    assert 1.0 < res.start < 1.0 + 0.25 / 5.0  # first peak: a quarter period after the impulse
    assert res.zeta == pytest.approx(0.02, rel=0.02)


@pytest.mark.parametrize("method", ["regression", "nls", "pencil", "hilbert", "logdec"])
def test_every_method_on_a_clean_record(method):
    # Notes §1.3 row "baseline": all methods within ~1 % (band-pass Hilbert −0.6 %).
    res = analyze(synthetic(zeta=0.02, f_n=5.0, noise=0.002, seed=2), method=method)
    assert res.zeta == pytest.approx(0.02, rel=0.015)
    assert res.f_n == pytest.approx(5.0, rel=1e-3)


def test_nls_matches_scipy_curve_fit():
    # Independent implementation: scipy.optimize.curve_fit on the same model.
    tr = synthetic(zeta=0.03, f_n=3.0, noise=0.03, offset=0.1, seed=7)
    res = analyze(tr, method="nls", start=0.0)

    def model(t, a, s, w, p, c0, c1):
        return a * np.exp(-s * t) * np.cos(w * t + p) + c0 + c1 * t

    p, cov = curve_fit(model, tr.t, tr.x, p0=[1, 0.5, 2 * np.pi * 3, 0, 0, 0])
    ref = Mode(sigma=p[1], f_d=p[2] / (2 * np.pi), sigma_stderr=math.sqrt(cov[1, 1]),
               f_d_stderr=math.sqrt(cov[2, 2]) / (2 * np.pi))
    assert res.zeta == pytest.approx(ref.zeta, rel=1e-6)
    assert res.zeta_stderr == pytest.approx(ref.zeta_stderr, rel=0.05)


def test_eq2_and_result_units():
    # Paper Eq. 2, ζ = δ/√(4π²+δ²); δ for ζ=0.02 is 2πζ/√(1−ζ²) = 0.125689.
    assert zeta_from_delta(0.125689) == pytest.approx(0.02, rel=1e-5)
    res = analyze(synthetic(zeta=0.02, f_n=5.0))
    assert res.zeta == pytest.approx(0.02, rel=1e-6)  # a fraction, not percent
    assert res.omega_n == pytest.approx(2 * np.pi * 5.0, rel=1e-6)
    assert res.delta == pytest.approx(0.125689, rel=1e-5)
    row = res.to_dict()
    assert row["zeta"] == res.zeta and row["flags"] == ""
    assert "zeta = 0.02" in str(res) and "fraction" in str(res)
