"""Stage 4 of the case study: refit ζ from the responses and compare with the published Eq. 6.

The fit is the paper's procedure (Design-Expert 13): reduced cubic, backward
elimination at α_out = 0.1 with hierarchy enforced. The comparison answers
the issue's acceptance questions term by term:

* **kept terms** — a published term whose |t| is *large* must be kept. The
  paper does not print its t-values, so they come from our own virtual-lab data:
  the Eq. 6 term set fitted to the responses without selection
  (:func:`fit_published_terms`), and "large" is |t| ≥ :data:`LARGE_T`
  (two-sided p < 0.001 at any residual df above 10 — far beyond the
  α_out = 0.1 threshold, so such a term cannot be a marginal keep).
* **coefficients** (actual units, d_min in mm) within :data:`COEFFICIENT_TOLERANCE`
  of the published value, or a reason computed from this fit: the published
  value lies inside the refit's 95 % confidence interval (the difference is
  estimation noise), or the data resolve the coefficient only more coarsely
  than 10 % (2 standard errors > 10 % of it) and the deviation is within 3
  standard errors, or the term was dropped. Anything else is "UNEXPLAINED".
* **predictions** within :data:`PREDICTION_TOLERANCE_PP` percentage points of
  Eq. 6 over the box (a fixed 20,000-point uniform sample plus the box's corners).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from drillstring.casestudy.design import CASE_FACTORS
from drillstring.casestudy.published import zeta_eq6_mm

#: Response column of the responses table (ζ in percent, as Eq. 6 is written).
RESPONSE = "zeta_percent"
LARGE_T = 4.0
COEFFICIENT_TOLERANCE = 0.10
PREDICTION_TOLERANCE_PP = 0.5
BOX_SAMPLE_SEED = 7


def usable(responses: pd.DataFrame, column: str = RESPONSE,
           keep_suspect: bool = False) -> pd.DataFrame:
    """The runs a refit uses: a finite ``column`` and, where the table has quality states,
    state ``done`` (and ``suspect`` with ``keep_suspect``; :mod:`drillstring.cfd.quality`)."""
    good = responses[np.isfinite(pd.to_numeric(responses[column], errors="coerce"))]
    if "state" in good:
        good = good[good["state"].isin(("done", "suspect") if keep_suspect else ("done",))]
    return good


def fit_zeta(responses: pd.DataFrame, factors=CASE_FACTORS, transform=None,
             keep_suspect: bool = False):
    """Reduced cubic by backward elimination (α_out 0.1, hierarchy enforced), ζ in percent
    (optionally of a transformed ζ, e.g. ``rsm.Transform("ln")``), from the :func:`usable`
    runs."""
    import rsm

    return rsm.fit(usable(responses, keep_suspect=keep_suspect), RESPONSE, factors,
                   model="reduced-cubic", select="backward", alpha_out=0.1, hierarchy="enforce",
                   response_unit="%", transform=transform)


#: The measured damper of a lumped element standing for the unit (N·s/m): the response the
#: simulator's CFD damping model is fitted to (drillstring.cfd.units, zeta_convention).
DAMPER = "element_damper"


def fit_damper(responses: pd.DataFrame, factors=CASE_FACTORS, keep_suspect: bool = False):
    """ln of the element damper (N·s/m) as a reduced cubic, backward elimination: the model
    through which the CFD's damping enters the simulator as the damper it measured."""
    import rsm

    return rsm.fit(usable(responses, DAMPER, keep_suspect), DAMPER, factors,
                   model="reduced-cubic", select="backward", alpha_out=0.1, hierarchy="enforce",
                   response_unit="N·s/m", transform=rsm.Transform("ln"))


def fit_published_terms(responses: pd.DataFrame, factors=CASE_FACTORS, transform=None,
                        keep_suspect: bool = False):
    """The Eq. 6 term set fitted to the responses as is (no selection): its t-values."""
    import rsm

    terms = [t for t in zeta_eq6_mm().coefficients_actual if t != "Intercept"]
    return rsm.fit(usable(responses, keep_suspect=keep_suspect), RESPONSE, factors, model=terms,
                   response_unit="%", transform=transform)


def box_sample(n: int = 20_000, seed: int = BOX_SAMPLE_SEED) -> pd.DataFrame:
    """Uniform points in the case-study box plus its 32 corners (actual units)."""
    rng = np.random.default_rng(seed)
    cols = {f.name: rng.uniform(f.low, f.high, n) for f in CASE_FACTORS}
    corners = np.array(list(itertools.product(*[(f.low, f.high) for f in CASE_FACTORS])))
    frame = pd.DataFrame(cols)
    return pd.concat([frame, pd.DataFrame(corners, columns=list(cols))], ignore_index=True)


def prediction_gap(result) -> float:
    """Largest |ζ_refit − ζ_Eq.6| over :func:`box_sample`, percentage points."""
    box = box_sample()
    return float(np.max(np.abs(result.predict(box) - zeta_eq6_mm().predict(box))))


def _effect_range(label: str) -> float:
    """Largest minus smallest value of a monomial over the box corners (actual units)."""
    from rsm.terms import model_matrix, parse_term

    corners = np.array(list(itertools.product(*[(f.low, f.high) for f in CASE_FACTORS])))
    term = parse_term(label, [f.name for f in CASE_FACTORS])
    values = model_matrix(corners, [term])[:, 0]
    return float(values.max() - values.min())


def compare_with_published(result, published_fit) -> pd.DataFrame:
    """One row per term of Eq. 6 or of the refit: published vs refitted, with the verdict.

    ``result`` is the backward-elimination refit, ``published_fit`` the
    :func:`fit_published_terms` fit that supplies each published term's |t|.
    Columns: ``term``, ``published``, ``refit``, ``std_error``, ``ci_low``,
    ``ci_high``, ``rel_diff``, ``t`` (Eq. 6 terms fitted as is, coded), ``large_t``,
    ``in_published``, ``kept``, ``within_tolerance``, ``reason``.
    """
    published = dict(zeta_eq6_mm().coefficients_actual)
    actual = result.coefficient_table(coded=False)
    coded = published_fit.coefficient_table(coded=True)
    rows = []
    for term in list(published) + [t for t in actual.index if t not in published]:
        pub = published.get(term, 0.0)
        kept = term in actual.index
        est = float(actual.loc[term, "coef"]) if kept else 0.0
        se = float(actual.loc[term, "std_error"]) if kept else math.nan
        lo = float(actual.loc[term, "ci_low"]) if kept else math.nan
        hi = float(actual.loc[term, "ci_high"]) if kept else math.nan
        t = float(coded.loc[term, "t"]) if term in coded.index and term != "Intercept" \
            else math.nan
        rel = (est - pub) / abs(pub) if pub else math.nan
        within = bool(term in published and abs(rel) <= COEFFICIENT_TOLERANCE)
        effect = abs(pub) * (_effect_range(term) if term != "Intercept" else 0.0)
        resolution = 2 * se / abs(pub) if pub and kept else math.nan
        if term not in published:
            reason = "not in Eq. 6; kept by backward elimination (p ≤ 0.1 or hierarchy)"
        elif within:
            reason = ""
        elif not kept:
            reason = f"dropped by backward elimination; its effect over the box is {effect:.3g} pp"
        elif lo <= pub <= hi:
            reason = "published value inside the refit's 95 % confidence interval"
        elif resolution > COEFFICIENT_TOLERANCE and abs(est - pub) <= 3 * se:
            reason = (f"these data resolve it only to ±{100 * resolution:.3g} % (2 standard "
                      f"errors), wider than the {100 * COEFFICIENT_TOLERANCE:g} % band; the "
                      f"deviation is {abs(est - pub) / se:.2g} standard errors")
        else:
            reason = "UNEXPLAINED"
        rows.append({
            "term": term, "published": pub if term in published else math.nan, "refit": est,
            "std_error": se, "ci_low": lo, "ci_high": hi, "rel_diff": rel, "t": t,
            "large_t": bool(abs(t) >= LARGE_T) if not math.isnan(t) else False,
            "in_published": term in published, "kept": kept, "within_tolerance": within,
            "reason": reason,
        })
    return pd.DataFrame(rows)
