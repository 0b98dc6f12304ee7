"""Design-Expert's "Fit Summary": the sequential comparison of model orders.

Mean → linear → 2FI → quadratic → cubic, each tested by its sequential
(Type I) SS against the residual of the larger model, with the lack-of-fit p,
adjusted and predicted R² of each order. An order with aliased terms is
marked "Aliased" (its estimable part is still tested); "Suggested" is the
highest non-aliased order whose added terms are significant (p < 0.05).

Examples
--------
>>> import numpy as np, pandas as pd
>>> from rsm.factors import Factor
>>> from rsm.fit.inputs import prepare
>>> x = np.tile([-1.0, 0.0, 1.0], 4)
>>> y = 3 + 2 * x + np.array([0.1, -0.1, 0.05, -0.05, 0.1, 0.0] * 2)
>>> data = prepare(pd.DataFrame({"A": x, "y": y}), "y", [Factor("A", -1, 1)])
>>> sequential_summary(data).loc["Linear", "remark"]
'Suggested'
"""

from __future__ import annotations

import math

import pandas as pd
import scipy.special

from rsm.fit.anova import anova_rows, fit_statistics
from rsm.fit.diagnostics import fitted_and_leverage
from rsm.fit.inputs import FitData
from rsm.fit.modelspace import build
from rsm.fit.ols import LeastSquares
from rsm.terms import model_terms, parse_term

ORDERS = (("Linear", "linear"), ("2FI", "2fi"), ("Quadratic", "quadratic"), ("Cubic", "cubic"))
COLUMNS = ["source", "SS", "df", "F", "p", "lof_p", "adj_r2", "pred_r2", "remark"]


def sequential_summary(data: FitData, pred_r2_base: str = "model") -> pd.DataFrame:
    """The fit-summary table, one row per model order (see the module docstring)."""
    z, n = data.z, data.n
    blocks = data.block_matrix()
    mean_space = build(data.coded, blocks, data.names, "mean", warn=False)
    base = LeastSquares.fit(mean_space.X, z)
    rows = {"Mean": ["Mean vs Total", n * float(z.mean()) ** 2, 1] + [math.nan] * 5 + [""]}
    if blocks.shape[1]:
        ss_b = float(((z - z.mean()) ** 2).sum()) - base.sse
        rows["Block"] = ["Block vs Mean", ss_b, blocks.shape[1]] + [math.nan] * 5 + [""]
    previous, prev_name = base, "Block" if blocks.shape[1] else "Mean"
    previous_terms = model_terms("mean", data.names)
    for name, key in ORDERS:
        space = build(data.coded, blocks, data.names, key, warn=False)
        if space.X.shape[1] >= n:
            rows[name] = [f"{name} vs {prev_name}"] + [math.nan] * 7 + ["Aliased"]
            continue
        ls = LeastSquares.fit(space.X, z)
        df = ls.p - previous.p
        ss = previous.sse - ls.sse
        f = (ss / df) / (ls.sse / ls.df_resid) if df > 0 else math.nan
        p = float(scipy.special.fdtrc(df, ls.df_resid, f)) if df > 0 else math.nan
        anova = anova_rows(space, ls, data)
        stats = fit_statistics(anova, z, *fitted_and_leverage(space.X, z), ls.p, pred_r2_base)
        lof_p = anova["Lack of Fit"][4] if "Lack of Fit" in anova else math.nan
        new = set(map(tuple, model_terms(key, data.names))) - set(map(tuple, previous_terms))
        new_aliased = any(parse_term(lbl, data.names) in new for lbl in space.aliased)
        previous_terms = model_terms(key, data.names)
        rows[name] = [f"{name} vs {prev_name}", ss, df, f, p, lof_p, stats["adj_r2"],
                      stats["pred_r2"], "Aliased" if new_aliased else ""]
        previous, prev_name = ls, name
    out = pd.DataFrame.from_dict(rows, orient="index", columns=COLUMNS)
    candidates = [name for name, _ in ORDERS
                  if out.loc[name, "remark"] != "Aliased" and out.loc[name, "p"] < 0.05]
    if candidates:
        out.loc[candidates[-1], "remark"] = "Suggested"
    return out

