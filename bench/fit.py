"""Benchmark: backward elimination of the full cubic in 5 factors on a 70-run D-optimal design.

Ours — the elimination alone (``rsm.fit.selection.select_terms``: one QR, then an O(p²)
downdate of (XᵀX)⁻¹ per step) and the complete public call ``rsm.fit(..., model="cubic",
select="backward", alpha_out=0.1, hierarchy="enforce")`` (validation, data hash, alias
check, elimination, final QR fit, ANOVA, fit statistics, coefficient table, model object
with exact actual-unit coefficients, steps) — against a naive loop that refits statsmodels
OLS after every removal and applies the same rule (least significant eligible term with
p > alpha_out, hierarchy enforced). All must end with the same terms.

The per-run diagnostics table and the steps DataFrame are built on first access of
``FitResult.diagnostics`` / ``FitResult.steps``; the line "rsm.fit + .diagnostics +
.steps" times the call plus those accesses.

The variants are run interleaved (one of each per repetition) so that load from other
processes hits them alike, each after a ``gc.collect()`` so that no variant pays for
collecting another's garbage; medians of wall time (and of process CPU time, which is less
sensitive to a busy machine) are printed with the ratios naive/ours. BLAS threads are
pinned to one (unless OMP_NUM_THREADS is set): with tiny matrices thread hand-offs would
dominate both sides.

Run: ``.venv/bin/python bench/fit.py [--repeat 21]``
"""

from __future__ import annotations

import argparse
import gc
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


def ours_with_lazy_parts(factors, data):
    res = rsm.fit(data, "zeta", factors, model="cubic", select="backward", alpha_out=0.1,
                  hierarchy="enforce")
    res.diagnostics, res.steps  # noqa: B018 - built on first access
    return res.terms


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


def timed(fn):
    gc.collect()  # the garbage of the previous variant is not this one's cost
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - wall, time.process_time() - cpu, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=21, help="timed repetitions (median)")
    args = parser.parse_args()
    factors, data, x, y = make_problem()
    # both eliminations start from the same model matrix, built once outside the timing
    space = build(x, np.zeros((len(x), 0)), NAMES, "cubic")
    X = model_matrix(x, model_terms("cubic", NAMES))
    variants = {
        "naive": lambda: naive_statsmodels(X, y),
        "elimination": lambda: ours_elimination(space, y),
        "fit": lambda: ours(factors, data),
        "fit+lazy": lambda: ours_with_lazy_parts(factors, data),
    }
    wall: dict[str, list[float]] = {k: [] for k in variants}
    cpu: dict[str, list[float]] = {k: [] for k in variants}
    terms = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for fn in variants.values():
            fn()  # warm-up (imports, caches)
        for _ in range(args.repeat):
            for name, fn in variants.items():
                w, c, terms[name] = timed(fn)
                wall[name].append(w)
                cpu[name].append(c)
    assert len({tuple(t) for t in terms.values()}) == 1, terms
    steps = len(model_terms("cubic", NAMES)) - len(terms["fit"])
    med = {k: float(np.median(v)) for k, v in wall.items()}
    med_cpu = {k: float(np.median(v)) for k, v in cpu.items()}
    print(f"backward elimination, full cubic in 5 factors (56 terms), 70-run D-optimal design: "
          f"{steps} removals, {len(terms['fit'])} terms kept; median of {args.repeat} "
          "interleaved runs (wall | process CPU)")
    rows = [("naive statsmodels refit loop", "naive"),
            ("ours, elimination (select_terms)", "elimination"),
            ("ours, complete rsm.fit", "fit"),
            ("ours, rsm.fit + .diagnostics + .steps", "fit+lazy")]
    for label, key in rows:
        print(f"{label:48s}: {med[key] * 1e3:6.2f} ms | {med_cpu[key] * 1e3:6.2f} ms")
    for label, key in rows[1:]:
        print(f"{'speed-up naive/ours, ' + label[6:]:48s}: {med['naive'] / med[key]:7.1f}x | "
              f"{med_cpu['naive'] / med_cpu[key]:7.1f}x")


if __name__ == "__main__":
    main()
