"""Uncertainty propagation: the damping and drag models are fits, so their predictions are too.

Each fitted :class:`rsm.ResponseModel` carries the covariance of its coded
coefficients (``covariance_coded``, σ²(XᵀX)⁻¹ from the fit). :func:`coefficient_samples`
draws coefficient vectors from that multivariate normal; :func:`bootstrap_samples`
refits the model's terms to residual-bootstrapped responses instead (it needs
the runs, so an :class:`rsm.FitResult`). :func:`propagate` simulates every
sample (at every grid point, through the sweep store, so it resumes like any
sweep) and :class:`UncertaintyResult` gives the metrics' distributions with
percentile intervals.

Examples
--------
>>> from rsm import Factor, ResponseModel
>>> m = ResponseModel(factors=(Factor("rho", 1000, 1500, "kg/m^3"),), response="zeta",
...                   terms=("Intercept", "rho"), coefficients_coded={"Intercept": 5.0, "rho": 1.0},
...                   covariance_coded=((0.04, 0.0), (0.0, 0.01)))
>>> draws = coefficient_samples(m, n=2000, seed=1)
>>> import numpy as np
>>> round(float(np.std([d.coefficients_coded["Intercept"] for d in draws])), 1)  # √0.04
0.2
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from drillstring.errors import SimulationError
from drillstring.sweeps.runner import (
    CONNECT_TIMEOUT,
    SweepResult,
    default_apply,
    plan_points,
    run_planned,
)
from rsm.model import ResponseModel

#: Store column naming which coefficient sample a point used.
SAMPLE = "sample"
METHODS = ("covariance", "bootstrap")


def _model_of(model: Any) -> ResponseModel:
    return model.model if hasattr(model, "model") else model


def _with_coefficients(model: ResponseModel, beta: np.ndarray, index: int, method: str):
    provenance = {**dict(model.provenance), "uncertainty_sample": index,
                  "uncertainty_method": method, "nominal_model_sha256": model.data_hash()}
    return dataclasses.replace(
        model, coefficients_coded=dict(zip(model.terms, (float(b) for b in beta))),
        coefficients_actual=None, covariance_coded=None, provenance=provenance)


def coefficient_samples(model: Any, n: int, seed: int = 0) -> list[ResponseModel]:
    """``n`` models with coded coefficients drawn from N(β, covariance_coded).

    ``model`` is an :class:`rsm.ResponseModel` or an :class:`rsm.FitResult`.
    """
    model = _model_of(model)
    if model.coefficients_coded is None or model.covariance_coded is None:
        raise SimulationError(
            f"model {model.response!r} has no coded coefficients with a covariance "
            "(published models do not); fit it with rsm.fit, or use method='bootstrap' on the "
            "FitResult"
        )
    beta = np.array(list(model.coefficients_coded.values()))
    cov = np.array(model.covariance_coded, dtype=float)
    if cov.shape != (beta.size, beta.size):
        raise SimulationError(
            f"model {model.response!r}: covariance_coded is {cov.shape}, expected "
            f"{(beta.size, beta.size)} for its {beta.size} terms"
        )
    draws = np.random.default_rng(seed).multivariate_normal(beta, cov, size=n, method="eigh")
    return [_with_coefficients(model, b, i, "covariance") for i, b in enumerate(draws)]


def bootstrap_samples(fit_result: Any, n: int, seed: int = 0) -> list[ResponseModel]:
    """``n`` refits of the model's terms to residual-bootstrapped responses.

    Residuals on the fitted (transformed) scale are resampled with replacement
    and added to the fitted values; each refit keeps the fitted term list (no
    selection), so the spread reflects the estimation noise of those terms.
    """
    import rsm

    data = getattr(fit_result, "data", None)
    if data is None or not hasattr(data, "z"):
        raise SimulationError(
            "bootstrap needs the runs of the fit: pass the rsm.FitResult returned by rsm.fit "
            "(a saved model has no runs; use method='covariance' for it)"
        )
    if data.block is not None:
        raise SimulationError("bootstrap of a blocked fit is not supported; use 'covariance'")
    model = fit_result.model
    frame = pd.DataFrame(data.actual, columns=list(data.names))
    fitted = model.linear_predictor(frame)
    residuals = data.z - fitted
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        z = fitted + rng.choice(residuals, size=residuals.size, replace=True)
        runs = frame.assign(**{data.response: model.transform.inverse(z)})
        refit = rsm.fit(runs, data.response, list(data.factors), model=list(model.terms),
                        transform=model.transform)
        beta = np.array([refit.model.coefficients_coded[t] for t in model.terms])
        out.append(_with_coefficients(model, beta, i, "bootstrap"))
    return out


def sample_models(model: Any, n: int, method: str = "covariance", seed: int = 0):
    """Dispatch to :func:`coefficient_samples` or :func:`bootstrap_samples`."""
    if method not in METHODS:
        raise SimulationError(f"uncertainty method {method!r} is unknown; use one of {METHODS}")
    if n < 2:
        raise SimulationError(f"uncertainty needs at least 2 samples for an interval, got {n}")
    sampler = coefficient_samples if method == "covariance" else bootstrap_samples
    return sampler(model, n, seed)


@dataclass(frozen=True)
class UncertaintyResult:
    """Metrics of every (grid point, coefficient sample); ``frame`` as in :class:`SweepResult`
    with a ``sample`` column. ``intervals()`` summarises them."""

    sweep: SweepResult
    level: float = 0.95

    @property
    def frame(self) -> pd.DataFrame:
        return self.sweep.frame

    @property
    def parameters(self) -> tuple[str, ...]:
        """The grid parameters (without ``sample``)."""
        return tuple(p for p in self.sweep.parameters if p != SAMPLE)

    @property
    def metrics(self) -> list[str]:
        return self.sweep.metrics

    def intervals(self, level: float | None = None) -> pd.DataFrame:
        """Per grid point and metric: n, mean, std, median and the central ``level`` interval.

        Columns: the grid parameters, ``metric``, ``n`` (succeeded samples),
        ``mean``, ``std``, ``median``, ``lower``, ``upper``, ``width`` (metric's units).
        """
        level = self.level if level is None else level
        if not 0 < level < 1:
            raise SimulationError(f"interval level must be in (0, 1), got {level}")
        ok = self.frame[self.frame["status"] == "ok"]
        groups = ok.groupby(list(self.parameters), sort=False) if self.parameters \
            else [((), ok)]
        rows = []
        for key, group in groups:
            key = key if isinstance(key, tuple) else (key,)
            for metric in self.metrics:
                x = group[metric].to_numpy(dtype=float)
                lower, upper = np.quantile(x, [(1 - level) / 2, (1 + level) / 2])
                rows.append({**dict(zip(self.parameters, key)), "metric": metric, "n": x.size,
                             "mean": x.mean(), "std": x.std(ddof=1), "median": np.median(x),
                             "lower": lower, "upper": upper, "width": upper - lower})
        return pd.DataFrame(rows)


def propagate(
    config: Any,
    models: Mapping[str, Any],
    n: int,
    *,
    store: str | os.PathLike,
    grid: Mapping[str, Sequence] | str | Sequence[str] | None = None,
    samples: Sequence[Mapping] | Mapping[str, Any] | None = None,
    points: Sequence[Mapping] | None = None,
    method: str = "covariance",
    seed: int = 0,
    level: float = 0.95,
    point: Callable | None = None,
    scheduler: Any = None,
    workers: int | None = None,
    resume: bool = True,
    force: bool = False,
    apply: Callable[[Any, Mapping[str, Any]], Any] | None = None,
    progress: bool = True,
    connect_timeout: float = CONNECT_TIMEOUT,
) -> UncertaintyResult:
    """Simulate ``n`` coefficient samples of each model at every grid point.

    Parameters
    ----------
    models:
        ``{override name: model}``, e.g. ``{"damping": zeta_fit, "drag": drag_fit}``;
        each value is an :class:`rsm.ResponseModel` or :class:`rsm.FitResult`. Sample
        ``i`` uses the ``i``-th draw of every model (independent draws).
    n, method, seed:
        Samples per model, ``"covariance"`` or ``"bootstrap"``, and the seed (the
        same seed gives the same draws, so a killed run resumes).
    level:
        Central interval level of :meth:`UncertaintyResult.intervals`.

    The other arguments are those of :func:`drillstring.sweeps`.
    """
    from drillstring.sweeps.points import check_window, default_point

    if not models:
        raise SimulationError("propagate needs at least one model, e.g. {'damping': fit}")
    draws = {name: sample_models(m, n, method, seed + i)
             for i, (name, m) in enumerate(sorted(models.items()))}
    apply = default_apply(config) if apply is None else apply
    grid_pts = plan_points(grid, samples, points)
    clash = {SAMPLE, *models} & set(grid_pts[0])
    if clash:
        raise SimulationError(f"parameter(s) {sorted(clash)} are set by the uncertainty samples")
    planned = [({**g, SAMPLE: i}, apply(config, {**g, **{k: d[i] for k, d in draws.items()}}))
               for g in grid_pts for i in range(n)]
    if point is None:
        check_window(planned)
    result = run_planned(planned, store=store, point=default_point() if point is None else point,
                         scheduler=scheduler, workers=workers, resume=resume, force=force,
                         progress=progress, connect_timeout=connect_timeout)
    return UncertaintyResult(result, level)
