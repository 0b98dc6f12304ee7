"""Benchmark of the FMU target (issue 16): the Eq. 7 drag FMU evaluating 10^6 points through FMPy.

Measured in one run, on the same points (uniform in the fitted box, those at the
model's pole, eta <= 0, left out: the FMU answers fmi2Error there):

1. ``fmpy.simulate_fmu`` in Co-Simulation, one communication step per point,
   the points as its input signal (what a user of FMPy does);
2. an FMPy ``FMU2Model`` (Model Exchange) instance driven directly:
   ``fmi2SetReal`` of the five inputs, ``fmi2GetReal`` of F_axial, per point;
3. the baseline: the project's compiled numba closure (``rsm.codegen.compile``)
   called from an njit loop.

Each FMU figure is compared with ``ResponseModel.predict`` at the inputs the FMU
reports (max relative error; near a root of F_axial, where ``1/eta**2 - 6``
cancels, the reference's own rounding dominates, so the largest error in N and
the relative error where |F| >= 1 N are printed too) and with the numba closure
at the same points (max relative difference), and timed against the baseline (ratio).

Run: ``.venv/bin/python bench/fmu.py`` (``--points N`` to change 10^6).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import fmpy
import numpy as np
from fmpy.fmi2 import FMU2Model
from numba import njit

import rsm
import rsm.codegen as cg


def points(model: rsm.ResponseModel, n: int, seed: int = 0) -> np.ndarray:
    lo = np.array([f.low for f in model.factors])
    hi = np.array([f.high for f in model.factors])
    x = np.random.default_rng(seed).uniform(lo, hi, (int(n * 1.01) + 100, len(lo)))
    return x[model.linear_predictor(x) > 0][:n]


def agreement(got: np.ndarray, ref: np.ndarray) -> str:
    diff = np.abs(got - ref)
    big = np.abs(ref) >= 1.0
    return (f"max rel. error {np.max(diff / np.abs(ref)):.2e} (|F| >= 1 N: "
            f"{np.max(diff[big] / np.abs(ref[big])):.2e}), max abs. {np.max(diff):.2e} N")


def through_simulate_fmu(path: Path, model: rsm.ResponseModel, x: np.ndarray):
    names = list(model.factor_names)
    signals = np.zeros(len(x), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    signals["time"] = np.arange(len(x), dtype=np.float64)
    for j, name in enumerate(names):
        signals[name] = x[:, j]
    t0 = time.perf_counter()
    result = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", start_time=0.0,
                               stop_time=float(len(x) - 1), output_interval=1.0,
                               input=signals, output=[*names, "F_axial"])
    elapsed = time.perf_counter() - t0
    recorded = np.column_stack([result[n] for n in names])
    return elapsed, recorded, np.asarray(result["F_axial"])


def through_fmu2model(path: Path, model: rsm.ResponseModel, x: np.ndarray):
    md = fmpy.read_model_description(str(path))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    inputs = list(range(len(model.factors)))
    output = [len(model.factors)]
    out = np.empty(len(x))
    rows = x.tolist()
    t0 = time.perf_counter()
    for i, row in enumerate(rows):
        fmu.setReal(inputs, row)
        out[i] = fmu.getReal(output)[0]
    elapsed = time.perf_counter() - t0
    fmu.terminate()
    fmu.freeInstance()
    return elapsed, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--points", type=int, default=1_000_000, help="points to evaluate")
    args = parser.parse_args()

    model = rsm.ResponseModel.load(rsm.datasets.path("models/drag_eq7"))
    x = points(model, args.points)
    cols = [np.ascontiguousarray(c) for c in x.T]
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["DRILLRSM_CACHE_DIR"] = tmp
        t0 = time.perf_counter()
        path = cg.write_fmu(model, Path(tmp) / "drag_eq7.fmu")
        build = time.perf_counter() - t0
        drag = cg.compile(model)

        @njit
        def closure_loop(a, b, c, d, e, out):
            for i in range(a.size):
                out[i] = drag(a[i], b[i], c[i], d[i], e[i])

        out = np.empty(len(x))
        closure_loop(*[c[:10] for c in cols], out[:10])  # compile before timing
        baseline = min(_timed(lambda: closure_loop(*cols, out)) for _ in range(5))
        cs_time, cs_x, cs_y = through_simulate_fmu(path, model, x)
        me_time, me_y = through_fmu2model(path, model, x)

        closure_at_cs = np.empty(len(cs_x))
        closure_loop(*[np.ascontiguousarray(c) for c in cs_x.T], closure_at_cs)

    n = len(x)
    print(f"Eq. 7 drag FMU, {n} points in the fitted box (pole excluded); FMU built in "
          f"{build:.2f} s")
    ref = model.predict(x)
    print(f"  numba closure (rsm.codegen.compile): {baseline * 1e3:9.2f} ms "
          f"({baseline / n * 1e9:6.1f} ns/point); vs predict: {agreement(out, ref)}")
    print(f"  fmpy.simulate_fmu, Co-Simulation   : {cs_time:9.2f} s  "
          f"({cs_time / n * 1e6:6.2f} us/point, {len(cs_x)} rows) = "
          f"{cs_time / baseline:,.0f}x the closure")
    print(f"      vs predict: {agreement(cs_y, model.predict(cs_x))}; vs the closure: max rel. "
          f"difference {np.max(np.abs(cs_y - closure_at_cs) / np.abs(closure_at_cs)):.2e}")
    print(f"  FMU2Model setReal/getReal (ME)     : {me_time:9.2f} s  "
          f"({me_time / n * 1e6:6.2f} us/point) = {me_time / baseline:,.0f}x the closure")
    print(f"      vs predict: {agreement(me_y, ref)}; vs the closure: max rel. difference "
          f"{np.max(np.abs(me_y - out) / np.abs(out)):.2e}")


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
