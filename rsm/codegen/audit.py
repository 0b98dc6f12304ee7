"""Where a model can be trusted: range, sign, poles and bounds over an input box.

:func:`audit` samples the box with a scrambled Sobol sequence (``2**m``
points over the factors that vary; a factor given as one number is held
fixed), evaluates the model with the reference ``ResponseModel.predict``, and
refines the extremes by bounded local optimisation (Powell) from the best
samples. It reports

* the minimum and maximum of the response (``inf`` when the transform's pole
  lies inside the box: the response is unbounded there),
* the fraction of the box where the response is negative (e.g. a damping
  ratio, which must not be),
* the fraction where the linear predictor lies outside the transform's range
  (``eta <= 0`` for ``1/sqrt(y + k)`` and ``1/(y + k)``: the pole of
  ``y = 1/eta² − k`` is at ``eta = 0``; ``eta < 0`` for a square root),
* the fraction where the response, evaluated by the formula as a simulator
  would, exceeds a given ``bound``,
* the worst points found.

Fractions are of the sampled volume; with ``n`` samples a fraction ``p`` has
a sampling error of at most about ``sqrt(p(1 − p)/n)`` (Sobol points do better).
The same rules (box, transform range, bound) are written into generated
modules as ``DOMAIN`` and enforced by their ``check_domain``.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("x", -1, 1),), response="y",
...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 0.0, "x": 1.0})
>>> r = audit(m, samples=1024)
>>> round(r.fraction_negative, 2), r.minimum, r.maximum
(0.5, -1.0, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize
from scipy.stats import qmc

from rsm.codegen.expression import ModelSource, as_model
from rsm.errors import RsmError
from rsm.model import ResponseModel
from rsm.transform import Transform


def transform_range(transform: Transform) -> dict | None:
    """Where the linear predictor must lie for the back-transform to mean anything.

    Returns ``{"limit": 0.0, "strict": bool, "pole": bool}`` (``eta > limit``
    when strict, else ``eta >= limit``; ``pole`` when ``y → ∞`` at the limit),
    or None when every ``eta`` is valid (none, ln, log10).

    >>> transform_range(Transform("inverse-sqrt", k=6))
    {'limit': 0.0, 'strict': True, 'pole': True}
    """
    if transform.lam == 0.0 or transform.kind == "none":
        return None
    return {"limit": 0.0, "strict": transform.has_pole, "pole": transform.has_pole}


def outside_range(eta: np.ndarray, rng: dict | None) -> np.ndarray:
    """Boolean mask of ``eta`` values outside :func:`transform_range`."""
    eta = np.asarray(eta, dtype=float)
    if rng is None:
        return np.zeros(eta.shape, dtype=bool)
    return eta <= rng["limit"] if rng["strict"] else eta < rng["limit"]


def resolve_box(model: ResponseModel, box: Mapping | None) -> dict[str, tuple[float, float]]:
    """``{factor: (low, high)}`` from the fitted box, overridden by ``box``.

    ``box`` maps factor names to ``(low, high)`` or to one number (held fixed).
    """
    out = {f.name: (f.low, f.high) for f in model.factors}
    for name, value in (box or {}).items():
        if name not in out:
            raise RsmError(
                f"audit box names {name!r}, which is not a factor; the factors are {list(out)}"
            )
        lo, hi = (value, value) if np.isscalar(value) else tuple(value)
        lo, hi = float(lo), float(hi)
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise RsmError(
                f"audit box for {name!r} is ({lo:g}, {hi:g}); give finite (low, high) with "
                "low <= high, or one number to hold it fixed"
            )
        out[name] = (lo, hi)
    return out


def validity_domain(model: ResponseModel, report: AuditReport | None = None) -> dict:
    """What generated code enforces: ``{"box", "transform_range", "bound"}``.

    The box is the audit's (else the fitted box), the range is
    :func:`transform_range` and the bound the audit's upper bound (else None);
    the Python module writes it as ``DOMAIN``, the FMU compiles it into its guard.

    >>> from rsm.factors import Factor
    >>> m = ResponseModel(factors=(Factor("x", 0, 2),), response="y", terms=("Intercept",),
    ...     coefficients_actual={"Intercept": 1.0})
    >>> validity_domain(m)
    {'box': {'x': (0.0, 2.0)}, 'transform_range': None, 'bound': None}
    """
    box = report.box if report is not None else resolve_box(model, None)
    return {
        "box": {k: (float(lo), float(hi)) for k, (lo, hi) in box.items()},
        "transform_range": transform_range(model.transform),
        "bound": None if report is None else report.bound,
    }


@dataclass(frozen=True)
class AuditReport:
    """The result of :func:`audit`; ``str(report)`` prints a short table."""

    response: str
    unit: str
    box: dict[str, tuple[float, float]]
    samples: int
    sampling: str
    minimum: float
    maximum: float
    fraction_negative: float
    fraction_outside_transform: float
    transform_pole: bool
    bound: float | None
    fraction_above_bound: float | None
    worst: tuple[dict, ...]
    factor_units: dict[str, str] = field(default_factory=dict)
    fitted_box: dict[str, tuple[float, float]] = field(default_factory=dict)

    def _at(self, name: str, value: float) -> str:
        unit = self.factor_units.get(name, "")
        return f"{value:.6g}" + (f" {unit}" if unit else "")

    def _fitted(self, name: str) -> str:
        """``(fitted 0 .. 36.46 mm)`` when the audit box differs from the fitted box."""
        fitted = self.fitted_box.get(name)
        if fitted is None or tuple(fitted) == tuple(self.box[name]):
            return ""
        return f"   (fitted {fitted[0]:g} .. {self._at(name, fitted[1])})"

    def to_dict(self) -> dict:
        """JSON-able summary (``inf`` written as the string ``"inf"``)."""
        def clean(v):
            return v if v is None or math.isfinite(v) else str(v)

        return {
            "response": self.response, "unit": self.unit,
            "box": {k: list(v) for k, v in self.box.items()},
            "factor_units": dict(self.factor_units),
            "samples": self.samples, "sampling": self.sampling,
            "minimum": clean(self.minimum), "maximum": clean(self.maximum),
            "fraction_negative": self.fraction_negative,
            "fraction_outside_transform": self.fraction_outside_transform,
            "transform_pole": self.transform_pole,
            "bound": self.bound, "fraction_above_bound": self.fraction_above_bound,
            "worst": [dict(w) for w in self.worst],
        }

    def __str__(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        head = f"{self.response} [{self.unit}]" if self.unit else self.response
        lines = [f"Audit of {head} over the box ({self.sampling}; factors in the model's "
                 "units):"]
        lines += [f"  {k:<12} " + (f"{self._at(k, lo)} (held)" if lo == hi
                                   else f"{lo:g} .. {self._at(k, hi)}") + self._fitted(k)
                  for k, (lo, hi) in self.box.items()]
        lines.append(f"  minimum {self.minimum:.6g}{unit}, maximum {self.maximum:.6g}{unit}")
        lines.append(f"  negative on {100 * self.fraction_negative:.3f} % of the box")
        what = "has its pole (eta <= 0)" if self.transform_pole else "is outside its range"
        lines.append(
            f"  transform {what} on {100 * self.fraction_outside_transform:.3f} % of the box"
        )
        if self.bound is not None:
            lines.append(
                f"  exceeds {self.bound:g}{unit} on {100 * self.fraction_above_bound:.3f} % "
                "of the box"
            )
        for w in self.worst:
            where = ", ".join(f"{k} = {self._at(k, v)}" for k, v in w["at"].items())
            lines.append(f"  {w['what']}: {w['value']:.6g} at {where}")
        return "\n".join(lines)


def audit(
    model: ModelSource,
    box: Mapping[str, float | tuple[float, float]] | None = None,
    bound: float | None = None,
    samples: int = 2**16,
    seed: int = 0,
) -> AuditReport:
    """Audit ``model`` over ``box`` (default: the fitted box of its factors).

    Parameters
    ----------
    model:
        ``ResponseModel``, ``FitResult`` or model JSON path.
    box:
        ``{factor: (low, high) | value}``; unnamed factors keep their fitted range.
    bound:
        Optional upper bound of the response (e.g. an element weight for a drag force).
    samples:
        Number of Sobol points (rounded up to a power of two).
    seed:
        Seed of the Sobol scrambling (results are reproducible).

    Examples
    --------
    >>> from rsm.factors import Factor
    >>> from rsm.model import ResponseModel
    >>> from rsm.transform import Transform
    >>> m = ResponseModel(factors=(Factor("x", 0, 2, "m"),), response="F", response_unit="N",
    ...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": -1.0},
    ...     transform=Transform("inverse"))
    >>> report = audit(m, samples=256)  # 1/F = 1 - x: the pole F = inf sits at x = 1
    >>> report.fraction_outside_transform, report.maximum
    (0.5, inf)
    """
    m = as_model(model)
    limits = resolve_box(m, box)
    names = list(limits)
    lo = np.array([limits[n][0] for n in names])
    hi = np.array([limits[n][1] for n in names])
    free = np.flatnonzero(hi > lo)
    power = max(int(math.ceil(math.log2(max(int(samples), 2)))), 1)
    n = 2**power
    x = np.tile(lo, (n, 1))
    if free.size:
        u = qmc.Sobol(d=free.size, scramble=True, seed=seed).random_base2(power)
        x[:, free] = lo[free] + u * (hi[free] - lo[free])
    eta = m.linear_predictor(x)
    rng = transform_range(m.transform)
    bad = outside_range(eta, rng)
    pole = bool(rng and rng["pole"])
    with np.errstate(all="ignore"):
        y = np.asarray(m.transform.inverse(eta), dtype=float)
    valid = ~bad & np.isfinite(y)

    def point(v: np.ndarray) -> dict[str, float]:
        return {k: float(c) for k, c in zip(names, v, strict=True)}

    worst = []
    minimum, maximum = math.inf, -math.inf
    # With the pole inside the box the response is unbounded above: report the
    # sample nearest the pole instead of polishing a meaningless maximum.
    crosses_pole = pole and bool(bad.any())
    searches = ((1.0, "minimum"),) if crosses_pole else ((1.0, "minimum"), (-1.0, "maximum"))
    if valid.any():
        for sign, what in searches:
            best_x, best_y = _refine(m, x[valid], sign, lo, hi, free, rng)
            worst.append({"what": what, "value": sign * best_y, "at": point(best_x)})
        minimum = worst[0]["value"]
        maximum = worst[-1]["value"]
    if crosses_pole:
        maximum = math.inf
        near = int(np.argmin(np.abs(eta)))
        worst.append({"what": "closest to the pole (eta)", "value": float(eta[near]),
                      "at": point(x[near])})
    sampling = (
        f"{n} scrambled Sobol points (seed {seed}) over {free.size} varying factor(s)"
        + "".join(f"; {names[i]} held at {lo[i]:g}" + (f" {m.factors[i].unit}"
                                                      if m.factors[i].unit else "")
                  for i in np.flatnonzero(hi == lo))
    )
    return AuditReport(
        response=m.response,
        unit=m.response_unit,
        box=limits,
        samples=n,
        sampling=sampling,
        minimum=float(minimum),
        maximum=float(maximum),
        fraction_negative=float(np.mean(valid & (y < 0))),
        fraction_outside_transform=float(np.mean(bad)),
        transform_pole=pole,
        bound=None if bound is None else float(bound),
        fraction_above_bound=None if bound is None else float(np.mean(y > bound)),
        worst=tuple(worst),
        factor_units={f.name: f.unit for f in m.factors},
        fitted_box={f.name: (float(f.low), float(f.high)) for f in m.factors},
    )


def _refine(m: ResponseModel, x: np.ndarray, sign: float, lo, hi, free, rng, starts: int = 3):
    """Lowest ``sign·y`` from the samples ``x``, polished by bounded Powell searches."""
    with np.errstate(all="ignore"):
        f = sign * np.asarray(m.predict(x), dtype=float)
    order = np.argsort(f)[:starts]
    best_x, best_f = x[order[0]].copy(), float(f[order[0]])
    if not free.size:
        return best_x, best_f
    base = best_x.copy()

    def objective(z: np.ndarray) -> float:
        full = base.copy()
        full[free] = z
        eta = m.linear_predictor(full[None, :])
        if outside_range(eta, rng)[0]:
            return math.inf
        return float(sign * m.transform.inverse(eta)[0])

    bounds = list(zip(lo[free], hi[free], strict=True))
    for i in order:
        # Powell copes with the infinite penalty beyond a pole; L-BFGS-B then
        # lands exactly on active bounds (extremes of polynomials sit on faces).
        z, fz = x[i, free], float(f[i])
        with np.errstate(all="ignore"):
            for method in ("Powell", "L-BFGS-B"):
                res = optimize.minimize(objective, z, method=method, bounds=bounds)
                if np.isfinite(res.fun) and res.fun < fz:
                    z, fz = res.x, float(res.fun)
            # Optimisers stop a tolerance short of a bound; snap onto the face.
            snapped = _snap(z, lo[free], hi[free])
            f_snapped = objective(snapped)
            if f_snapped <= fz:
                z, fz = snapped, f_snapped
        if fz < best_f:
            best_f = fz
            best_x[free] = z
    return best_x, best_f


def _snap(z: np.ndarray, lo: np.ndarray, hi: np.ndarray, rel: float = 1e-6) -> np.ndarray:
    tol = rel * (hi - lo)
    return np.where(z - lo < tol, lo, np.where(hi - z < tol, hi, z))
