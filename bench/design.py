"""Benchmark: rank-one coordinate exchange against full determinant recomputation.

The headline augmentation of issue 2 — a 48-run face-centred CCD in 5 factors
augmented to 70 runs for the full cubic (57 parameters with the new block) — is
searched twice from the same random start: by ``rsm.design.optimal._Exchange``,
which scores every trial point with the rank-one identity
det(M - f f' + g g') = det(M - f f') (1 + g'Ag), and by the same search scoring each
trial with a fresh log-determinant of the updated information matrix. Both walk
the same path to the same design; the ratio of the median wall times, measured in
this run, is printed.

Run: ``.venv/bin/python bench/design.py [--repeat 3]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rsm
from rsm.design.optimal import _Exchange
from rsm.terms import model_terms

FACTORS = [rsm.Factor.parse(s) for s in (
    "dmin:0:36.5:mm", "tau:0:10:Pa", "kappa:0:2:Pa.s^n", "rho:800:1500:kg/m^3", "v:0:1.5:m/s")]


class FullDeterminantExchange(_Exchange):
    """Same search, each trial scored by log det of the updated matrix (the baseline)."""

    def score(self, G, A, B):
        M_others = np.linalg.inv(A)
        base = np.linalg.slogdet(M_others)[1]
        logdets = np.array([np.linalg.slogdet(M_others + np.outer(g, g))[1] for g in G])
        return np.expm1(logdets - base)  # equals g'Ag: same choices as the rank-one score


def search(kind, fcd, start):
    terms = model_terms("cubic", fcd.names)
    block = np.r_[fcd.block, np.full(70 - fcd.n_runs, 2)]
    exchange = kind(terms, np.array(fcd.coded), block, "D", 21, None, FACTORS)
    return exchange.run(start.copy())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="timed repetitions (median)")
    args = parser.parse_args()
    fcd = rsm.central_composite(FACTORS, face="faced", center=6, seed=2022)
    start = np.random.default_rng(1).choice(np.linspace(-1, 1, 21), size=(22, 5))
    times, results = {}, {}
    for name, kind in (("rank-one", _Exchange), ("full determinant", FullDeterminantExchange)):
        samples = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            results[name] = search(kind, fcd, start)
            samples.append(time.perf_counter() - t0)
        times[name] = float(np.median(samples))
        print(f"{name:>17}: {times[name]:8.3f} s  (log det {results[name][0]:.6f})")
    same = np.array_equal(results["rank-one"][1], results["full determinant"][1])
    print(f"same design: {same}")
    print(f"speed-up of rank-one scoring: {times['full determinant'] / times['rank-one']:.1f}x")


if __name__ == "__main__":
    main()
