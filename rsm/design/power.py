"""Power of a design to detect each model term: Design-Expert's "power at signal/noise 2".

Before any response exists, the chance that the ANOVA t/F test of a term (α = 0.05) comes
out significant when the term is real. The signal Δ (in σ units, default 2 as
Design-Expert) is the change the term makes to the response across the design space, so
the term's coefficient is ``β = Δ / range(term)`` with the range taken over the coded box
[−1, 1]ᵏ: 2 for a term with an odd power anywhere (A, AB, A²B, A³), 1 for a term with only
even powers (A², A²B²). With ν = n − p residual degrees of freedom and
``λ = β² / [(XᵀX)⁻¹]ⱼⱼ`` (σ = 1), the power is ``P(F′(1, ν, λ) > F₁₋α(1, ν))``, the
noncentral-F tail (Montgomery, *Design and Analysis of Experiments*, §3.7 / §6.6). The
defaults are the convention Design-Expert reports (signal-to-noise ratio 2 at 5 % α); that
its effect-size scaling of even-power terms is the one above is not verified against it.

Examples
--------
>>> import numpy as np
>>> X = np.array([[1, a, b] for a in (-1, 1) for b in (-1, 1)] * 2, dtype=float)
>>> power = term_power(X, [(0, 0), (1, 0), (0, 1)], ["Intercept", "A", "B"], 1)
>>> round(power["A"], 4)            # 2² twice: λ = 1²·8 = 8 on ν = 5
0.6228
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.stats

from rsm.errors import RsmError
from rsm.terms import Term

#: Design-Expert's default signal-to-noise ratio and significance level.
SIGNAL_NOISE = 2.0
ALPHA = 0.05


def term_range(term: Term) -> float:
    """Range of the monomial over the coded box [−1, 1]ᵏ: 2 with an odd power, else 1.

    >>> term_range((1, 0)), term_range((2, 0)), term_range((2, 1))
    (2.0, 1.0, 2.0)
    """
    return 2.0 if any(e % 2 for e in term) else 1.0


def term_power(X: np.ndarray, terms: Sequence[Term], labels: Sequence[str], first_term: int,
               signal_noise: float = SIGNAL_NOISE, alpha: float = ALPHA) -> dict[str, float]:
    """Power of each model term (columns ``first_term`` … of ``X``, the estimable columns).

    ``terms``/``labels`` describe those columns; blocks and the intercept sit before
    ``first_term`` and get no power. NaN when the design leaves no residual degree of freedom.
    """
    if not signal_noise > 0:
        raise RsmError(f"signal/noise must be > 0 (in units of sigma), not {signal_noise!r}")
    if not 0 < alpha < 1:
        raise RsmError(f"alpha must lie in (0, 1), not {alpha!r}")
    n, p = X.shape
    df = n - p
    inv_diag = np.diag(np.linalg.inv(X.T @ X))
    out = {}
    for j in range(first_term, p):
        if df < 1:
            out[labels[j]] = float("nan")
            continue
        beta = signal_noise / term_range(terms[j])
        lam = beta * beta / inv_diag[j]
        crit = scipy.stats.f.isf(alpha, 1, df)
        out[labels[j]] = float(scipy.stats.ncf.sf(crit, 1, df, lam))
    return out
