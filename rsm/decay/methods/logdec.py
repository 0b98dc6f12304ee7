"""Logarithmic decrement, the paper's Eq. 1–2 (Alrashidi et al. 2022).

Peak-count convention. The paper writes δ = (1/n) ln[x(t₀)/x(t_{n+1})] with t₀
the first peak and n "the number of peaks considered after t₀": counting t₀ as
peak 1, the last peak used is peak n+1, which lies n periods after t₀. So here
``n`` is the number of periods between the first and last peak used, and

    δ = ln(x₀ / x_n) / n,    ζ = δ / √(4π² + δ²)   (Eq. 2, exact for viscous damping).

Peaks are measured from the midline (offset and drift removed) and refined
below the sample step; with ``refine="none"`` this is the textbook raw-peak
log decrement, which fails below ~20 samples/cycle.
"""

from __future__ import annotations

import math

import numpy as np

from rsm.decay.methods import Estimate
from rsm.decay.modal import Mode, zeta_from_delta
from rsm.decay.peaks import Refine, peaks
from rsm.errors import RsmError


def decay_peaks(
    t: np.ndarray, x: np.ndarray, f0: float, refine: Refine = "sine", floor: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Refined maxima of a baseline-free decay, with at least 2 of them or an error."""
    tp, ap = peaks(t, x, f0, refine=refine, floor=floor)
    if tp.size < 2:
        raise RsmError(
            f"found {tp.size} peak(s) above the noise floor; a decay needs at least 2 "
            "(lengthen the record or lower the noise)"
        )
    return tp, ap


def fit(
    t: np.ndarray,
    x: np.ndarray,
    f0: float,
    n_peaks: int | None = None,
    refine: Refine = "sine",
    floor: float = 0.0,
) -> Estimate:
    """Eq. 1 between the first peak and the ``n_peaks``-th period after it (default: last).

    Examples
    --------
    >>> t = np.arange(0, 5, 0.005)
    >>> x = np.exp(-0.02 * 2 * np.pi * 2 * t) * np.cos(2 * np.pi * 2 * np.sqrt(1 - 4e-4) * t)
    >>> round(fit(t, x, 2.0).primary.zeta, 5)
    0.02
    """
    tp, ap = decay_peaks(t, x, f0, refine, floor)
    periods = np.rint((tp - tp[0]) * f0).astype(int)
    last = tp.size - 1
    if n_peaks is not None:
        hits = np.nonzero(periods == n_peaks)[0]
        if n_peaks < 1 or hits.size == 0:
            raise RsmError(
                f"n_peaks={n_peaks}: no peak {n_peaks} periods after the first; "
                f"{int(periods[-1])} periods are available"
            )
        last = int(hits[0])
    n = int(periods[last])
    if n < 1 or ap[last] <= 0 or ap[0] <= 0:
        raise RsmError("log decrement needs two positive peaks at least one period apart")
    delta = math.log(ap[0] / ap[last]) / n
    f_d = n / float(tp[last] - tp[0])
    zeta = zeta_from_delta(delta)
    w_n = 2 * math.pi * f_d / math.sqrt(max(1e-300, 1 - zeta**2))
    return Estimate(
        method="logdec",
        modes=[Mode(sigma=zeta * w_n, f_d=f_d, amplitude=float(ap[0]))],
        peaks=(tp[: last + 1], ap[: last + 1]),
        extras={"n": n, "delta": delta, "refine": refine},
    )
