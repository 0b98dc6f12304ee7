"""Benchmark: backward elimination of the full cubic in 5 factors on a 70-run D-optimal design.

Ours — the elimination (``rsm.fit.selection.select_terms``: one QR, Givens column
downdating per step) and, for information, the complete ``rsm.fit(..., select="backward")``
(validation, alias check, elimination, ANOVA, diagnostics, result) — against a naive loop
that refits statsmodels OLS after every removal and applies the same rule (least
significant eligible term with p > alpha_out, hierarchy enforced). All must end with the
same terms; the ratios of the median wall times, measured in this run, are printed.
BLAS threads are pinned to one (unless OMP_NUM_THREADS is set): with tiny matrices thread
hand-offs dominate both sides.

Run: ``.venv/bin/python bench/fit.py [--repeat 5]``
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

# Tiny matrices: BLAS thread hand-offs would dominate both sides on a shared machine.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import statsmodels.api as sm

import rsm
from rsm.fit.modelspace import build
from rsm.fit.selection import select_terms
from rsm.terms import divides, model_matrix, model_terms, term_label

NAMES = ("dmin", "tau", "kappa", "rho", "v")


def make_problem(seed: int = 7):
    factors = [rsm.Factor(n, 0, 1) for n in NAMES]
    design = rsm.optimal_design(factors, "cubic", 70, criterion="D", grid=5, starts=1, seed=seed)
    data = design.to_frame(coded=False)
    x = rsm.factors.to_coded(factors, data[list(NAMES)].to_numpy())
    rng = np.random.default_rng(seed)
    y = (10 + 2 * x[:, 0] - 1.5 * x[:, 1] + x[:, 2] * x[:, 4] + 0.8 * x[:, 0] ** 2
         - 0.6 * x[:, 0] * x[:, 1] * x[:, 3] + rng.normal(0, 0.3, len(x)))
    data["zeta"] = y
    return factors, data, x, y


def ours(factors, data):
    return rsm.fit(data, "zeta", factors, model="cubic", select="backward", alpha_out=0.1,
                   hierarchy="enforce").terms


def ours_elimination(space, y):
    sel = select_terms(space, y, "backward", alpha_out=0.1, hierarchy="enforce")
    return [space.term_labels[i] for i in sel.keep]


def naive_statsmodels(X, y, alpha_out=0.1):
    terms = model_terms("cubic", NAMES)
    active = list(range(len(terms)))
    while True:
        res = sm.OLS(y, X[:, active]).fit()
        pvals = res.pvalues
        best = None
        for pos, i in enumerate(active):
            if i == 0 or any(j != i and divides(terms[i], terms[j]) for j in active):
                continue
            if best is None or pvals[pos] > best[0]:
                best = (pvals[pos], i)
        if best is None or best[0] <= alpha_out:
            return [term_label(terms[i], NAMES) for i in active]
        active.remove(best[1])


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="timed repetitions (median)")
    args = parser.parse_args()
    factors, data, x, y = make_problem()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ours(factors, data)  # warm-up (imports, caches)
        t_ours, terms_ours = median_time(lambda: ours(factors, data), args.repeat)
        # both eliminations start from the same model matrix, built once outside the timing
        space = build(x, np.zeros((len(x), 0)), NAMES, "cubic")
        X = model_matrix(x, model_terms("cubic", NAMES))
        t_elim, terms_elim = median_time(lambda: ours_elimination(space, y), args.repeat)
        t_naive, terms_naive = median_time(lambda: naive_statsmodels(X, y), args.repeat)
    assert terms_ours == terms_naive == terms_elim, (terms_ours, terms_elim, terms_naive)
    steps = len(model_terms("cubic", NAMES)) - len(terms_ours)
    print(f"backward elimination, full cubic in 5 factors (56 terms), 70-run D-optimal design: "
          f"{steps} removals, {len(terms_ours)} terms kept")
    print(f"naive statsmodels refit loop       : {t_naive * 1e3:8.2f} ms")
    print(f"ours, elimination (select_terms)   : {t_elim * 1e3:8.2f} ms")
    print(f"ours, complete rsm.fit             : {t_ours * 1e3:8.2f} ms")
    print(f"speed-up, elimination (naive/ours) : {t_naive / t_elim:8.1f}x")
    print(f"speed-up, complete fit (naive/ours): {t_naive / t_ours:8.1f}x")


if __name__ == "__main__":
    main()
