"""Canonical analysis, ridge analysis and steepest ascent of a fitted surface (R ``rsm`` style).

In coded units a second-order fit is ``ŷ(x) = b0 + xᵀb + xᵀBx`` with ``B`` symmetric
(squares on the diagonal, half of each two-factor interaction off it). With blocks the
intercept is the average over blocks (sum-to-zero coding), so every quantity here describes
the block-averaged surface; the geometry (stationary point, eigen-directions, paths) does not
depend on the blocks at all. Everything is computed on the fitted (transformed) scale;
predicted responses are back-transformed.

* :func:`canonical` — stationary point ``xₛ = −½B⁻¹b`` (coded and actual), ``ŷ(xₛ)``, the
  eigenvalues and eigenvectors of ``B``, the nature of the point and whether it lies in the
  design region (Myers, Montgomery & Anderson-Cook, *Response Surface Methodology*, 3rd ed.,
  §6.3; R rsm's ``canonical``);
* :func:`ridge_path` — Hoerl's ridge analysis (Hoerl 1959; Draper 1963, *Technometrics* 5,
  469–479): the point of largest (or smallest) ``ŷ`` on each sphere ``|x| = d``, i.e.
  ``x(γ) = −½(B − γI)⁻¹b`` with the multiplier ``γ > λ_max`` (``γ < λ_min`` for descent) that
  puts it at radius ``d``. For a first-order model (``B = 0``) this is the straight path of
  steepest ascent ``x = d·b/|b|`` — R rsm's ``steepest`` does both the same way.

Nature of the stationary point (the documented threshold): eigenvalues with
``|λ| < threshold`` count as zero, with ``threshold = 0.1·max|λ|`` by default (R rsm's
``canonical`` default). All remaining eigenvalues negative → ``"maximum"``, all positive →
``"minimum"``, mixed → ``"saddle"``; any counted as zero → ``"ridge"`` (a stationary or
rising ridge), and then :attr:`CanonicalAnalysis.ridge_point` is R's thresholded
stationary point: the centre of the surviving canonical directions nearest the design centre.

Examples
--------
>>> import rsm
>>> data = rsm.datasets.load("chemreact")
>>> fit = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
...                               rsm.Factor("Temp", 170, 180, "degF")], block="Block")
>>> can = fit.canonical()
>>> can.nature, can.stationary(coded=True).round(4).tolist()   # Lenth, JSS 32(7)
('maximum', [0.3723, 0.3344])
>>> can.eigenvalues.round(4).tolist()
[-0.9233, -1.3187]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.optimize

from rsm.errors import RsmError
from rsm.factors import to_actual
from rsm.model import ResponseModel
from rsm.terms import degree

#: Default ridge threshold, as a fraction of the largest |eigenvalue| (R rsm's ``canonical``).
RIDGE_FRACTION = 0.1
#: Distances (coded units) of the default paths: 0 to 5 by 0.5, as R rsm's ``steepest``.
DEFAULT_DIST = tuple(np.arange(0, 5.01, 0.5).round(10))


def surface_parts(model: ResponseModel) -> tuple[float, np.ndarray, np.ndarray]:
    """``(b0, b, B)`` of ``ŷ = b0 + xᵀb + xᵀBx`` in coded units (fitted scale).

    >>> from rsm.factors import Factor
    >>> m = ResponseModel(factors=(Factor("A", -1, 1), Factor("B", -1, 1)), response="y",
    ...                   terms=("Intercept", "A", "A*B", "B^2"),
    ...                   coefficients_coded={"Intercept": 1.0, "A": 2.0, "A*B": 3.0, "B^2": -1.0})
    >>> b0, b, B = surface_parts(m)
    >>> b0, b.tolist(), B.tolist()
    (1.0, [2.0, 0.0], [[0.0, 1.5], [1.5, -1.0]])
    """
    if model.coefficients_coded is None:
        raise RsmError(
            f"the model of {model.response!r} has actual-unit coefficients only; the canonical "
            "and path analyses work in coded units (refit it with rsm.fit or drillrsm fit)"
        )
    k = len(model.factors)
    b0, b, B = 0.0, np.zeros(k), np.zeros((k, k))
    for term, c in zip(model.term_tuples, model.coefficients_coded.values(), strict=True):
        if degree(term) > 2:
            raise RsmError(
                f"the model of {model.response!r} has terms of degree 3 (e.g. a reduced cubic); "
                "canonical, ridge and steepest-ascent analyses need a first- or second-order "
                "model — refit with model='quadratic' or 'linear' (drillrsm fit --model quadratic)"
            )
        idx = [i for i, e in enumerate(term) for _ in range(e)]
        if not idx:
            b0 = float(c)
        elif len(idx) == 1:
            b[idx[0]] = c
        elif idx[0] == idx[1]:
            B[idx[0], idx[0]] = c
        else:
            B[idx[0], idx[1]] = B[idx[1], idx[0]] = c / 2
    return b0, b, B


def _predict_coded(model: ResponseModel, coded: np.ndarray) -> np.ndarray:
    actual = to_actual(model.factors, np.atleast_2d(coded))
    return model.predict(pd.DataFrame(actual, columns=list(model.factor_names)))


@dataclass(frozen=True)
class CanonicalAnalysis:
    """Result of :func:`canonical` (see the module docstring).

    ``eigenvalues`` are in decreasing order (as R prints them); column ``j`` of
    ``eigenvectors`` belongs to ``eigenvalues[j]``. ``region_low``/``region_high`` are the
    coded limits of the design region used for :attr:`inside`.
    """

    model: ResponseModel
    stationary_coded: np.ndarray
    predicted: float
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    threshold: float
    nature: str
    ridge_point_coded: np.ndarray | None
    region_low: np.ndarray
    region_high: np.ndarray

    def stationary(self, coded: bool = False) -> pd.Series:
        """The stationary point, in actual units (default) or coded."""
        x = self.stationary_coded if coded else to_actual(self.model.factors,
                                                          self.stationary_coded)
        return pd.Series(np.asarray(x, dtype=float), index=list(self.model.factor_names),
                         name="stationary point")

    def ridge_point(self, coded: bool = False) -> pd.Series | None:
        """R rsm's thresholded stationary point when the surface is a ridge, else None."""
        if self.ridge_point_coded is None:
            return None
        x = self.ridge_point_coded if coded else to_actual(self.model.factors,
                                                           self.ridge_point_coded)
        return pd.Series(np.asarray(x, dtype=float), index=list(self.model.factor_names),
                         name="ridge point")

    @property
    def inside(self) -> bool:
        """True when the stationary point lies in the design region (coded box)."""
        x = self.stationary_coded
        return bool(np.all(x >= self.region_low - 1e-9) and np.all(x <= self.region_high + 1e-9))

    @property
    def distance(self) -> float:
        """Distance of the stationary point from the design centre, in coded units."""
        return float(np.linalg.norm(self.stationary_coded))

    def eigen_table(self) -> pd.DataFrame:
        """Eigenvectors as a DataFrame (rows: factors; columns: λ1, λ2, ...)."""
        return pd.DataFrame(self.eigenvectors, index=list(self.model.factor_names),
                            columns=[f"λ{j + 1}" for j in range(len(self.eigenvalues))])

    def path(self, dist: Sequence[float] | None = None, which: int | None = None,
             descent: bool = False) -> SurfacePath:
        """R rsm's ``canonical.path``: ``x = origin + d·v_which`` along one canonical axis.

        The origin is :meth:`ridge_point` on a ridge, else the stationary point; ``which``
        (0-based) defaults to the largest eigenvalue (the smallest with ``descent``);
        ``dist`` is signed, default −5 … 5 by 0.5.
        """
        dist = np.arange(-5, 5.01, 0.5).round(10) if dist is None else np.asarray(dist, float)
        k = len(self.eigenvalues)
        which = (k - 1 if descent else 0) if which is None else int(which)
        if not 0 <= which < k:
            raise RsmError(f"which must be 0..{k - 1} (an eigenvalue index), not {which}")
        origin = self.stationary_coded if self.ridge_point_coded is None else (
            self.ridge_point_coded)
        coded = origin + dist[:, None] * self.eigenvectors[:, which]
        return SurfacePath(self.model, dist, coded, f"Canonical path along eigenvector "
                           f"{which + 1} (λ = {self.eigenvalues[which]:.6g}) from the "
                           + ("ridge point" if self.ridge_point_coded is not None
                              else "stationary point"))

    @property
    def ridge_predicted(self) -> float | None:
        """Predicted response at :meth:`ridge_point` (None when the surface is not a ridge)."""
        if self.ridge_point_coded is None:
            return None
        return float(_predict_coded(self.model, self.ridge_point_coded)[0])

    def __str__(self) -> str:
        m = self.model
        unit = f" {m.response_unit}" if m.response_unit else ""
        blocked = " (blocks averaged)" if m.statistics.get("blocks") else ""
        columns = [f.label() for f in m.factors]

        def point(which: str, coded: pd.Series, actual: pd.Series, yhat: float) -> list[str]:
            table = pd.DataFrame([coded.to_numpy(), actual.to_numpy()], index=["coded", "actual"],
                                 columns=columns)
            return [f"{which}:", table.to_string(float_format="%.7g"),
                    f"Predicted {m.response} there{blocked}: {yhat:.7g}{unit}"]

        lines = [f"Canonical analysis of {m.response} (eigen-analysis in coded units)"]
        lines += point("Stationary point of response surface", self.stationary(coded=True),
                       self.stationary(), self.predicted)
        lines += ["", "Eigenanalysis:", "$values",
                  "  " + "  ".join(f"{v:.7g}" for v in self.eigenvalues), "$vectors",
                  self.eigen_table().to_string(float_format="%.7g"), ""]
        where = "inside" if self.inside else "outside"
        lines.append(f"Nature: {self.nature} (eigenvalues with |λ| < {self.threshold:.4g} "
                     f"count as zero); the stationary point lies {where} the design region, "
                     f"{self.distance:.4g} coded units from its centre")
        ridge = self.ridge_point(coded=True)
        if ridge is not None:
            lines += [""] + point("Ridge point (R rsm's altered stationary point: the centre of "
                                  "the surviving canonical directions nearest the design centre)",
                                  ridge, self.ridge_point(), self.ridge_predicted)
        return "\n".join(lines)

    def to_frame(self) -> pd.DataFrame:
        """One row per factor: the stationary (and ridge) point, coded and actual, and the
        eigenvectors; a last row ``eigenvalue`` (and ``predicted`` in the point columns)."""
        frame = pd.DataFrame({"stationary_coded": self.stationary(coded=True),
                              "stationary": self.stationary()})
        if self.ridge_point_coded is not None:
            frame["ridge_coded"] = self.ridge_point(coded=True)
            frame["ridge"] = self.ridge_point()
        frame = frame.join(self.eigen_table().rename(columns=lambda c: c.replace("λ", "lambda")))
        last = {c: np.nan for c in frame.columns}
        last.update({f"lambda{j + 1}": v for j, v in enumerate(self.eigenvalues)})
        yhat = {"stationary_coded": self.predicted, "stationary": self.predicted}
        if self.ridge_point_coded is not None:
            yhat.update(ridge_coded=self.ridge_predicted, ridge=self.ridge_predicted)
        frame.loc["eigenvalue"] = pd.Series(last)
        frame.loc["predicted"] = pd.Series({c: yhat.get(c, np.nan) for c in frame.columns})
        frame.index.name = "factor"
        return frame


def canonical(model: ResponseModel, region: tuple[np.ndarray, np.ndarray] | None = None,
              threshold: float | None = None) -> CanonicalAnalysis:
    """Canonical analysis of a second-order model (see the module docstring).

    With an exactly singular ``B`` (e.g. a model without some squares) the stationary point is
    the one nearest the centre (the minimum-norm solution of ``2Bx = −b``).

    ``region`` is the coded box ``(low, high)`` the design spans (default ±1);
    ``threshold`` the |eigenvalue| below which an eigenvalue counts as zero
    (default :data:`RIDGE_FRACTION` × the largest |eigenvalue|).
    """
    b0, b, B = surface_parts(model)
    if not B.any():
        raise RsmError(
            f"the model of {model.response!r} is first order (no squares or interactions): "
            "it has no stationary point; use steepest() for the path of steepest ascent"
        )
    values, vectors = np.linalg.eigh(B)
    values, vectors = values[::-1], vectors[:, ::-1]
    top = float(np.max(np.abs(values)))
    thr = RIDGE_FRACTION * top if threshold is None else float(threshold)
    if thr < 0 or thr > top:
        raise RsmError(f"threshold must be between 0 and the largest |eigenvalue| {top:.6g}, "
                       f"not {thr:g}")
    active = np.abs(values) >= thr
    exact = np.abs(values) > 1e-12 * top

    def centre(keep: np.ndarray) -> np.ndarray:
        U = vectors[:, keep]
        return -0.5 * U @ ((U.T @ b) / values[keep])

    stationary = centre(exact)
    ridge = None if active.all() else centre(active)
    kept = values[active]
    if not active.all():
        nature = "ridge"
    elif np.all(kept < 0):
        nature = "maximum"
    elif np.all(kept > 0):
        nature = "minimum"
    else:
        nature = "saddle"
    k = len(b)
    low, high = (np.full(k, -1.0), np.full(k, 1.0)) if region is None else (
        np.asarray(region[0], float), np.asarray(region[1], float))
    return CanonicalAnalysis(
        model=model, stationary_coded=stationary,
        predicted=float(_predict_coded(model, stationary)[0]), eigenvalues=values,
        eigenvectors=vectors, threshold=thr, nature=nature, ridge_point_coded=ridge,
        region_low=low, region_high=high,
    )


@dataclass(frozen=True)
class SurfacePath:
    """Points along a path with their coded and actual settings and the predicted response.

    ``to_frame()`` gives columns ``dist``, ``<factor>_coded`` ..., ``<factor>`` ... (actual
    units) and the response; ``print()`` shows R rsm's layout
    (``dist  x… | actual… | yhat``).
    """

    model: ResponseModel
    dist: np.ndarray
    coded: np.ndarray
    method: str

    @property
    def actual(self) -> np.ndarray:
        """The path in actual units, one row per distance."""
        return to_actual(self.model.factors, self.coded)

    @property
    def predicted(self) -> np.ndarray:
        """Predicted (back-transformed) response along the path, blocks averaged."""
        return _predict_coded(self.model, self.coded)

    def to_frame(self) -> pd.DataFrame:
        """The path as a DataFrame (see the class docstring)."""
        names = list(self.model.factor_names)
        frame = pd.DataFrame({"dist": self.dist})
        for j, n in enumerate(names):
            frame[f"{n}_coded"] = self.coded[:, j]
        for j, n in enumerate(names):
            frame[n] = self.actual[:, j]
        frame[self.model.response] = self.predicted
        return frame

    def __str__(self) -> str:
        names = list(self.model.factor_names)
        frame = self.to_frame()
        head = ["dist", *names, "|", *[f.label() for f in self.model.factors], "|",
                self.model.response + (f" [{self.model.response_unit}]"
                                       if self.model.response_unit else "")]
        rows = [[f"{d:.4g}", *[f"{v:.3f}" for v in frame.iloc[i, 1:1 + len(names)]], "|",
                 *[f"{v:.6g}" for v in self.actual[i]], "|", f"{self.predicted[i]:.6g}"]
                for i, d in enumerate(self.dist)]
        widths = [max(len(r[c]) for r in [head, *rows]) for c in range(len(head))]
        table = [" ".join(cell.rjust(w) for cell, w in zip(r, widths, strict=True))
                 for r in [head, *rows]]
        return "\n".join([f"{self.method} (dist in coded units):", *table])


def ridge_path(model: ResponseModel, dist: Sequence[float] | None = None,
               descent: bool = False) -> SurfacePath:
    """Constrained optimum of ``ŷ`` on spheres ``|x| = d`` (see the module docstring).

    Works for first-order models too (then the path is straight: steepest ascent).
    """
    dist = np.asarray(DEFAULT_DIST if dist is None else dist, dtype=float)
    if dist.ndim != 1 or not np.all(np.isfinite(dist)) or np.any(dist < 0):
        raise RsmError("dist must be a list of finite distances >= 0 (coded units)")
    _, b, B = surface_parts(model)
    if descent:
        b, B = -b, -B
    if not b.any():
        raise RsmError(f"the model of {model.response!r} has no linear terms at the centre; "
                       "the path from the centre is not defined")
    values, vectors = np.linalg.eigh(B)
    c = vectors.T @ b
    top = values[-1]

    def point(gamma: float) -> np.ndarray:
        return -0.5 * vectors @ (c / (values - gamma))

    def radius(gamma: float) -> float:
        return float(np.linalg.norm(0.5 * c / (values - gamma)))

    coded = np.zeros((len(dist), len(b)))
    scale = 0.5 * float(np.linalg.norm(b))
    for i, d in enumerate(dist):
        if d == 0:
            continue
        # |x(γ)| falls from +inf (γ ↓ λ_max) to at most d at γ = λ_max + |b|/(2d)
        hi = top + scale / d
        eps = scale / d
        while radius(top + eps) <= d and eps > 1e-13 * scale / d:
            eps *= 1e-2
        if radius(top + eps) <= d:
            # "hard case": b has no component along the top eigenvector; the optimum is the
            # bounded part plus a step along that eigenvector (Moré & Sorensen 1983)
            top_mask = np.isclose(values, top, rtol=0, atol=1e-12 * max(1.0, abs(top)))
            rest = np.where(top_mask, 0.0, c / np.where(top_mask, 1.0, values - top))
            x0 = -0.5 * vectors @ rest
            step = np.sqrt(max(d * d - x0 @ x0, 0.0))
            coded[i] = x0 + step * vectors[:, np.flatnonzero(top_mask)[0]]
            continue
        if radius(hi) >= d:  # B = 0 (first order): the bound is the answer
            gamma = hi
        else:
            gamma = scipy.optimize.brentq(lambda g, d=d: radius(g) - d, top + eps, hi,
                                          xtol=1e-14, rtol=1e-14, maxiter=500)
        coded[i] = point(gamma)
    kind = "descent" if descent else "ascent"
    method = (f"Path of steepest {kind}" if not B.any() else
              f"Path of steepest {kind} from ridge analysis (Hoerl)")
    return SurfacePath(model, dist, coded, method)


def summary_text(model: ResponseModel, region: tuple[np.ndarray, np.ndarray]) -> str:
    """What ``print(fit)`` adds after the fit statistics, as R rsm's ``summary``: the canonical
    analysis of a second-order model, the direction of steepest ascent of a first-order one,
    nothing for other models (cubic terms, mean only, actual-unit coefficients only)."""
    try:
        _, b, B = surface_parts(model)
    except RsmError:
        return ""
    if B.any():
        return str(canonical(model, region))
    if not b.any():
        return ""
    direction = b / np.linalg.norm(b)
    step = direction * np.array([f.half_range for f in model.factors])
    names = list(model.factor_names)
    return "\n".join([
        "Direction of steepest ascent (at radius 1, coded):",
        "  " + "  ".join(f"{n} {v:.7g}" for n, v in zip(names, direction, strict=True)),
        "Corresponding increment in original units:",
        "  " + "  ".join(f"{f.name} {v:.7g}" + (f" {f.unit}" if f.unit else "")
                         for f, v in zip(model.factors, step, strict=True)),
    ])
