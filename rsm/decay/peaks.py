"""Peak picking with sub-sample refinement (raw samples are useless below ~20 samples/cycle)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from scipy.signal import find_peaks

Refine = Literal["sine", "parabolic", "none"]


def peaks(
    t: np.ndarray,
    x: np.ndarray,
    f0: float,
    refine: Refine = "sine",
    floor: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Maxima of ``x`` (times, values), one per cycle of frequency ``f0`` Hz.

    ``refine``:

    * ``"sine"`` (default): least-squares ``a cos ω₀t + b sin ω₀t`` through the
      peak sample and its two neighbours; exact for a sinusoid whatever the
      sampling phase, so it works down to ~4 samples/cycle.
    * ``"parabolic"``: vertex of the parabola through the same three samples;
      its amplitude error grows like (π/N)⁴ for N samples/cycle.
    * ``"none"``: the raw sample (error up to 1 − cos(π/N): 10 % at 7 samples/cycle).

    Peaks below ``floor`` are dropped.

    Examples
    --------
    >>> t = np.arange(0, 3.5, 1 / 7.3)
    >>> tp, xp = peaks(t, np.cos(2 * np.pi * t), 1.0)
    >>> np.round(xp, 9).tolist(), np.round(tp, 9).tolist()
    ([1.0, 1.0, 1.0], [1.0, 2.0, 3.0])
    """
    dt = float(np.median(np.diff(t)))
    distance = max(1, int(0.6 / (f0 * dt)))
    idx, _ = find_peaks(x, distance=distance, height=floor if floor > 0 else None)
    idx = idx[(idx > 0) & (idx < x.size - 1)]
    if refine == "none" or idx.size == 0:
        return t[idx], x[idx]
    tm, t0, tp = t[idx - 1], t[idx], t[idx + 1]
    xm, x0, xp = x[idx - 1], x[idx], x[idx + 1]
    if refine == "parabolic":
        h1, h2 = t0 - tm, tp - t0
        # Vertex of the parabola through three (possibly unevenly spaced) points.
        d1, d2 = (x0 - xm) / h1, (xp - x0) / h2
        curv = (d2 - d1) / (h1 + h2)
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = np.where(curv < 0, (d1 * h2 + d2 * h1) / (h1 + h2) / (-2 * curv), 0.0)
        shift = np.clip(shift, -h1, h2)
        slope0 = (d1 * h2 + d2 * h1) / (h1 + h2)
        return t0 + shift, x0 + slope0 * shift + curv * shift**2
    w = 2 * np.pi * f0
    # Rows: the three samples; unknowns a, b of a·cos(w τ) + b·sin(w τ), τ from the peak sample.
    taus = np.stack([tm - t0, np.zeros_like(t0), tp - t0], axis=1)
    c, s = np.cos(w * taus), np.sin(w * taus)
    y = np.stack([xm, x0, xp], axis=1)
    cc, ss, cs = (c * c).sum(1), (s * s).sum(1), (c * s).sum(1)
    cy, sy = (c * y).sum(1), (s * y).sum(1)
    det = cc * ss - cs**2
    a = (ss * cy - cs * sy) / det
    b = (cc * sy - cs * cy) / det
    amp = np.hypot(a, b)
    shift = np.clip(np.arctan2(b, a) / w, tm - t0, tp - t0)
    return t0 + shift, amp
