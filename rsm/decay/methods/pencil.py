"""Matrix-pencil poles (Hua & Sarkar, IEEE TASSP 38, 1990, 814) with model-order selection.

The uniformly sampled window is arranged in a Hankel matrix; its dominant
right singular vectors span the signal subspace, and the eigenvalues of the
shifted pencil are the poles z = e^{(−σ ± iω_d)Δt}. Several close modes (beating)
come out as separate poles instead of one averaged decay. The order counts
the singular values standing clear of the noise floor (the median of those
beyond ``MAX_ORDER``); on a noise-free record, those above 1e-9 of the largest.
Offset and drift are real poles near z = 1 and are dropped from the modes, and
so is a weaker pole closer to a stronger one than the record can resolve
(its Rayleigh resolution 1/T): a pair of equal-frequency poles is how a
non-exponential (e.g. linear) envelope shows up, not two modes.
"""

from __future__ import annotations

import math

import numpy as np

from rsm.decay.methods import Estimate
from rsm.decay.modal import Mode
from rsm.decay.spectrum import uniform
from rsm.errors import RsmError

#: singular values looked at when choosing the order (≤ 8 modes + baseline)
MAX_ORDER = 20


def fit(t: np.ndarray, x: np.ndarray, min_share: float = 0.05) -> Estimate:
    """Poles of ``x`` (uniformly resampled if needed); modes below ``min_share`` of the
    largest amplitude are dropped as noise.

    Examples
    --------
    >>> t = np.arange(0, 6, 0.02)
    >>> x = np.exp(-0.6 * t) * np.cos(2 * np.pi * 5 * t) + 0.5 * np.exp(-0.3 * t) * np.sin(
    ...     2 * np.pi * 5.3 * t)
    >>> est = fit(t, x)
    >>> [(round(m.sigma, 6), round(m.f_d, 6)) for m in est.modes]
    [(0.6, 5.0), (0.3, 5.3)]
    """
    tu, xu = uniform(t, x)
    dt = float(tu[1] - tu[0])
    n = xu.size
    if n < 8:
        raise RsmError(f"pencil: {n} samples after resampling; need at least 8")
    L = max(2, n // 3)
    hankel = np.lib.stride_tricks.sliding_window_view(xu, L + 1)
    _, s, vh = np.linalg.svd(hankel, full_matrices=False)
    k_max = min(MAX_ORDER, s.size - 1)
    order = _order(s, k_max)
    v = vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    z = z[np.abs(z) > 1e-12]
    poles = np.log(z.astype(complex)) / dt
    # A pole growing by more than e^5 over the record is a fitting artefact, and its
    # overflowing Vandermonde column would wreck the amplitudes of the others.
    poles = poles[poles.real * (tu[-1] - tu[0]) < 5.0]
    vander = np.exp(np.outer(tu - tu[0], poles))
    h, *_ = np.linalg.lstsq(vander, xu.astype(complex), rcond=None)
    # Below half a cycle per record a "frequency" is a split real pole (offset, drift).
    slow = math.pi / (tu[-1] - tu[0])
    modes = []
    for p, hk in zip(poles, h, strict=True):
        if p.imag <= slow:
            continue  # the conjugate of a kept pole, or a real (offset/drift) pole
        modes.append(Mode(sigma=float(-p.real), f_d=float(p.imag / (2 * math.pi)),
                          amplitude=float(2 * abs(hk))))
    modes.sort(key=lambda m: -m.amplitude)
    resolution = 1.0 / (tu[-1] - tu[0])
    kept: list[Mode] = []
    for m in modes:
        if m.amplitude < min_share * modes[0].amplitude:
            break
        if all(abs(m.f_d - k.f_d) > resolution for k in kept):
            kept.append(m)
    modes = kept
    real = np.abs(poles.imag) <= slow
    fitted = (vander @ h).real
    return Estimate(
        method="pencil",
        modes=modes,
        fitted=np.interp(t, tu, fitted) if tu is not t else fitted,
        extras={"order": order, "singular_values": s[: k_max + 1],
                "real_poles": int(real.sum())},
    )


def _order(s: np.ndarray, k_max: int) -> int:
    floor = float(np.median(s[k_max:])) if s.size > k_max + 2 else 0.0
    threshold = max(4.0 * floor, 1e-9 * s[0])
    return int(np.clip(np.sum(s[:k_max] > threshold), 2, k_max))
