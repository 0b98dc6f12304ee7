"""The result of :func:`rsm.fit`: tables, equations, predictions, diagnostics, the model file.

A :class:`FitResult` wraps the data-only :class:`rsm.ResponseModel` (``.model``,
what code generation and the simulator consume) with the ANOVA, the fit
statistics, the coefficient table and the elimination history. ``save`` writes
the model JSON with those tables inside ``statistics``; :func:`load_model`
restores a result that predicts identically and prints the same tables (the
per-run diagnostics need the data and are not stored).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import scipy.special

from rsm.errors import RsmError
from rsm.fit import canonical as canon
from rsm.fit.confirm import Confirmation, confirm
from rsm.fit.diagnostics import run_diagnostics
from rsm.fit.inputs import FitData
from rsm.fit.intervals import back_transformed, mean_variance, t_quantile
from rsm.fit.modelspace import ModelSpace
from rsm.fit.summary import sequential_summary
from rsm.model import ResponseModel
from rsm.tablecells import cell_text
from rsm.terms import parse_term, term_label

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

#: Columns of :attr:`FitResult.steps` (indexed by ``step``).
STEP_COLUMNS = ("action", "term", "p", "criterion")
STAT_LABELS = (
    ("std_dev", "Std. Dev."), ("mean", "Mean"), ("cv_percent", "C.V. %"), ("r2", "R²"),
    ("adj_r2", "Adjusted R²"), ("pred_r2", "Predicted R²"), ("press", "PRESS"),
    ("adeq_precision", "Adeq Precision"),
)


def records(frame: pd.DataFrame, index_name: str) -> list[dict]:
    """A DataFrame as JSON-ready records with its index under ``index_name``."""
    # The rows of frame.to_numpy(), as iterrows() would give them (numeric columns upcast
    # together), without building one Series per row.
    return row_records(frame.index, frame.columns, frame.to_numpy().tolist(), index_name)


def row_records(index: Iterable, columns: Iterable, rows: Iterable[Sequence],
                index_name: str) -> list[dict]:
    """Records from row values (what :func:`records` makes of a table's rows).

    >>> row_records(["Model"], ["SS", "df"], [[np.float64(2.5), 3]], "source")
    [{'source': 'Model', 'SS': 2.5, 'df': 3}]
    """
    names = [str(c) for c in columns]
    return [
        {index_name: idx, **{c: v.item() if isinstance(v, np.generic) else v
                             for c, v in zip(names, row, strict=True)}}
        for idx, row in zip(index, rows, strict=True)
    ]


def steps_frame(steps: Sequence[Mapping]) -> pd.DataFrame:
    """The selection history (dicts with ``step`` and :data:`STEP_COLUMNS`) indexed by step.

    >>> steps_frame([{"step": 1, "action": "remove", "term": "A", "p": 0.5,
    ...               "criterion": None}])["term"].tolist()
    ['A']
    """
    if not steps:
        return pd.DataFrame(columns=["step", *STEP_COLUMNS]).set_index("step")
    return pd.DataFrame({c: [s[c] for s in steps] for c in STEP_COLUMNS},
                        index=pd.Index([s["step"] for s in steps], name="step"))


def from_records(rows: Sequence[Mapping], index_name: str,
                 columns: Sequence[str] = ()) -> pd.DataFrame:
    """Inverse of :func:`records` (JSON nulls back to NaN in numeric columns)."""
    if not rows:
        return pd.DataFrame(columns=list(columns)).rename_axis(index_name if columns else None)
    frame = pd.DataFrame(list(rows)).set_index(index_name)
    frame.index.name = None
    for col in frame.columns:
        if col not in ("note", "action", "term"):
            frame[col] = pd.to_numeric(frame[col], errors="coerce")
        if col == "df" and frame[col].notna().all():
            frame[col] = frame[col].astype(int)
    return frame


class FitResult:
    """A fitted response surface (see the module docstring).

    Attributes
    ----------
    model: the :class:`rsm.ResponseModel` (coded coefficients, coded covariance,
        statistics, provenance).
    anova: DataFrame with rows ``Block``, ``Model``, one per term, ``Residual``,
        ``Lack of Fit``, ``Pure Error``, ``Cor Total`` and columns SS, df, MS, F, p, note.
    stats: dict of Design-Expert fit statistics (``std_dev``, ``mean``, ``cv_percent``,
        ``r2``, ``adj_r2``, ``pred_r2``, ``press``, ``adeq_precision``).
    steps: DataFrame of the selection history (step, action, term, p, criterion), built on
        first access (like ``diagnostics``).
    aliased: dict of removed (non-estimable) terms and their aliases.

    Examples
    --------
    >>> import pandas as pd, rsm
    >>> data = pd.read_csv(rsm.datasets.path("chemreact"))
    >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
    ...                               rsm.Factor("Temp", 170, 180, "degF")], block="Block",
    ...               select="backward")
    >>> res.terms
    ['Intercept', 'Time', 'Temp', 'Time^2', 'Temp^2']
    >>> list(res.steps["term"])
    ['Time*Temp']
    >>> res.predict(pd.DataFrame({"Time": [85.0], "Temp": [175.0]})).round(4).tolist()
    [81.8667]
    """

    def __init__(
        self, model: ResponseModel, anova: pd.DataFrame, stats: dict, coef_table: pd.DataFrame,
        steps: pd.DataFrame | Sequence[Mapping], aliased: Mapping, data: FitData | None = None,
        space: ModelSpace | None = None, diagnostics: pd.DataFrame | None = None,
    ):
        self.model = model
        self.anova = anova
        self.stats = stats
        self._coef_table = coef_table
        self._steps = steps
        self.aliased = dict(aliased)
        self._data = data
        self._space = space
        self._diagnostics = diagnostics

    @property
    def steps(self) -> pd.DataFrame:
        """The selection history indexed by ``step``: action, term, p, criterion."""
        if not isinstance(self._steps, pd.DataFrame):
            self._steps = steps_frame(self._steps)
        return self._steps

    @property
    def terms(self) -> list[str]:
        """Kept term labels, ``Intercept`` first."""
        return list(self.model.terms)

    @property
    def response(self) -> str:
        """Response column name."""
        return self.model.response

    @property
    def residual_df(self) -> int:
        """Residual degrees of freedom of the fit."""
        return int(self._fit_statistic("residual_df"))

    @property
    def sigma(self) -> float:
        """σ̂, the residual standard deviation on the transformed scale."""
        return float(self._fit_statistic("sigma"))

    def _fit_statistic(self, key: str):
        try:
            return self.model.statistics[key]
        except KeyError:
            raise RsmError(
                f"the model of {self.response!r} does not record {key!r} (not written by "
                "rsm.fit); intervals and standard errors are not available"
            ) from None

    @property
    def hierarchy_terms(self) -> list[str]:
        """Terms kept only because hierarchy needs them."""
        return list(self.model.statistics.get("hierarchy_terms", []))

    # ----------------------------------------------------------------- coefficients
    def coefficients(self, coded: bool = True) -> pd.Series:
        """Coefficients, ``Intercept`` first (coded factors, or actual units exactly converted)."""
        coeffs = self.model.coefficients_coded if coded else self.model.coefficients_actual
        if coeffs is None:
            raise RsmError(
                f"the model of {self.response!r} carries actual-unit coefficients only "
                "(e.g. a published model); use coded=False"
            )
        return pd.Series(dict(coeffs), name="coefficient", dtype=float)

    def coefficient_table(self, coded: bool = True, level: float = 0.95) -> pd.DataFrame:
        """Estimate, standard error, t, p, CI and VIF (coded); estimate, SE and CI (actual).

        In coded form the block effects (sum to zero over blocks) follow the
        intercept. In actual units the standard errors come from the exact
        linear map coded → actual applied to the coded covariance.

        Examples
        --------
        >>> import rsm
        >>> data = rsm.datasets.load("montgomery_11_2")
        >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
        ...                               rsm.Factor("Temp", 170, 180, "degF")])
        >>> table = res.coefficient_table()
        >>> list(table.columns)
        ['coef', 'std_error', 'df', 't', 'p', 'ci_low', 'ci_high', 'vif']
        >>> table.loc["Time", ["coef", "std_error"]].round(4).tolist()  # Montgomery Ex. 11.2
        [0.995, 0.094]
        """
        if coded:
            table = self._coef_table.copy()
            if level != 0.95:
                half = scipy.special.stdtrit(self.residual_df, (1 + level) / 2) * table["std_error"]
                table["ci_low"], table["ci_high"] = table["coef"] - half, table["coef"] + half
            return table
        actual = self.coefficients(coded=False)
        out = pd.DataFrame({"coef": actual})
        if self.model.covariance_coded is not None:
            T = self._coded_to_actual_map(list(actual.index))
            cov = T @ np.asarray(self.model.covariance_coded) @ T.T
            out["std_error"] = np.sqrt(np.diag(cov))
            half = scipy.special.stdtrit(self.residual_df, (1 + level) / 2) * out["std_error"]
            out["ci_low"], out["ci_high"] = out["coef"] - half, out["coef"] + half
        return out

    def _coded_to_actual_map(self, actual_labels: list[str]) -> np.ndarray:
        m = self.model
        T = np.zeros((len(actual_labels), len(m.terms)))
        for j, term in enumerate(m.terms):
            unit = ResponseModel(factors=m.factors, response=m.response, terms=m.terms,
                                 coefficients_coded={t: float(t == term) for t in m.terms})
            for lbl, c in unit.coefficients_actual.items():
                T[actual_labels.index(lbl), j] = c
        return T

    def equation(self, coded: bool = True, digits: int = 6, style: str = "name") -> str:
        """The final equation in the transformed response, Design-Expert style.

        One line per term (``+0.9325 * Time``); ``coded=False`` gives it in
        actual units. ``style="letter"`` writes coded terms as Design-Expert's
        letters (``A``, ``AB``, ``A²``). Full precision lives in :meth:`coefficients`.

        Examples
        --------
        >>> import rsm
        >>> data = rsm.datasets.load("montgomery_11_2")
        >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
        ...                               rsm.Factor("Temp", 170, 180, "degF")])
        >>> print(res.equation(digits=4, style="letter"))  # Montgomery (2017), Ex. 11.2
        Yield =
          +79.94
          +0.995 * A
          +0.5152 * B
          +0.25 * AB
          -1.376 * A²
          -1.001 * B²
        """
        if style not in ("name", "letter"):
            raise RsmError(f"style must be 'name' or 'letter', not {style!r}")
        names = self.model.factor_names
        lhs = self.model.transform.label(self.response)
        lines = [f"{lhs} ="]
        for label, c in self.coefficients(coded).items():
            num = f"{c:+.{digits}g}"
            if style == "letter":
                label = term_label(parse_term(label, names), names, style="letter")
            lines.append(f"  {num}" if label == "Intercept" else f"  {num} * {label}")
        return "\n".join(lines)

    # ------------------------------------------------------------------ prediction
    def predict(
        self, frame: pd.DataFrame | Mapping[str, ArrayLike] | ArrayLike,
        interval: str | None = None, level: float = 0.95,
    ) -> np.ndarray | pd.DataFrame:
        """Back-transformed predictions at actual factor values (blocks averaged out).

        ``interval=None`` returns an array; ``"confidence"`` or ``"prediction"``
        a DataFrame with ``prediction``, ``lower``, ``upper`` (the bounds are
        computed on the fitted scale and back-transformed).

        Examples
        --------
        >>> import rsm
        >>> data = rsm.datasets.load("montgomery_11_2")
        >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
        ...                               rsm.Factor("Temp", 170, 180, "degF")])
        >>> res.predict({"Time": [85.0], "Temp": [175.0]}).round(2).tolist()
        [79.94]
        >>> res.predict(data.head(1), interval="prediction").round(3)
           prediction   lower   upper
        0      76.302  75.501  77.104
        """
        point = self.model.predict(frame)
        warn_outside(self.fitted_box(), self.model.frame_to_array(frame))
        if interval is None:
            return point
        if interval not in ("confidence", "prediction"):
            raise RsmError(f"interval must be None, 'confidence' or 'prediction', not {interval!r}")
        x = self.model.frame_to_array(frame)
        var = mean_variance(self.model, x)
        if interval == "prediction":
            var = var + self.sigma**2
        lower, upper = back_transformed(self.model, self.model.linear_predictor(frame),
                                        t_quantile(self.model, level) * np.sqrt(var))
        return pd.DataFrame({"prediction": point, "lower": lower, "upper": upper})

    # ------------------------------------------------- surface analysis (rsm.fit.canonical)
    def design_region(self) -> tuple[np.ndarray, np.ndarray]:
        """Coded box the runs span (per factor min/max, at least ±1; a loaded model takes the
        runs' range from ``statistics["fitted_range"]``, see :meth:`fitted_box`)."""
        if self._data is not None:
            coded = self._data.coded
            return np.minimum(coded.min(axis=0), -1.0), np.maximum(coded.max(axis=0), 1.0)
        box = self.fitted_box()
        low, high = (np.array([f.to_coded(box[f.name][i]) for f in self.model.factors])
                     for i in (0, 1))
        return low, high

    def canonical(self, threshold: float | None = None) -> canon.CanonicalAnalysis:
        """Canonical analysis of a second-order fit (:func:`rsm.fit.canonical.canonical`)."""
        return canon.canonical(self.model, self.design_region(), threshold)

    def ridge(self, dist: Sequence[float] | None = None,
              descent: bool = False) -> canon.SurfacePath:
        """Ridge analysis of a second-order fit: the best point on spheres of radius ``dist``."""
        if not canon.surface_parts(self.model)[2].any():
            raise RsmError("ridge analysis needs a second-order fit (squares or interactions); "
                           "use steepest() for a first-order fit")
        return canon.ridge_path(self.model, dist, descent)

    def steepest(self, dist: Sequence[float] | None = None,
                 descent: bool = False) -> canon.SurfacePath:
        """Path of steepest ascent (descent): straight for a first-order fit, ridge analysis
        for a second-order one (as R rsm's ``steepest``)."""
        return canon.ridge_path(self.model, dist, descent)

    def confirm(self, point: Mapping[str, float], n: int = 1, level: float = 0.95,
                proportion: float = 0.99, confidence: float | None = None,
                observed: Sequence[float] | None = None,
                method: str = "wallis") -> Confirmation:
        """Prediction interval for the mean of ``n`` confirmation runs and a tolerance interval
        (:func:`rsm.fit.confirm.confirm`)."""
        return confirm(self.model, point, n=n, level=level, proportion=proportion,
                       confidence=confidence, observed=observed, method=method)

    def fitted_box(self) -> dict[str, tuple[float, float]]:
        """Per factor, the range the model was fitted over (actual units).

        The coded −1..+1 box (low..high), widened to the runs (a CCD's axial
        points; a saved model keeps their range as ``statistics["fitted_range"]``);
        predicting outside it is extrapolation.
        """
        box = {f.name: (f.low, f.high) for f in self.model.factors}
        runs = self.model.statistics.get("fitted_range", {})
        for name, (lo, hi) in box.items():
            r_lo, r_hi = runs.get(name, (lo, hi))
            box[name] = (min(lo, float(r_lo)), max(hi, float(r_hi)))
        return box

    # ------------------------------------------------------------- needs the data
    def _require_data(self, what: str) -> FitData:
        if self._data is None:
            raise RsmError(
                f"{what} needs the runs, which a saved model does not carry; refit with rsm.fit"
            )
        return self._data

    @property
    def diagnostics(self) -> pd.DataFrame:
        """Per-run leverage, studentized residuals, Cook's D, DFFITS, DFBETAS (fitted scale)."""
        if self._diagnostics is None:
            self._require_data("diagnostics")
            self._diagnostics = run_diagnostics(self._space.X, self._data.z, self._space.labels)
        return self._diagnostics

    @property
    def has_data(self) -> bool:
        """True for a fresh fit; False for a result loaded from a model file."""
        return self._data is not None

    @property
    def data(self) -> FitData:
        """The validated runs the model was fitted on."""
        return self._require_data("data")

    def fit_summary(self) -> pd.DataFrame:
        """Sequential comparison mean → linear → 2FI → quadratic → cubic on these runs."""
        data = self._require_data("fit_summary()")
        return sequential_summary(data, self.stats.get("pred_r2_base", "model"))

    # ------------------------------------------------------------------- storage
    def save(self, path: str | os.PathLike, force: bool = False) -> Path:
        """Write the model JSON (``drillrsm.model/1``); refuses to overwrite unless ``force``."""
        return self.model.save(path, force=force)

    @classmethod
    def from_model(cls, model: ResponseModel) -> FitResult:
        """A result from a model file's content (tables from its ``statistics``)."""
        s = model.statistics
        return cls(
            model=model,
            anova=from_records(s.get("anova", []), "source"),
            stats=dict(s.get("fit_statistics", {})),
            coef_table=from_records(s.get("coefficient_table", []), "term"),
            steps=from_records(s.get("steps", []), "step", columns=STEP_COLUMNS),
            aliased=s.get("aliased", {}),
        )

    # ------------------------------------------------------------------ printing
    def __repr__(self) -> str:
        return f"<FitResult {self.response}: {len(self.terms)} terms, R² {self.stats.get('r2')}>"

    def __str__(self) -> str:
        return format_result(self)


def warn_outside(box: Mapping[str, tuple[float, float]], x: np.ndarray) -> None:
    """Warn (UserWarning) when a point of ``x`` (columns in ``box`` order) lies outside ``box``.

    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warn_outside({"tau": (0.0, 10.0)}, np.array([[5.0], [12.0]]))
    >>> str(w[0].message).split(": ")[1]
    'tau = 12 (range 0 to 10)'
    """
    lo, hi = (np.array([b[i] for b in box.values()]) for i in (0, 1))
    span = np.maximum(hi - lo, 1e-300)
    outside = (x < lo - 1e-9 * span) | (x > hi + 1e-9 * span)
    rows = np.flatnonzero(outside.any(axis=1))
    if rows.size:
        first = x[rows[0]]
        where = ", ".join(f"{n} = {first[j]:g} (range {lo[j]:g} to {hi[j]:g})"
                          for j, n in enumerate(box) if outside[rows[0], j])
        warnings.warn(f"{rows.size} of {len(x)} prediction point(s) lie outside the fitted "
                      f"range (extrapolation): {where}", UserWarning, stacklevel=3)


def format_number(v) -> str:
    """A table number as Design-Expert prints it: 6 significant digits, tiny ones in e-notation.

    >>> format_number(28.24779), format_number(3), format_number(None), format_number(2.5e-6)
    ('28.2478', '3', '', '2.5000e-06')
    """
    return cell_text(v, number=lambda x: f"{x:.6g}" if abs(x) >= 1e-4 or x == 0 else f"{x:.4e}")


def format_p(p) -> str:
    """A p-value as Design-Expert prints it: 4 decimals, ``< 0.0001`` below that.

    >>> format_p(1.2e-9), format_p(0.10221), format_p(float("nan"))
    ('< 0.0001', '0.1022', '')
    """
    return cell_text(p, number=lambda x: "< 0.0001" if x < 1e-4 else f"{x:.4f}")


#: Column headers of :func:`anova_display`, Design-Expert's.
ANOVA_HEADERS = {"SS": "Sum of Squares", "df": "df", "MS": "Mean Square", "F": "F-value",
                 "p": "p-value", "note": ""}


def anova_display(anova: pd.DataFrame) -> pd.DataFrame:
    """The ANOVA as the strings Design-Expert shows, with its notes.

    The Model row says "significant" or "not significant" (p < 0.05); Lack of
    Fit keeps its own note (Design-Expert warns at p < 0.10); term notes
    (e.g. "hierarchy") stay.
    """
    rows = {}
    for src, row in anova.iterrows():
        note = row.get("note", "") or ""
        if src == "Model" and not math.isnan(row["p"]):
            note = "significant" if row["p"] < 0.05 else "not significant"
        df = row["df"]
        rows[src] = [format_number(row["SS"]), "" if df != df else str(int(df)),
                     format_number(row["MS"]), format_number(row["F"]), format_p(row["p"]), note]
    return pd.DataFrame.from_dict(rows, orient="index", columns=list(ANOVA_HEADERS.values()))


def format_anova(anova: pd.DataFrame, title: str) -> str:
    """Design-Expert's ANOVA block as text."""
    lines = [title, f"{'Source':<22}{'Sum of Squares':>16}{'df':>5}{'Mean Square':>14}"
                    f"{'F-value':>12}{'p-value':>11}  "]
    nested = {"Lack of Fit", "Pure Error"}
    top = {"Block", "Model", "Residual", "Cor Total"}
    for src, (ss, df, ms, f, p, note) in anova_display(anova).iterrows():
        name = f"  {src}" if src in nested or src not in top else str(src)
        lines.append(f"{name:<22}{ss:>16}{df:>5}{ms:>14}{f:>12}{p:>11}  {note}".rstrip())
    return "\n".join(lines)


def stats_display(stats: Mapping) -> pd.DataFrame:
    """Design-Expert's "Fit Statistics" as a two-column table of labels and printed values."""
    return pd.DataFrame(
        {"value": {label: "undefined" if stats.get(key) is None else format_number(stats[key])
                   for key, label in STAT_LABELS}})


def format_stats(stats: Mapping) -> str:
    """Design-Expert's "Fit Statistics" block as text."""
    if not stats:
        return ""
    lines = ["Fit Statistics"]
    lines += [f"  {label:<16}{value:>14}" for label, value in stats_display(stats)["value"].items()]
    if stats.get("note"):
        lines.append(f"  Note: {stats['note']}")
    return "\n".join(lines)


def format_result(result: FitResult) -> str:
    """The printed result (``str(result)``): header, ANOVA, fit statistics, equations."""
    m = result.model
    sel = m.statistics.get("selection", {})
    shown = "none" if m.transform.is_identity else m.transform.label(m.response)
    head = [f"Response: {m.response}" + (f" [{m.response_unit}]" if m.response_unit else "")
            + f"   Transform: {shown}"]
    if isinstance(sel, str):  # a hand-written model file names its selection in words
        head.append(f"Selection: {sel}")
    elif sel:
        how = sel.get("select") or "no selection"
        alpha = {"backward": f"alpha out {sel.get('alpha_out')}, ",
                 "forward": f"alpha in {sel.get('alpha_in')}, ",
                 "stepwise": f"alpha in {sel.get('alpha_in')}, out {sel.get('alpha_out')}, "}
        head.append(f"Model space: {sel.get('model')}; selection: {how}"
                    + (f" ({alpha.get(how, '')}hierarchy {sel.get('hierarchy')})"
                       if sel.get("select") else ""))
    if result.aliased:
        head.append(f"Aliased terms removed before fitting: {', '.join(result.aliased)}")
    parts = ["\n".join(head)]
    if not result.anova.empty:
        parts.append(format_anova(result.anova, "ANOVA (Type III partial sum of squares)"))
    if result.hierarchy_terms:
        parts.append(f"Terms kept for hierarchy: {', '.join(result.hierarchy_terms)}")
    parts.append(format_stats(result.stats))
    parts.append(canon.summary_text(result.model, result.design_region()))
    if m.coefficients_coded is not None:
        parts.append("Final equation in terms of coded factors:\n" + result.equation(coded=True))
    parts.append("Final equation in terms of actual factors:\n" + result.equation(coded=False))
    return "\n\n".join(p for p in parts if p)
