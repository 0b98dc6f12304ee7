"""Named warnings a :class:`~rsm.decay.DecayResult` carries, and the tests that raise them."""

from __future__ import annotations

import math

import numpy as np

from rsm.decay.methods.regression import line
from rsm.decay.modal import Mode

#: flag → what it means for the numbers
FLAGS = {
    "coarse-sampling": "fewer than 20 samples per cycle: raw-peak methods are unreliable "
    "(refined peaks or a model fit were used)",
    "low-snr": "signal-to-noise ratio below 20 dB: peak methods are biased low",
    "offset-removed": "a constant offset was fitted and removed",
    "drift": "a linear drift was fitted and removed",
    "beating": "a second mode within 30 % in frequency makes the envelope beat",
    "linear-decay": "peak amplitudes fall linearly (Coulomb/dry friction): a viscous "
    "damping ratio is not meaningful and is reported as NaN",
    "amplitude-dependent": "ζ from the first and second half of the peaks differ by more "
    "than 10 % (nonlinear damping or drift)",
    "too-few-cycles": "fewer than 3 cycles above the noise floor",
    "not-decaying": "the amplitude does not decrease (ζ below 1e-5, or below twice its "
    "standard error)",
    "clipped": "the signal sits at its extreme value for several samples at several peaks",
    "excitation-in-window": "the amplitude grows inside the analysis window: excitation "
    "is still acting",
}

#: thresholds (documented in FLAGS)
MIN_SAMPLES_PER_CYCLE = 20.0
MIN_SNR_DB = 20.0
MIN_CYCLES = 3.0
MIN_ZETA = 1e-5
BEAT_BAND = 0.3
BEAT_SHARE = 0.1


def is_linear_decay(tp: np.ndarray, ap: np.ndarray) -> tuple[bool, float]:
    """Exponential-vs-linear test on peak amplitudes → (linear?, loss per second).

    Linear wins when its residual sum of squares is under a quarter of the
    exponential fit's, over a decay of at least 30 % (a short, shallow decay
    cannot tell the two apart and is left unflagged).

    Examples
    --------
    >>> k = np.arange(10.0)
    >>> is_linear_decay(k, 1 - 0.08 * k)[0], is_linear_decay(k, np.exp(-0.2 * k))[0]
    (True, False)
    """
    if tp.size < 5 or ap[0] <= 0 or (ap[0] - ap[-1]) < 0.3 * ap[0] or np.any(ap <= 0):
        return False, float("nan")
    a_lin, b_lin, _ = line(tp, ap)
    rss_lin = float(np.sum((ap - a_lin - b_lin * tp) ** 2))
    a_exp, b_exp, _ = line(tp, np.log(ap), ap)
    rss_exp = float(np.sum((ap - np.exp(a_exp + b_exp * tp)) ** 2))
    return rss_lin < 0.25 * rss_exp, -b_lin


def halves_disagree(first: Mode, second: Mode) -> bool:
    """ζ of the first vs second half of the decay: > 10 % apart and > 3 standard errors.

    Examples
    --------
    >>> a, b = Mode(1.0, 5.0, sigma_stderr=0.01), Mode(1.5, 5.0, sigma_stderr=0.01)
    >>> halves_disagree(a, b), halves_disagree(a, a)
    (True, False)
    """
    z1, z2 = first.zeta, second.zeta
    se = math.hypot(_or0(first.zeta_stderr), _or0(second.zeta_stderr))
    return bool(abs(z1 - z2) > 0.1 * abs(z1 + z2) / 2 and abs(z1 - z2) > 3 * se)


def _or0(v: float) -> float:
    return v if math.isfinite(v) else 0.0


def is_clipped(x: np.ndarray) -> bool:
    """Runs of ≥ 3 samples at the global maximum (or minimum), at ≥ 2 separate places.

    A decaying signal reaches its extreme once; a saturated sensor many times.

    Examples
    --------
    >>> x = np.clip(np.cos(np.linspace(0, 20, 400)), -0.8, 0.8)
    >>> is_clipped(x), is_clipped(np.cos(np.linspace(0, 20, 400)))
    (True, False)
    """
    for y in (x, -x):
        at = y >= y.max() - 1e-12 * max(1.0, abs(y.max()))
        edges = np.diff(np.concatenate([[0], at.astype(np.int8), [0]]))
        starts, stops = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
        if np.sum(stops - starts >= 3) >= 2:
            return True
    return False
