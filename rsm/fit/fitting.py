"""``rsm.fit``: model space → alias check → OLS → selection → ANOVA → :class:`FitResult`."""

from __future__ import annotations

import datetime as _dt
import os
from collections.abc import Sequence

import numpy as np
import pandas as pd
import scipy.special

from rsm.errors import RsmError
from rsm.fit.anova import anova_table, fit_statistics
from rsm.fit.diagnostics import fitted_and_leverage
from rsm.fit.inputs import FitData, check_runs, prepare
from rsm.fit.modelspace import ModelSpace, build, candidate_terms
from rsm.fit.ols import LeastSquares
from rsm.fit.result import FitResult, records
from rsm.fit.selection import select_terms
from rsm.model import ResponseModel
from rsm.terms import term_label
from rsm.transform import Transform


def fit(
    data: pd.DataFrame,
    response: str,
    factors,
    model: str | Sequence[str] = "quadratic",
    select: str | None = None,
    alpha_out: float = 0.1,
    hierarchy: str = "enforce",
    block: str | None = None,
    transform: Transform | None = None,
    *,
    alpha_in: float = 0.1,
    pred_r2_base: str = "model",
    response_unit: str = "",
    max_coded: float | None = None,
) -> FitResult:
    """Fit a response surface the way Design-Expert does.

    Parameters
    ----------
    data:
        Runs in actual units, one column per factor and the response.
    response:
        Response column.
    factors:
        List of :class:`rsm.Factor` (their low/high define the coding) or a
        design (its factors, and its axial distance as the range check).
    model:
        ``"mean"``, ``"linear"``, ``"2fi"``, ``"quadratic"``, ``"cubic"``,
        ``"reduced-cubic"`` (cubic minus what the runs cannot estimate) or a
        list of term labels (``["tau", "dmin*tau^2"]``).
    select:
        None, ``"backward"``, ``"forward"``, ``"stepwise"`` (by p-value with
        ``alpha_in``/``alpha_out``) or ``"aicc"``/``"bic"`` (backward).
    hierarchy:
        ``"enforce"``, ``"restore"`` or ``"none"`` (see :mod:`rsm.fit.selection`).
    block:
        Block column: block SS is removed first, pure error is within blocks.
    transform:
        :class:`rsm.Transform` of the response (fitted scale).
    pred_r2_base:
        ``"model"`` (PRESS over SS_model + SS_residual) or ``"total"`` (older
        Design-Expert: over the corrected total).
    response_unit:
        Unit of the response, carried into the model file.
    max_coded:
        Largest |coded| factor value accepted (default: the design's alpha, or 2).

    Examples
    --------
    >>> import rsm
    >>> data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    >>> res = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
    ...                               rsm.Factor("Temp", 170, 180, "degF")])
    >>> a = res.anova
    >>> float(round(a.loc["Model", "SS"], 2)), float(round(a.loc["Lack of Fit", "p"], 4))
    (28.25, 0.2897)
    """
    fd = prepare(data, response, factors, block=block, transform=transform, max_coded=max_coded)
    if pred_r2_base not in ("model", "total"):
        raise RsmError(f"pred_r2_base must be 'model' or 'total', not {pred_r2_base!r}")
    blocks = fd.block_matrix()
    if not (isinstance(model, str) and model.lower() == "reduced-cubic"):
        wanted = candidate_terms(model, fd.names)
        check_runs(fd.n, len(wanted) + blocks.shape[1], [term_label(t, fd.names) for t in wanted])
    space = build(fd.coded, blocks, fd.names, model)
    check_runs(fd.n, space.X.shape[1], space.labels)
    sel = select_terms(space, fd.z, select, alpha_in=alpha_in, alpha_out=alpha_out,
                       hierarchy=hierarchy)
    final = space.subset(sel.keep)
    ls = LeastSquares.fit(final.X, fd.z)
    hier = [space.term_labels[i] for i in sel.hierarchy]
    table = anova_table(final, ls, fd, {t: "hierarchy" for t in hier})
    # the per-run diagnostics table is built on first use of FitResult.diagnostics
    fitted, leverage = fitted_and_leverage(final.X, fd.z)
    stats = fit_statistics(table, fd.z, fitted, leverage, ls.p, pred_r2_base)
    sigma2 = ls.sse / ls.df_resid
    cov = ls.cov_unscaled() * sigma2
    coef_table = _coefficient_table(final, ls, cov, fd)
    poly = [0, *range(1 + final.n_block, ls.p)]
    beta = ls.beta
    steps = pd.DataFrame(sel.steps, columns=["step", "action", "term", "p", "criterion"])
    steps = steps.set_index("step")
    statistics = {
        "residual_df": ls.df_resid,
        "sigma": float(np.sqrt(sigma2)),
        "n_runs": fd.n,
        "fit_statistics": stats,
        "anova": records(table, "source"),
        "coefficient_table": records(coef_table, "term"),
        "steps": sel.steps,
        "aliased": space.aliased,
        "hierarchy_terms": hier,
        "blocks": None if block is None else {
            "column": block, "levels": [str(v) for v in fd.block_levels],
            "coding": "sum-to-zero (the intercept is the average over blocks)",
        },
        "selection": {"model": model if isinstance(model, str) else list(model),
                      "select": select, "alpha_in": alpha_in, "alpha_out": alpha_out,
                      "hierarchy": hierarchy},
    }
    rm = ResponseModel(
        factors=fd.factors, response=response, terms=tuple(final.term_labels),
        coefficients_coded={
            t: float(beta[j]) for t, j in zip(final.term_labels, poly, strict=True)
        },
        transform=fd.transform, response_unit=response_unit,
        covariance_coded=tuple(tuple(float(v) for v in row) for row in cov[np.ix_(poly, poly)]),
        statistics=statistics, provenance=_provenance(fd),
    )
    return FitResult(model=rm, anova=table, stats=stats, coef_table=coef_table, steps=steps,
                     aliased=space.aliased, data=fd, space=final)


def _coefficient_table(space: ModelSpace, ls: LeastSquares, cov: np.ndarray,
                       fd: FitData) -> pd.DataFrame:
    beta = ls.beta
    se = np.sqrt(np.diag(cov))
    t_crit = scipy.special.stdtrit(ls.df_resid, 0.975)
    labels = space.term_labels
    X = space.X
    unscaled = ls.cov_unscaled()
    rows: dict[str, list] = {}

    def row(b: float, s: float, vif: float) -> list:
        t = b / s if s > 0 else np.nan
        p = float(2 * scipy.special.stdtr(ls.df_resid, -abs(t))) if s > 0 else np.nan
        return [b, s, 1, t, p, b - t_crit * s, b + t_crit * s, vif]

    rows["Intercept"] = row(beta[0], se[0], np.nan)
    if space.n_block:
        nb = space.n_block
        idx = list(range(1, 1 + nb))
        for j, level in enumerate(fd.block_levels):
            c = np.zeros(ls.p)
            if j < nb:
                c[idx[j]] = 1.0
            else:
                c[idx] = -1.0
            se_b = float(np.sqrt(c @ cov @ c))
            rows[f"Block {level}"] = [float(c @ beta), se_b, 1] + [np.nan] * 5
    for k, label in enumerate(labels[1:], start=1):
        j = space.term_column(k)
        centred = X[:, j] - X[:, j].mean()
        rows[label] = row(beta[j], se[j], float(unscaled[j, j] * (centred @ centred)))
    return pd.DataFrame.from_dict(
        rows, orient="index",
        columns=["coef", "std_error", "df", "t", "p", "ci_low", "ci_high", "vif"],
    )


def _provenance(fd: FitData) -> dict:
    import rsm

    return {
        "software": "drillrsm",
        "version": rsm.__version__,
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "data_sha256": fd.data_hash,
        "n_runs": fd.n,
        "method": "ordinary least squares (QR); Type III ANOVA; coded factors",
    }


def load_model(path: str | os.PathLike) -> FitResult:
    """Restore a :class:`FitResult` from a model JSON written by :meth:`FitResult.save`.

    Predictions are identical to the last bit; the tables print as before.
    Diagnostics and the fit summary need the runs and are not available.

    Examples
    --------
    >>> import rsm
    >>> eq7 = rsm.load_model(rsm.datasets.path("models/drag_eq7"))
    >>> eq7.equation(coded=False).splitlines()[0]
    '1/sqrt(F_axial + 6) ='
    """
    return FitResult.from_model(ResponseModel.load(path))
