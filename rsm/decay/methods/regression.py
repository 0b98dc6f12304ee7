"""ln(peak amplitude) against peak time over all usable cycles (slope −σ).

Weighted by the amplitude (w = A_k, i.e. A_k² on squared log residuals) so the
noisy small peaks, whose logarithm amplifies noise, count less.
"""

from __future__ import annotations

import math

import numpy as np

from rsm.decay.methods import Estimate
from rsm.decay.methods.logdec import decay_peaks
from rsm.decay.modal import Mode
from rsm.decay.peaks import Refine


def line(u: np.ndarray, y: np.ndarray, w: np.ndarray | None = None) -> tuple[float, float, float]:
    """Weighted straight line ``y ≈ a + b u`` → ``(a, b, stderr of b)``.

    Examples
    --------
    >>> a, b, se = line(np.arange(5.0), 1 + 2 * np.arange(5.0))
    >>> round(a, 9), round(b, 9), round(se, 9)
    (1.0, 2.0, 0.0)
    """
    w = np.ones_like(u) if w is None else w
    X = np.column_stack([np.ones_like(u), u]) * w[:, None]
    coef, *_ = np.linalg.lstsq(X, y * w, rcond=None)
    if u.size <= 2:
        return float(coef[0]), float(coef[1]), math.nan
    res = (y - coef[0] - coef[1] * u) * w
    s2 = float(res @ res) / (u.size - 2)
    cov = s2 * np.linalg.pinv(X.T @ X)
    return float(coef[0]), float(coef[1]), float(math.sqrt(max(cov[1, 1], 0.0)))


def fit(
    t: np.ndarray, x: np.ndarray, f0: float, refine: Refine = "sine", floor: float = 0.0
) -> Estimate:
    """σ from ln A_k vs t_k, f_d from t_k vs cycle number.

    Examples
    --------
    >>> t = np.arange(0, 5, 0.03)
    >>> x = np.exp(-0.05 * 2 * np.pi * 2 * t) * np.cos(2 * np.pi * 2 * np.sqrt(1 - 0.0025) * t)
    >>> round(fit(t, x, 2.0).primary.zeta, 4)
    0.05
    """
    tp, ap = decay_peaks(t, x, f0, refine, floor)
    keep = ap > 0
    tp, ap = tp[keep], ap[keep]
    _, slope, slope_se = line(tp, np.log(ap), ap)
    cycles = np.rint((tp - tp[0]) * f0)
    _, period, period_se = line(cycles, tp)
    f_d = 1.0 / period
    return Estimate(
        method="regression",
        modes=[Mode(sigma=-slope, f_d=f_d, amplitude=float(ap[0]), sigma_stderr=slope_se,
                    f_d_stderr=period_se / period**2)],
        peaks=(tp, ap),
    )
