"""Benchmark: a 16-point sweep on 2 local Dask workers against the same points run serially.

Both are measured in this run, on fresh stores, after the same warm-up: one
simulation in this process for the serial side, one on every worker for the
Dask side, so neither pays numba compilation or cache loading inside the
timed sweep (the kernels are ``cache=True``). The Dask sweep time covers
shipping every point, running it and storing its result; the cluster start
and the worker warm-up are printed separately, and the end-to-end ratio with
them included as well.

Run:  .venv/bin/python bench/sweep.py [--points 16] [--workers 2] [--t-end 2] [--repeat 1]
Target (issue 8): ratio >= 1.7.
"""

from __future__ import annotations

import argparse
import multiprocessing
import tempfile
import time
from pathlib import Path

from drillstring import presets, simulate
from drillstring.sweeps import sweep
from drillstring.sweeps.runner import connect


def _warm_up(config) -> None:
    simulate(config)


def _spin(n: int = 5_000_000) -> float:
    start = time.perf_counter()
    total = 0
    for i in range(n):
        total += i * i
    return time.perf_counter() - start


def cores_available(workers: int) -> float:
    """How many cores' worth of CPU ``workers`` busy processes get right now (spin test).

    ``workers`` on an idle machine; less when other processes share it, which
    caps the speed-up any parallel run can show.
    """
    alone = _spin()
    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        together = max(pool.map(_spin, [5_000_000] * workers))
    return workers * alone / together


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

    print(f"cores available to {args.workers} busy processes now: "
          f"{cores_available(args.workers):.2f} (spin test; the ceiling of the ratio)")
    base = presets.corrected(t_end=args.t_end, fluid="constant")
    grid = {"rpm": [round(30.0 + 60.0 * i / max(args.points - 1, 1), 6)
                    for i in range(args.points)]}
    start = time.perf_counter()
    _warm_up(base)
    print(f"warm-up simulation here ({args.t_end:g} s simulated): "
          f"{time.perf_counter() - start:.2f} s")
    start = time.perf_counter()
    with connect(None, args.workers) as client, tempfile.TemporaryDirectory() as tmp:
        t_start = time.perf_counter() - start
        start = time.perf_counter()
        client.run(_warm_up, base)
        t_warm = time.perf_counter() - start
        t_serial = t_dask = float("inf")
        for i in range(args.repeat):
            start = time.perf_counter()
            serial = sweep(base, grid=grid, store=Path(tmp) / f"serial{i}", scheduler="serial",
                           progress=False)
            t_serial = min(t_serial, time.perf_counter() - start)
            start = time.perf_counter()
            parallel = sweep(base, grid=grid, store=Path(tmp) / f"dask{i}", scheduler=client,
                             progress=False)
            t_dask = min(t_dask, time.perf_counter() - start)
    for name, res in (("serial", serial), ("dask", parallel)):
        if res.summary.failed:
            raise SystemExit(f"{name}: {res.summary}; first error: "
                             f"{res.frame.loc[res.frame['status'] == 'failed', 'error'].iloc[0]}")
    metrics = serial.metrics
    same = serial.frame[metrics].equals(parallel.frame[metrics])
    print(f"{args.points} points, {serial.frame['elapsed_s'].mean():.2f} s each on average "
          f"serially, {parallel.frame['elapsed_s'].mean():.2f} s on the workers (equal on an "
          "otherwise idle machine; larger when other processes share the cores)")
    print(f"local cluster start: {t_start:.2f} s; warm-up on the workers: {t_warm:.2f} s")
    print(f"serial:            {t_serial:7.2f} s")
    print(f"dask, {args.workers} workers:   {t_dask:7.2f} s")
    print(f"ratio serial/dask: {t_serial / t_dask:.2f}x (target >= 1.7); end to end with the "
          f"cluster start and warm-up: {t_serial / (t_dask + t_start + t_warm):.2f}x; "
          f"identical metrics: {same}")
    print(f"cores available to {args.workers} busy processes after the runs: "
          f"{cores_available(args.workers):.2f}")


if __name__ == "__main__":
    main()
