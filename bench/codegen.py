"""Benchmark of generated code for the 24-term ζ model (Eq. 6), measured in one run.

1. ``predict_scalar`` called from an njit loop vs ``sympy.lambdify`` (math
   module, the fastest scalar lambdify) called from Python, per evaluation;
   issue 5 asks for >= 100x.
2. The generated module's vectorised ``predict`` on 10^6 points; issue 5 asks
   for <= 50 ms.

Run: ``.venv/bin/python bench/codegen.py`` (``--points N`` to change 10^6).
Compilation is done before timing; each figure is the best of several repeats.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np
import sympy
from numba import njit

import rsm
import rsm.codegen as cg
from rsm.codegen.compile import compiled_module
from rsm.codegen.expression import symbols


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--points", type=int, default=1_000_000, help="points for predict")
    parser.add_argument("--python-calls", type=int, default=20_000,
                        help="points for the lambdify baseline (called one by one)")
    args = parser.parse_args()

    model = rsm.ResponseModel.load(rsm.datasets.path("models/zeta_eq6"))
    lo = np.array([f.low for f in model.factors])
    hi = np.array([f.high for f in model.factors])
    x = np.random.default_rng(0).uniform(lo, hi, (args.points, len(lo)))
    cols = [np.ascontiguousarray(c) for c in x.T]

    with tempfile.TemporaryDirectory() as cache:
        os.environ["DRILLRSM_CACHE_DIR"] = cache
        module = compiled_module(model)
        zeta = cg.compile(model)

        @njit
        def njit_loop(a, b, c, d, e):
            total = 0.0
            for i in range(a.size):
                total += zeta(a[i], b[i], c[i], d[i], e[i])
            return total

        njit_loop(*[c[:10] for c in cols])
        module.predict(*[c[:10] for c in cols])

        t_njit = best_of(lambda: njit_loop(*cols), 5) / args.points
        f = sympy.lambdify(symbols(model), cg.expression(model), "math")
        rows = x[: args.python_calls].tolist()

        def python_loop():
            for row in rows:
                f(*row)

        t_lambdify = best_of(python_loop, 3) / len(rows)
        t_predict = best_of(lambda: module.predict(*cols), 5)

    print(f"zeta model: {len(model.coefficients_actual)} terms, "
          f"{len(model.factors)} factors")
    print(f"predict_scalar from an njit loop : {1e9 * t_njit:10.2f} ns per evaluation")
    print(f"sympy.lambdify(math) from Python : {1e9 * t_lambdify:10.2f} ns per evaluation")
    print(f"speed-up                         : {t_lambdify / t_njit:10.0f} x  (target >= 100 x)")
    print(f"vectorised predict, {args.points} points: {1e3 * t_predict:8.2f} ms  "
          "(target <= 50 ms)")


if __name__ == "__main__":
    main()
