"""``rsm.optimize``: multi-start search for the settings of greatest overall desirability.

The search runs in coded units over the free factors (those not held by an ``equal``
goal). Each start — the centre and the best mutually distinct points of a seeded random
screen of the region — is improved by Nelder–Mead (scipy), derivative-free as the
desirability has kinks at every limit and target, and restarted once from where it stopped.
Where ``D = 0`` the search minimises how far the predictions lie outside their limits
instead, so starts in a hopeless corner still walk towards the feasible region. The box is
kept by Nelder–Mead's bounds; the sphere by projecting a point outside it onto the sphere
(plus a penalty on the excess).
Solutions closer than :data:`DISTINCT` (coded, max-norm) to a better one are duplicates.

Examples
--------
>>> import rsm
>>> from rsm.optimization import Goal
>>> fs = (rsm.Factor("x", -1, 1),)
>>> m = rsm.ResponseModel(factors=fs, response="y", terms=("Intercept", "x", "x^2"),
...                       coefficients_coded={"Intercept": 1.0, "x": 1.0, "x^2": -1.0})
>>> res = rsm.optimize([m], [Goal("y", "maximize", 0, 1.25)], seed=1)
>>> res.solutions.loc[1, ["x", "y", "desirability"]].round(4).tolist()
[0.5, 1.25, 1.0]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import scipy.optimize

from rsm.errors import RsmError
from rsm.factors import Factor, to_actual
from rsm.model import ResponseModel
from rsm.optimization.goals import Goal, overall
from rsm.optimization.result import OptimizationResult

#: Two solutions whose coded settings differ by less than this (max-norm) are the same.
DISTINCT = 0.02
#: Coded distance below which a solution is put on the bound it stopped next to.
SNAP = 1e-9
#: Largest number of starts accepted (each is a few hundred model evaluations).
MAX_STARTS = 1000
#: Random points screened per start; the local searches start from the best distinct ones.
SCREEN = 100


def _models(fits: Sequence) -> list[ResponseModel]:
    if isinstance(fits, ResponseModel) or hasattr(fits, "model"):
        fits = [fits]
    models = [getattr(f, "model", f) for f in fits]
    if not models or not all(isinstance(m, ResponseModel) for m in models):
        raise RsmError("optimize needs fits (rsm.FitResult) or rsm.ResponseModel objects")
    names = [m.response for m in models]
    if len(set(names)) != len(names):
        raise RsmError(f"two models predict the same response {names}; give each once")
    first = set(models[0].factor_names)
    for m in models[1:]:
        if set(m.factor_names) != first:
            raise RsmError(f"the models do not share their factors: {models[0].response!r} has "
                           f"{sorted(first)}, {m.response!r} has {sorted(m.factor_names)}")
    return models


def observed_range(model: ResponseModel) -> tuple[float, float] | None:
    """The response's observed [min, max] recorded by the fit (``statistics["response_range"]``),
    or None for a model without it (written by hand, or by an older drillrsm)."""
    rng = model.statistics.get("response_range")
    if rng is None:
        return None
    try:
        low, high = float(rng[0]), float(rng[1])
    except (TypeError, ValueError, IndexError, KeyError) as exc:
        raise RsmError(f"the model of {model.response!r}: statistics.response_range must be "
                       f"[min, max], not {rng!r}") from exc
    if not (np.isfinite(low) and np.isfinite(high) and low < high):
        return None  # a constant response: no range to scale a goal by
    return low, high


class Predictor:
    """A model's back-transformed prediction at actual settings, for the many one-point
    evaluations of a local search: the monomials are one vectorised power-and-product over
    the parsed exponents, several times cheaper per call than
    :func:`rsm.terms.model_matrix`'s loop over terms, and agree with
    :meth:`ResponseModel.predict` to rounding (tests/rsm/optimization/test_optimize.py checks it).
    """

    def __init__(self, model: ResponseModel, names: Sequence[str]):
        self.columns = [list(names).index(n) for n in model.factor_names]
        coded = model.coefficients_coded is not None
        terms = model.term_tuples if coded else model.actual_term_tuples
        coeffs = model.coefficients_coded if coded else model.coefficients_actual
        self.exponents = np.array(terms, dtype=float)
        self.beta = np.array(list(coeffs.values()))
        self.centre = np.array([f.center for f in model.factors]) if coded else 0.0
        self.scale = np.array([f.half_range for f in model.factors]) if coded else 1.0
        self.inverse = model.transform.inverse

    def __call__(self, actual: np.ndarray) -> np.ndarray:
        x = (actual[:, self.columns] - self.centre) / self.scale
        basis = np.prod(x[:, None, :] ** self.exponents[None, :, :], axis=2)
        return self.inverse(basis @ self.beta)


@dataclass
class Problem:
    """The models, factors, goals and region of one optimisation (coded search space)."""

    models: list[ResponseModel]
    factors: tuple[Factor, ...]
    goals: list[Goal]
    low: np.ndarray
    high: np.ndarray
    radius: float | None
    fixed: dict[int, float]

    def __post_init__(self) -> None:
        names = [f.name for f in self.factors]
        self.predictors = [Predictor(m, names) for m in self.models]

    @property
    def free(self) -> list[int]:
        """Indices of the searched factors."""
        return [i for i in range(len(self.factors)) if i not in self.fixed]

    def full(self, z: np.ndarray) -> np.ndarray:
        """Coded points (n, k) from free coordinates (n, n_free)."""
        z = np.atleast_2d(z)
        x = np.empty((len(z), len(self.factors)))
        x[:, self.free] = z
        for i, v in self.fixed.items():
            x[:, i] = v
        return x

    def evaluate(self, coded: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Predictions (n, responses), individual d (n, goals) and D (n) at coded points."""
        actual = to_actual(self.factors, coded)
        preds = np.column_stack([p(actual) for p in self.predictors])
        d = np.column_stack([g.desirability(self._values(g, actual, preds)) for g in self.goals])
        return preds, d, overall(self.goals, d)

    def _values(self, goal: Goal, actual: np.ndarray, preds: np.ndarray) -> np.ndarray:
        responses = [m.response for m in self.models]
        if goal.name in responses:
            return preds[:, responses.index(goal.name)]
        return actual[:, [f.name for f in self.factors].index(goal.name)]

    def objective(self, z: np.ndarray) -> float:
        """−D where D > 0, else the summed shortfall (≥ 0): minimised by the search."""
        excess = 0.0
        if self.radius is not None:
            z, excess = self.project(z)
        x = self.full(z)
        preds, d, D = self.evaluate(x)
        if D[0] > 0:
            return -float(D[0]) + excess
        actual = to_actual(self.factors, x)
        short = sum(float(g.shortfall(self._values(g, actual, preds))[0]) for g in self.goals)
        return short + excess + 1e-12

    def project(self, z: np.ndarray) -> tuple[np.ndarray, float]:
        """Free coordinates pulled onto the sphere (held factors stay put) and the excess."""
        room = self.room()
        norm = float(np.linalg.norm(z))
        if norm <= room:
            return z, 0.0
        return z * (room / norm), norm - room

    def room(self) -> float:
        """Radius left to the free factors inside the sphere, given the held ones."""
        held = sum(v * v for v in self.fixed.values())
        return float(np.sqrt(max(self.radius**2 - held, 0.0)))

    def starts(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` starting points (free coordinates): the best, mutually distinct points of a
        random screen of the region (:data:`SCREEN` per start), the centre among them."""
        lo, hi = self.low[self.free], self.high[self.free]
        m = SCREEN * n
        if self.radius is None:
            pts = rng.uniform(lo, hi, size=(m, len(lo)))
        else:
            room = self.room()
            u = rng.normal(size=(m, len(lo)))
            u /= np.linalg.norm(u, axis=1, keepdims=True)
            pts = u * room * rng.uniform(size=(m, 1)) ** (1 / len(lo))
        pts = np.vstack([np.clip(np.zeros(len(lo)), lo, hi), pts])
        preds, d, D = self.evaluate(self.full(pts))
        actual = to_actual(self.factors, self.full(pts))
        short = sum(g.shortfall(self._values(g, actual, preds)) for g in self.goals)
        score = np.where(D > 0, -D, short)
        chosen: list[int] = [0]
        spread = 0.1 * float(np.max(hi - lo))
        for i in np.argsort(score, kind="stable"):
            if len(chosen) == n:
                break
            if all(np.max(np.abs(pts[i] - pts[j])) > spread for j in chosen):
                chosen.append(int(i))
        return pts[chosen]

def _region(region, factors, radius) -> tuple[np.ndarray, np.ndarray, float | None]:
    k = len(factors)
    if isinstance(region, str):
        if region == "cube":
            return np.full(k, -1.0), np.full(k, 1.0), None
        if region == "sphere":
            r = 1.0 if radius is None else float(radius)
            if not r > 0:
                raise RsmError(f"radius must be > 0 (coded units), not {radius!r}")
            return np.full(k, -r), np.full(k, r), r
        raise RsmError(f"region must be 'cube', 'sphere' or a mapping of factor bounds, not "
                       f"{region!r}")
    if not isinstance(region, Mapping):
        raise RsmError("region must be 'cube', 'sphere' or {factor: (low, high)} in actual units")
    names = [f.name for f in factors]
    unknown = sorted(set(region) - set(names))
    if unknown:
        raise RsmError(f"region names unknown factor(s) {unknown}; the factors are {names}")
    low, high = np.full(k, -1.0), np.full(k, 1.0)
    for name, (a, b) in region.items():
        f = factors[names.index(name)]
        if not float(a) < float(b):
            raise RsmError(f"region for {name!r}: low {a} must be below high {b}")
        low[names.index(name)], high[names.index(name)] = f.to_coded(a), f.to_coded(b)
    return low, high, None


def optimize(
    fits: Sequence,
    goals: Sequence[Goal | str] | Mapping[str, Goal | str],
    region: str | Mapping[str, tuple[float, float]] = "cube",
    starts: int = 12,
    seed: int | None = 0,
    radius: float | None = None,
    n_solutions: int = 10,
) -> OptimizationResult:
    """Settings that maximise the overall desirability of several fitted responses.

    Parameters
    ----------
    fits:
        :class:`rsm.FitResult` or :class:`rsm.ResponseModel` objects sharing their factors.
    goals:
        :class:`Goal` objects or their CLI strings (``"zeta:maximize:2:8"``), for responses
        and factors; factors without a goal are ``in_range`` over the region. A response goal
        without limits takes the response's observed range, which the fit records in the
        model (``statistics["response_range"]``), as Design-Expert does.
    region:
        ``"cube"`` (every factor within its low/high, coded ±1), ``"sphere"`` (coded radius
        ``radius``, default 1) or ``{factor: (low, high)}`` in actual units.
    starts, seed:
        Number of local searches and the seed of the random screen they start from
        (``SCREEN × starts`` points; the best distinct ones, with the centre, are the
        starts). The same seed gives the same solutions; None draws one, which the result
        records (``result.seed``) and prints.
    n_solutions:
        Largest number of distinct solutions returned, best first.
    """
    models = _models(fits)
    factors = models[0].factors
    f_names = [f.name for f in factors]
    responses = [m.response for m in models]
    if isinstance(goals, Mapping):
        goals = [g if isinstance(g, Goal) else Goal.parse(f"{k}:{g}") for k, g in goals.items()]
    goals = [g if isinstance(g, Goal) else Goal.parse(g) for g in goals]
    if not goals:
        raise RsmError("give at least one goal, e.g. Goal('zeta', 'maximize', 2, 8)")
    names = [g.name for g in goals]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise RsmError(f"more than one goal for {dup}; give one goal per response or factor")
    low, high, r = _region(region, factors, radius)
    filled, fixed = [], {}
    for g in goals:
        if g.name in responses:
            if g.kind == "equal":
                raise RsmError(f"goal for response {g.name!r}: 'equal' holds a factor; use "
                               "target for a response")
            if g.kind != "none" and (g.lower is None or g.upper is None):
                rng_obs = observed_range(models[responses.index(g.name)])
                if rng_obs is None:
                    raise RsmError(f"goal for {g.name!r} needs LOW:HIGH limits, e.g. "
                                   f"'{g.name}:{g.kind}:LOW:HIGH': its model records no "
                                   "observed response range to default to (a model written "
                                   "by hand, or fitted by an older drillrsm)")
                g = g.with_limits(*rng_obs)
        elif g.name in f_names:
            i = f_names.index(g.name)
            f = factors[i]
            if g.kind == "equal":
                fixed[i] = float(f.to_coded(g.value))
            else:
                g = g.with_limits(float(f.to_actual(low[i])), float(f.to_actual(high[i])))
                if g.kind == "in_range":
                    low[i], high[i] = max(low[i], f.to_coded(g.lower)), min(high[i],
                                                                             f.to_coded(g.upper))
        else:
            raise RsmError(f"goal names {g.name!r}, which is neither a response "
                           f"({responses}) nor a factor ({f_names})")
        filled.append(g)
    if not any(g.counts for g in filled):
        raise RsmError("no goal to optimise: every goal is in_range, equal or none; give a "
                       "maximize, minimize or target goal")
    problem = Problem(models, factors, filled, low, high, r, fixed)
    if not problem.free:
        raise RsmError("every factor is held by an 'equal' goal; nothing to search")
    if r is not None and sum(v * v for v in fixed.values()) > r * r:
        raise RsmError(f"the held factor values lie outside the sphere of radius {r:g}")
    if not isinstance(starts, int) or not 1 <= starts <= MAX_STARTS:
        raise RsmError(f"starts must be a whole number 1 … {MAX_STARTS}, not {starts!r}")
    if seed is None:  # drawn, then stored and printed, so the solutions can be repeated
        seed = int(np.random.SeedSequence().entropy % (2**32))
    rng = np.random.default_rng(seed)
    bounds = None if r is not None else list(zip(low[problem.free], high[problem.free],
                                                 strict=True))
    found = [_local(problem, z0, bounds) for z0 in problem.starts(starts, rng)]
    return _ranked(problem, np.array(found), n_solutions, region, seed, starts)


def _local(problem: Problem, z0: np.ndarray, bounds) -> np.ndarray:
    """Nelder–Mead from ``z0``, restarted once from where it stopped (a fresh simplex)."""
    z = z0
    for _ in range(2):
        z = scipy.optimize.minimize(problem.objective, z, method="Nelder-Mead", bounds=bounds,
                                    options={"xatol": 1e-8, "fatol": 1e-12,
                                             "maxiter": 2000}).x
    if problem.radius is not None:
        z = problem.project(z)[0]
    return z


def _ranked(problem: Problem, found: np.ndarray, n_solutions: int, region, seed,
            starts: int) -> OptimizationResult:
    coded = problem.full(found)
    # a search stopping 1e-12 inside a bound means the bound (v = 1.004e-12 m/s is v = 0)
    for bound in (problem.low, problem.high):
        coded = np.where(np.abs(coded - bound) < SNAP, bound, coded)
    preds, d, D = problem.evaluate(coded)
    order = np.lexsort((np.arange(len(D)), -np.round(D, 12)))
    keep: list[int] = []
    for i in order:
        if all(np.max(np.abs(coded[i] - coded[j])) >= DISTINCT for j in keep):
            keep.append(i)
        if len(keep) == n_solutions:
            break
    actual = to_actual(problem.factors, coded[keep])
    table = pd.DataFrame(actual, columns=[f.name for f in problem.factors],
                         index=pd.RangeIndex(1, len(keep) + 1, name="solution"))
    for j, m in enumerate(problem.models):
        table[m.response] = preds[keep, j]
    for j, g in enumerate(problem.goals):
        if g.kind not in ("none", "equal"):
            table[f"d_{g.name}"] = d[keep, j]
    table["desirability"] = D[keep]
    return OptimizationResult(solutions=table, goals=problem.goals, models=problem.models,
                              factors=problem.factors, coded=coded[keep],
                              region=region if isinstance(region, str) else dict(region),
                              radius=problem.radius, seed=seed, starts=starts,
                              low=problem.low, high=problem.high, fixed=dict(problem.fixed))
