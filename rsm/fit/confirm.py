"""Confirmation runs: what the mean of n new runs at a setting should fall in (Design-Expert).

At a point x₀ (coded model row f₀) with residual SD s on ν residual degrees of freedom and
``d² = f₀ᵀ(XᵀX)⁻¹f₀`` (so the standard error of the fitted mean is ``SE = s·d``):

* prediction interval for the mean of ``n`` future runs (Stat-Ease, *Design-Expert
  documentation*, "Interval Estimates"; Montgomery, *Design and Analysis of Experiments*,
  §10.6): ``ŷ ± t(1 − α/2, ν) · s · sqrt(1/n + d²)``;
* two-sided tolerance interval that holds at least a proportion ``P`` of individual
  outcomes with confidence ``γ``: ``ŷ ± k·s``. ``method="wallis"`` (default) is the
  noncentral-χ² factor ``k = sqrt(ν · χ²₁,P(d²) / χ²ν,1−γ)`` (Wallis 1951; Howe 1969 is its
  normal approximation; the regression form is Young's R package ``tolerance``,
  ``regtol.int``, with effective sample size 1/d²); ``method="exact"`` solves the exact
  coverage equation ``E_z[P(χ²ν > ν·r(z)²/k²)] = γ`` with ``z ~ N(0, d²)`` and
  ``Φ(z + r) − Φ(z − r) = P`` (Krishnamoorthy & Mathew, *Statistical Tolerance Regions*,
  2009, §2.3). The Stat-Ease page gives the CI and PI formulas and the defaults
  (95 % confidence, P = 99 %) but not which tolerance factor Design-Expert uses;
  the two agree within 1 % for d² ≤ 0.7 (inside a design: a run's leverage is d²) and
  within 3 % at d² = 1.

Bounds are computed on the fitted (transformed) scale and back-transformed.

Examples
--------
>>> import rsm
>>> data = rsm.datasets.load("montgomery_11_2")
>>> fit = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
...                               rsm.Factor("Temp", 170, 180, "degF")])
>>> c = fit.confirm({"Time": 85.0, "Temp": 175.0}, n=3)
>>> round(c.predicted, 2), round(c.pi_low, 2), round(c.pi_high, 2)
(79.94, 79.48, 80.4)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.optimize
import scipy.stats

from rsm.errors import RsmError
from rsm.factors import to_coded
from rsm.model import ResponseModel
from rsm.terms import model_matrix


def tolerance_factor(d2: float, df: int, proportion: float = 0.99, confidence: float = 0.95,
                     method: str = "wallis") -> float:
    """Two-sided normal tolerance factor k for an estimate with variance ``d²·σ²`` (see above).

    With ``d² = 1/n`` this is the one-sample factor.

    >>> round(tolerance_factor(1 / 10, 9, 0.99, 0.95), 3)
    4.433
    >>> round(tolerance_factor(1 / 10, 9, 0.99, 0.95, method="exact"), 3)
    4.437
    """
    if not 0 < proportion < 1 or not 0 < confidence < 1:
        raise RsmError(f"proportion and confidence must lie in (0, 1), got {proportion}, "
                       f"{confidence}")
    if df < 1:
        raise RsmError("a tolerance interval needs at least one residual degree of freedom")
    lower = scipy.stats.chi2.ppf(1 - confidence, df)
    if method == "wallis":
        return math.sqrt(df * scipy.stats.ncx2.ppf(proportion, 1, d2) / lower)
    if method != "exact":
        raise RsmError(f"method must be 'wallis' or 'exact', not {method!r}")
    # z = d·u with u standard normal (the integrand is even in u): Gauss–Legendre on [0, 10]
    nodes, weights = np.polynomial.legendre.leggauss(96)
    u, w = 5.0 * (nodes + 1.0), 5.0 * weights * scipy.stats.norm.pdf(5.0 * (nodes + 1.0))
    r2 = scipy.stats.ncx2.ppf(proportion, 1, d2 * u * u)  # Φ(z + r) − Φ(z − r) = P

    def coverage(k: float) -> float:
        return 2 * float(w @ scipy.stats.chi2.sf(df * r2 / (k * k), df))

    k0 = math.sqrt(df * scipy.stats.ncx2.ppf(proportion, 1, d2) / lower)
    return scipy.optimize.brentq(lambda k: coverage(k) - confidence, 0.5 * k0, 2 * k0,
                                 xtol=1e-12)


@dataclass(frozen=True)
class Confirmation:
    """Result of :func:`confirm`: the intervals a confirmation run is judged against.

    Scalars are on the response's own (back-transformed) scale; ``se_mean`` and
    ``k`` are on the fitted scale.
    """

    model: ResponseModel
    point: pd.Series
    n: int
    predicted: float
    se_mean: float
    level: float
    pi_low: float
    pi_high: float
    proportion: float
    confidence: float
    k: float
    ti_low: float
    ti_high: float
    observed_mean: float | None = None

    @property
    def confirmed(self) -> bool | None:
        """Whether the observed mean lies inside the prediction interval (None without data)."""
        if self.observed_mean is None:
            return None
        return bool(self.pi_low <= self.observed_mean <= self.pi_high)

    def to_frame(self) -> pd.DataFrame:
        """One row: predicted mean, SE, PI and TI bounds (and the data mean when given)."""
        row = {"predicted": self.predicted, "se_mean": self.se_mean, "n": self.n,
               "pi_low": self.pi_low, "pi_high": self.pi_high, "ti_low": self.ti_low,
               "ti_high": self.ti_high}
        if self.observed_mean is not None:
            row["data_mean"] = self.observed_mean
        return pd.DataFrame([row], index=[self.model.response])

    def __str__(self) -> str:
        unit = f" [{self.model.response_unit}]" if self.model.response_unit else ""
        at = ", ".join(f"{f.name} = {self.point[f.name]:.6g}" + (f" {f.unit}" if f.unit else "")
                       for f in self.model.factors)
        pi = f"{100 * self.level:g}% PI"
        ti = f"{100 * self.confidence:g}% TI for {100 * self.proportion:g}% of the population"
        head = f"{'Response':<14}{'Predicted':>12}{'SE Mean':>12}{'n':>5}" \
               f"{pi + ' low':>16}{pi + ' high':>16}{'TI low':>12}{'TI high':>12}"
        row = (f"{self.model.response + unit:<14}{self.predicted:>12.6g}{self.se_mean:>12.4g}"
               f"{self.n:>5}{self.pi_low:>16.6g}{self.pi_high:>16.6g}{self.ti_low:>12.6g}"
               f"{self.ti_high:>12.6g}")
        lines = [f"Confirmation at {at}", head, row, f"TI: {ti} (k = {self.k:.4g})"]
        if self.observed_mean is not None:
            verdict = "inside" if self.confirmed else "OUTSIDE"
            lines.append(f"Data mean {self.observed_mean:.6g} is {verdict} the {pi}")
        return "\n".join(lines)


def confirm(model: ResponseModel, point: Mapping[str, float] | pd.Series, n: int = 1,
            level: float = 0.95, proportion: float = 0.99, confidence: float | None = None,
            observed: Sequence[float] | None = None, method: str = "wallis") -> Confirmation:
    """Intervals for confirmation runs at ``point`` (actual units; see the module docstring).

    ``confidence`` of the tolerance interval defaults to ``level``; ``observed`` are the
    confirmation results (their mean is checked against the prediction interval).
    """
    if model.covariance_coded is None or "sigma" not in model.statistics:
        raise RsmError(f"the model of {model.response!r} carries no covariance matrix or "
                       "residual SD (not fitted by rsm.fit); intervals are not available")
    if not isinstance(n, int | np.integer) or n < 1:
        raise RsmError(f"n (the number of confirmation runs) must be a whole number >= 1, "
                       f"not {n!r}")
    if not 0 < level < 1:
        raise RsmError(f"level must lie in (0, 1), not {level}")
    missing = [f.name for f in model.factors if f.name not in point]
    if missing:
        raise RsmError(f"the confirmation point lacks factor(s) {missing}; give every factor "
                       "in actual units")
    values = np.array([[float(point[f.name]) for f in model.factors]])
    frame = pd.DataFrame(values, columns=list(model.factor_names))
    f0 = model_matrix(to_coded(model.factors, values), model.term_tuples)[0]
    var_mean = float(f0 @ np.asarray(model.covariance_coded) @ f0)
    s = float(model.statistics["sigma"])
    df = int(model.statistics["residual_df"])
    lin = float(model.linear_predictor(frame)[0])
    half = scipy.stats.t.ppf((1 + level) / 2, df) * math.sqrt(s * s / n + var_mean)
    confidence = level if confidence is None else float(confidence)
    k = tolerance_factor(var_mean / (s * s), df, proportion, confidence, method)
    inverse = model.transform.inverse

    def bounds(h: float) -> tuple[float, float]:
        a, b = float(inverse(lin - h)), float(inverse(lin + h))
        return min(a, b), max(a, b)

    obs = None
    if observed is not None:
        obs_arr = np.asarray(observed, dtype=float)
        if obs_arr.size == 0 or not np.all(np.isfinite(obs_arr)):
            raise RsmError("observed must be a non-empty list of finite confirmation results")
        obs = float(obs_arr.mean())
    pi_low, pi_high = bounds(half)
    ti_low, ti_high = bounds(k * s)
    return Confirmation(
        model=model, point=pd.Series(values[0], index=list(model.factor_names)), n=int(n),
        predicted=float(model.predict(frame)[0]), se_mean=math.sqrt(var_mean), level=level,
        pi_low=pi_low, pi_high=pi_high, proportion=proportion, confidence=confidence, k=k,
        ti_low=ti_low, ti_high=ti_high, observed_mean=obs,
    )
