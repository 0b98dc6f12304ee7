"""Benchmark: 200 traces × 20,000 samples through ``drillrsm decay --method auto``.

Target (issue 4): ≤ 30 s on the 2-core reference machine. Also prints the
per-trace cost of each method, in ms and as a ratio to reading the file with
``numpy.loadtxt`` measured in the same run (the baseline).

    .venv/bin/python bench/decay.py [--traces 200] [--samples 20000]
"""

from __future__ import annotations

import os

# Like the CLI's workers: single-threaded BLAS, set before numpy loads (small
# factorisations thrash with BLAS threads on a shared 2-core machine).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rsm.decay import METHODS, analyze, read, synthetic


def write_fluent(path: Path, seed: int, samples: int) -> None:
    """One Fluent report file: ζ 0.01–0.1, f 3–6 Hz, 2 % noise, offset, 10 s."""
    rng = np.random.default_rng(seed)
    tr = synthetic(zeta=float(rng.uniform(0.01, 0.1)), f_n=float(rng.uniform(3, 6)),
                   dt=10.0 / samples, duration=10.0 - 10.0 / samples, noise=0.02,
                   offset=float(rng.uniform(-0.2, 0.2)), seed=seed, unit="m")
    steps = np.arange(1, len(tr) + 1)
    body = "\n".join(f"{k} {x:.7e} {t:.6f}" for k, x, t in zip(steps, tr.x, tr.t, strict=True))
    path.write_text('"report-disp-rfile"\n"Time Step" "report-disp" etc..\n'
                    '("Time Step" "report-disp" "flow-time")\n' + body + "\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--traces", type=int, default=200)
    ap.add_argument("--samples", type=int, default=20_000)
    ap.add_argument("--jobs", type=int, default=2, help="drillrsm decay --jobs")
    ap.add_argument("--per-method", type=int, default=10, help="traces timed per method")
    opts = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for i in range(opts.traces):
            write_fluent(folder / f"run_{i:03d}-rfile.out", i, opts.samples)
        files = sorted(folder.glob("*.out"))
        exe = Path(sys.executable).with_name("drillrsm")
        out = folder / "responses.csv"
        t0 = time.perf_counter()
        cmd = [str(exe), "decay", str(folder / "*.out"), "--match", r"run_(\d+)", "--method",
               "auto", "-o", str(out), "--no-progress", "--jobs", str(opts.jobs)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            print(proc.stderr)
            return 1
        print(f"drillrsm decay --method auto --jobs {opts.jobs}: {opts.traces} traces × "
              f"{opts.samples} samples in {wall:.1f} s "
              f"({1000 * wall / opts.traces:.0f} ms/trace; target ≤ 30 s)")
        sample = files[: opts.per_method]
        t0 = time.perf_counter()
        for f in sample:
            np.loadtxt(f, skiprows=3)
        base = (time.perf_counter() - t0) / len(sample)
        t0 = time.perf_counter()
        traces = [read(f) for f in sample]
        cost = {"read": (time.perf_counter() - t0) / len(sample)}
        for m in METHODS:
            t0 = time.perf_counter()
            for tr in traces:
                analyze(tr, method=m)
            cost[m] = (time.perf_counter() - t0) / len(traces)
        print(f"baseline numpy.loadtxt: {1000 * base:.1f} ms/trace")
        for name, c in cost.items():
            print(f"  {name:<11} {1000 * c:7.1f} ms/trace  {c / base:5.2f}× baseline")
    return 0


if __name__ == "__main__":
    sys.exit(main())
