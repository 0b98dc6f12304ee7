"""Benchmark: wall time per OpenFOAM case (or pipe unit), and a campaign on 2 Dask workers vs 1.

Both campaigns are written fresh from the same run-sheet rows (by default the
first four runs of the case-study design with a concentric section, v = 0 and
κ > 0: same mesh, no axial flow, so the cases cost about the same and two
workers can split them evenly; no κ-floored yield-stress fluid, which may
diverge) at the numerics of the shipped
campaign (``drillrsm cfd cases``' defaults: mesh level 0, 3 periods; ``--numerics``
overrides), and run in this
same invocation: first on one local worker, then on two. Each campaign's time
includes the local cluster's start (as `drillrsm cfd run` pays it); that start
is then timed on its own and the ratio without it printed too. The
per-case wall times are the solver times the runner records. A spin test
beforehand prints how many cores two busy processes actually get on this
shared machine, which caps the speed-up.

``--method unit`` times pipe-unit runs instead (the case study's experiment: body and joint
sections forced at the unit's wet frequency, iterated; default numerics those of the unit
campaign, ``UNIT_NUMERICS``): the cost of one unit is the solver time of all its sub-cases
on one core, and the campaign speed-up is over ``--cases`` units (default 2).

Run:  .venv/bin/python bench/cfd.py [--cases 4] [--workers 2] [--numerics periods=4 ...]
      .venv/bin/python bench/cfd.py --method unit [--cases 2]
Goals (issues 12, 20): ≤ 180 s per case on one core; speed-up ≥ 1.8.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from sweep import cores_available

from drillstring.cfd.cases import write_cases
from drillstring.cfd.execute import run_campaign
from drillstring.cfd.folder import status_table
from rsm.design.runsheet import RunSheet

DESIGN = Path(__file__).resolve().parents[1] / "datasets" / "virtual_fsi" / "design.csv"
#: the unit campaign's numerics (drillstring/docs/cfd.md, "The pipe unit")
UNIT_NUMERICS = {"mesh_level": "0", "cells_around": "96", "steps_per_period": "200",
                 "periods": "3"}


def _timed_campaign(sheet: RunSheet, folder: Path, workers: int, numerics: dict,
                    method: str) -> tuple:
    write_cases(sheet, folder, numerics=numerics, method=method)
    start = time.perf_counter()
    summary = run_campaign(folder, jobs=workers, progress=False)
    elapsed = time.perf_counter() - start
    return elapsed, summary, status_table(folder)


def _cluster_start(workers: int) -> float:
    """Seconds to start (and stop) a local cluster of ``workers`` with every worker up."""
    from drillstring.sweeps.runner import connect

    start = time.perf_counter()
    with connect(None, workers=workers) as client:
        client.wait_for_workers(workers)
        client.run(lambda: None)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=None,
                        help="cases (units) per campaign (default 4; 2 with --method unit)")
    parser.add_argument("--workers", type=int, default=2, help="workers of the parallel run")
    parser.add_argument("--method", default="forced", choices=("forced", "free-decay", "unit"))
    parser.add_argument("--numerics", action="append", default=[], metavar="NAME=VALUE",
                        help="override a numerics setting (default: the shipped campaign's, "
                        "which are drillrsm cfd cases' defaults)")
    args = parser.parse_args()
    unit = args.method == "unit"
    args.cases = args.cases or (2 if unit else 4)
    numerics = {**(UNIT_NUMERICS if unit else {}),
                **dict(item.split("=", 1) for item in args.numerics)}
    design = RunSheet.read(DESIGN)
    rows = design.frame
    even = (rows["v"] == 0) & (rows["kappa"] > 0) & (rows["dmin"] == rows["dmin"].max())
    sheet = RunSheet.from_frame(rows[even].head(args.cases).reset_index(drop=True),
                                units=design.units, where=str(DESIGN))
    print(f"runs {sheet.ids} of {DESIGN.name} (concentric, v = 0, kappa > 0), "
          f"method {args.method}, numerics {numerics or 'as shipped'}")
    print(f"cores available to {args.workers} busy processes now: "
          f"{cores_available(args.workers):.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        serial, s1, st1 = _timed_campaign(sheet, Path(tmp) / "one", 1, numerics, args.method)
        parallel, s2, st2 = _timed_campaign(sheet, Path(tmp) / "two", args.workers, numerics,
                                            args.method)
    for label, st in (("1 worker", st1), (f"{args.workers} workers", st2)):
        print(f"\n{label}: per-case wall time (s), state")
        print(st[["run", "state", "wall_s"]].to_string(index=False,
                                                        float_format=lambda v: f"{v:.1f}"))
    if s1.failed or s2.failed:
        print(f"\nWARNING: {s1.failed} / {s2.failed} case(s) failed; times are not comparable")
    per_case = st1.loc[st1["state"] == "done", "wall_s"]
    what = "unit (solver time of all its sub-cases)" if unit else "case"
    print(f"\nwall time per {what}, 1 worker: median {per_case.median():.1f} s, "
          f"max {per_case.max():.1f} s" + ("" if unit else " (goal <= 180 s)"))
    print(f"campaign of {len(sheet)} cases: 1 worker {serial:.1f} s, {args.workers} workers "
          f"{parallel:.1f} s; speed-up {serial / parallel:.2f}x (goal >= 1.8x)")
    starts = _cluster_start(1), _cluster_start(args.workers)
    print(f"local cluster start + stop: {starts[0]:.1f} s (1 worker), {starts[1]:.1f} s "
          f"({args.workers}); without it the speed-up is "
          f"{(serial - starts[0]) / (parallel - starts[1]):.2f}x")


if __name__ == "__main__":
    main()
