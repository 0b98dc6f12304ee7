"""Benchmark: a 16-point sweep on 2 local Dask workers against the same points run serially.

Both are measured in this run on fresh stores. The Dask time is end to end:
cluster start, shipping every point, storing every result, shutdown. The
serial baseline runs the same point function through the same store in this
process, after one warm-up simulation so that neither side pays numba
compilation (the kernels are ``cache=True``; workers load them from the cache).

Run:  .venv/bin/python bench/sweep.py [--points 16] [--workers 2] [--t-end 2] [--repeat 1]
Target (issue 8): ratio ≥ 1.7.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from drillstring import presets, simulate
from drillstring.sweep import sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=16, help="sweep points (default 16)")
    parser.add_argument("--workers", type=int, default=2, help="Dask workers (default 2)")
    parser.add_argument("--t-end", type=float, default=2.0,
                        help="simulated seconds per point (default 2: a few s of wall time)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="measure each side this many times, alternating, and keep the best "
                        "(default 1); helps on a machine shared with other work")
    args = parser.parse_args()

    base = presets.corrected(t_end=args.t_end, fluid="constant")
    rpms = [30.0 + 60.0 * i / max(args.points - 1, 1) for i in range(args.points)]
    grid = {"rpm": [round(r, 6) for r in rpms]}
    start = time.perf_counter()
    simulate(base)
    print(f"warm-up simulation ({args.t_end:g} s simulated): {time.perf_counter() - start:.2f} s")

    t_serial = t_dask = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            start = time.perf_counter()
            serial = sweep(base, grid=grid, store=Path(tmp) / f"serial{i}", scheduler="serial",
                           progress=False)
            t_serial = min(t_serial, time.perf_counter() - start)
            start = time.perf_counter()
            parallel = sweep(base, grid=grid, store=Path(tmp) / f"dask{i}", workers=args.workers,
                             progress=False)
            t_dask = min(t_dask, time.perf_counter() - start)
    for name, res in (("serial", serial), ("dask", parallel)):
        if res.summary.failed:
            raise SystemExit(f"{name}: {res.summary}; first error: "
                             f"{res.frame.loc[res.frame['status'] == 'failed', 'error'].iloc[0]}")
    same = serial.frame["bending_moment_j11_std"].tolist() == \
        parallel.frame["bending_moment_j11_std"].tolist()
    per_point = serial.frame["elapsed_s"].mean()
    print(f"{args.points} points, {per_point:.2f} s each on average (serial)")
    print(f"serial:            {t_serial:7.2f} s")
    print(f"dask, {args.workers} workers:   {t_dask:7.2f} s (cluster start and shutdown included)")
    print(f"ratio serial/dask: {t_serial / t_dask:.2f}x (target >= 1.7); identical results: {same}")


if __name__ == "__main__":
    main()
