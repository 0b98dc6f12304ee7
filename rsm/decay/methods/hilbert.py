"""Band-passed Hilbert envelope: σ from ln A(t), f_d from the phase, and ζ(A).

Zero-phase band-pass ±30 % around f0 first (raw Hilbert follows any second
mode); 5 % and at least one cycle are trimmed at both ends (edge effects) and
the fit stops where the envelope falls below 10 % of its maximum (noise floor).
Curve-fitting the phase instead of differentiating it suppresses noise
(Sumali & Kellogg, Sandia 2011). ζ(A) = −(dA/dt)/(A ω_n), smoothed over one
cycle, is returned with the straight line ζ0 + ζ1·A through it
(quadratic drag gives ζ ∝ A).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import butter, hilbert, sosfiltfilt

from rsm.decay.methods import Estimate
from rsm.decay.methods.regression import line
from rsm.decay.modal import Mode
from rsm.decay.spectrum import uniform
from rsm.errors import RsmError


def fit(t: np.ndarray, x: np.ndarray, f0: float, band: float = 0.3) -> Estimate:
    """Envelope and phase fits on the band-passed analytic signal.

    Examples
    --------
    >>> t = np.arange(0, 10, 0.005)
    >>> x = np.exp(-0.02 * 2 * np.pi * 5 * t) * np.cos(2 * np.pi * 5 * t)
    >>> abs(fit(t, x, 5.0).primary.zeta / 0.02 - 1) < 0.02
    True
    """
    tu, xu = uniform(t, x)
    dt = float(tu[1] - tu[0])
    nyq = 0.5 / dt
    hi = min((1 + band) * f0, 0.95 * nyq)
    if hi <= (1 - band) * f0:
        raise RsmError(f"hilbert: f0={f0:.4g} Hz is too close to the Nyquist frequency")
    sos = butter(2, [(1 - band) * f0 / nyq, hi / nyq], btype="band", output="sos")
    analytic = hilbert(sosfiltfilt(sos, xu - np.mean(xu)))
    env = np.abs(analytic)
    cut = max(int(0.05 * env.size), int(round(1.0 / (f0 * dt))))
    core = slice(cut, env.size - cut)
    if core.stop - core.start < 8:
        raise RsmError("hilbert: the record is too short after trimming the edges")
    tc, ec = tu[core], env[core]
    ph = np.unwrap(np.angle(analytic[core]))
    above = np.nonzero(ec >= 0.1 * ec.max())[0]
    use = slice(above[0], above[-1] + 1)
    if use.stop - use.start < 8:
        raise RsmError("hilbert: the envelope is above the noise floor for too few samples")
    _, slope, slope_se = line(tc[use], np.log(ec[use]))
    _, omega, omega_se = line(tc[use], ph[use])
    mode = Mode(sigma=-slope, f_d=abs(omega) / (2 * math.pi), amplitude=float(ec[use][0]),
                sigma_stderr=slope_se, f_d_stderr=omega_se / (2 * math.pi))
    per = max(1, int(round(1.0 / (f0 * dt))))
    smooth = np.convolve(np.log(ec[use]), np.ones(per) / per, mode="valid")
    amp = np.exp(smooth)
    zeta_a = -np.gradient(smooth, dt) / mode.omega_n
    z0, z1, _ = line(amp, zeta_a) if amp.size > 2 else (math.nan, math.nan, math.nan)
    return Estimate(
        method="hilbert",
        modes=[mode],
        extras={"envelope": (tc[use], ec[use]), "zeta_of_amplitude": (amp[::per], zeta_a[::per]),
                "zeta0": z0, "zeta_per_amplitude": z1},
    )
