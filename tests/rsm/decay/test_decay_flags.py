"""Each flag is raised by the trace defect it names, and not by a clean decay."""

import math

import numpy as np
import pytest

from rsm import RsmError
from rsm.decay import Trace, analyze, plot, synthetic
from rsm.decay.flags import FLAGS


def test_clean_decay_has_no_flags():
    assert analyze(synthetic(zeta=0.02, noise=0.002, seed=5)).flags == []


def test_clipped():
    tr = synthetic(zeta=0.02)
    res = analyze(tr.t, np.clip(tr.x, -0.7, 0.7))
    assert "clipped" in res.flags


def test_not_decaying():
    res = analyze(synthetic(zeta=0.0, noise=0.01, seed=2))
    assert "not-decaying" in res.flags


def test_too_few_cycles():
    res = analyze(synthetic(zeta=0.02, duration=0.5))
    assert "too-few-cycles" in res.flags and res.n_cycles < 3


def test_low_snr():
    res = analyze(synthetic(zeta=0.02, noise=0.2, seed=1))
    assert "low-snr" in res.flags and res.snr_db < 20


def test_excitation_in_window_only_when_the_window_includes_it():
    # Forced build-up over 3 s, then release: an explicit start=0 keeps the excitation.
    t = np.arange(0, 12, 0.005)
    w = 2 * np.pi * 5.0
    env = np.where(t < 3, t / 3, np.exp(-0.02 * w * (t - 3)))
    x = env * np.cos(w * t)
    assert "excitation-in-window" in analyze(t, x, start=0.0).flags
    auto = analyze(t, x)
    assert auto.start == pytest.approx(3.0, abs=0.2)
    assert "excitation-in-window" not in auto.flags
    assert auto.zeta == pytest.approx(0.02, rel=0.02)


def test_amplitude_dependent():
    # dA/dt = −ω(ζ0 + ζ1 A)A (quadratic drag makes ζ grow with amplitude, notes §1.5 #7):
    # A(t) = ζ0 A0 e^{−ζ0ωt} / (ζ0 + ζ1 A0 (1 − e^{−ζ0ωt})).
    t = np.arange(0, 20, 0.005)
    w, z0, z1 = 2 * np.pi * 5.0, 0.005, 0.04
    decay = np.exp(-z0 * w * t)
    amp = z0 * decay / (z0 + z1 * (1 - decay))
    res = analyze(t, amp * np.cos(w * t))
    assert "amplitude-dependent" in res.flags


def test_every_flag_is_documented():
    res = analyze(synthetic(zeta=0.02, offset=0.3, drift=0.05, dt=0.03, noise=0.3, seed=0))
    assert set(res.flags) <= set(FLAGS)
    assert all(f"[{name}]" in str(res) for name in res.flags)


def test_bad_requests():
    tr = synthetic()
    with pytest.raises(RsmError, match="method 'prony' is unknown"):
        analyze(tr, method="prony")
    with pytest.raises(RsmError, match="keeps 0 samples"):
        analyze(tr, start=20.0)
    with pytest.raises(RsmError, match="time must increase strictly"):
        Trace([0.0, 0.2, 0.1], [1.0, 0.0, 1.0])
    with pytest.raises(RsmError, match="n_peaks=200"):
        analyze(tr, method="logdec", n_peaks=200)


def test_plot_writes_png_and_respects_existing_files(tmp_path):
    res = analyze(synthetic(zeta=0.02, noise=0.02, seed=0))
    target = tmp_path / "decay.png"
    plot(res, save=target)
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(RsmError, match="exists"):
        plot(res, save=target)
    coulomb = analyze(synthetic(zeta=0.0, coulomb=0.04))
    assert math.isnan(coulomb.zeta)
    plot(coulomb, save=tmp_path / "coulomb.png")


def test_hilbert_zeta_of_amplitude():
    # Same envelope as above: ζ(A) = ζ0 + ζ1·A exactly, so the Hilbert backbone must
    # return ζ0 = 0.005 and ζ1 = 0.04 (notes §1.5 #7; band-pass costs ~1 %).
    t = np.arange(0, 20, 0.005)
    w, z0, z1 = 2 * np.pi * 5.0, 0.005, 0.04
    decay = np.exp(-z0 * w * t)
    amp = z0 * decay / (z0 + z1 * (1 - decay))
    res = analyze(t, amp * np.cos(w * t), method="hilbert")
    assert res.extras["zeta0"] == pytest.approx(z0, rel=0.05)
    assert res.extras["zeta_per_amplitude"] == pytest.approx(z1, rel=0.05)


def test_quantised_trace():
    # Quantisation at 1 % of A0 (a coarse ADC or 3-decimal export) plus 1 % noise.
    res = analyze(synthetic(zeta=0.02, quantisation=0.01, noise=0.01, seed=1))
    assert res.zeta == pytest.approx(0.02, rel=0.02) and "clipped" not in res.flags
