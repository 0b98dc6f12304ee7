"""Models shared by the codegen tests: random ones of every transform, the published two."""

from __future__ import annotations

import numpy as np

import rsm
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.terms import all_terms_up_to, intercept, term_label
from rsm.transform import Transform

#: One random model per transform kind (power with a fractional λ, so the
#: generic ``eta ** (1/λ)`` branch is covered too).
TRANSFORMS = (
    Transform("none", k=-0.3),
    Transform("sqrt", k=-0.2),
    Transform("ln", k=-0.7),
    Transform("log10", k=-0.1),
    Transform("inverse-sqrt", k=-0.4),
    Transform("inverse", k=-0.25),
    Transform("power", k=-0.5, lam=0.33),
)


def random_model(seed: int, transform: Transform) -> ResponseModel:
    """A random reduced cubic in 1–5 factors with coded coefficients.

    The intercept exceeds the sum of the other |coefficients|, so the linear
    predictor stays >= 0.5 over the box (every transform is defined there) and
    k < 0 makes ``y = g⁻¹(eta) − k`` a sum of positives: a relative error is
    then well defined (it is not at a root of the response).
    """
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 6))
    names = [f"x{i}" for i in range(k)]
    scale = 10.0 ** rng.uniform(-2, 3, k)
    low = rng.uniform(-2, 2, k) * scale
    high = low + rng.uniform(1, 3, k) * scale
    factors = tuple(Factor(n, lo, hi, "u") for n, lo, hi in zip(names, low, high))
    pool = [t for t in all_terms_up_to(k, 3) if any(t)]
    keep = [t for t in pool if rng.random() < 0.6] or pool[:1]
    beta = {term_label(t, names): float(rng.normal()) for t in keep}
    scale_eta = 0.5 if transform.kind != "ln" else 0.05
    beta = {lbl: scale_eta * b for lbl, b in beta.items()}
    beta["Intercept"] = sum(abs(b) for b in beta.values()) + 0.5
    terms = [term_label(intercept(k), names), *(term_label(t, names) for t in keep)]
    return ResponseModel(factors=factors, response="y", response_unit="u", terms=tuple(terms),
                         coefficients_coded=beta, transform=transform)


def published(name: str) -> ResponseModel:
    return ResponseModel.load(rsm.datasets.path(f"models/{name}"))


def box_points(model: ResponseModel, n: int, seed: int) -> np.ndarray:
    """``n`` uniform random points in the model's fitted box, shape (n, k)."""
    lo = np.array([f.low for f in model.factors])
    hi = np.array([f.high for f in model.factors])
    return np.random.default_rng(seed).uniform(lo, hi, (n, lo.size))
