"""Benchmark: the whole ``drillrsm simulate`` command, process start to file written.

Runs ``drillrsm simulate --t-end 30 -o FILE`` (the reference-2022 preset with its seeded
random fluid inputs, the error-controlled integrator, or ``--method``) as ``--repeat``
separate processes and prints the median and best wall and CPU time (user + system of the
child, from ``resource.getrusage``), with the load average: on a shared machine the wall
time is the CPU time stretched by the load, the CPU time is what the command costs.

Then, in one fresh process, where the time goes (CPU and wall per phase): the imports the
command needs, numba's first dispatch (its target context and the kernel loaded from the
on-disk compile cache), building the model, the run, the signals, and writing the result
as Parquet and as CSV.

Usage: ``python bench/command.py [--t-end 30] [--repeat 5] [--method auto]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The phases, run in a fresh interpreter (``{t_end}``, ``{method}``, ``{out}`` filled in).
PHASES = r"""
import time
marks = []
def mark(what, _s=[time.process_time(), time.perf_counter()]):
    c, w = time.process_time(), time.perf_counter()
    marks.append((what, c - _s[0], w - _s[1]))
    _s[0], _s[1] = c, w
from drillstring import presets
from drillstring.run import simulate, result_of
from drillstring.build import build_model
from drillstring.integrate import integrate
mark("imports (drillstring, numpy, pandas, numba)")
import numpy as np
from drillstring.kernel.rhs import rhs
cfg = presets.reference_2022(fluid="noise")
km = build_model(cfg, 0.05)
rhs(0.0, np.zeros(km.n_states), np.empty(km.n_states), km.model, km.data())
integrate(km, 0.01, method="{method}")
mark("numba first dispatch + compile-cache load")
km = build_model(cfg, {t_end})
mark("build the model")
sol = integrate(km, {t_end}, method="{method}")
mark("the run ({t_end:g} s simulated)")
res = result_of(cfg, km, sol, {t_end}, 1e-5, "{method}")
mark("signals and result")
res.save("{out}.parquet", force=True)
mark("write Parquet")
res.save("{out}.csv", force=True)
mark("write CSV (+ units sidecar)")
for what, c, w in marks:
    print(f"  {{what:45s}} CPU {{c:6.3f}} s   wall {{w:6.3f}} s")
"""


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--method", default="auto")
    ap.add_argument("--suffix", default="parquet", choices=("parquet", "csv"))
    args = ap.parse_args()
    exe = shutil.which("drillrsm", path=str(Path(sys.executable).parent)) or "drillrsm"
    folder = Path(tempfile.mkdtemp(prefix="drillrsm-command-"))
    out = folder / f"run.{args.suffix}"
    cmd = [exe, "simulate", "--t-end", f"{args.t_end:g}", "--method", args.method, "-o",
           str(out), "--force"]
    subprocess.run(cmd, check=True, capture_output=True)   # compile cache filled, untimed
    print(f"load average (1, 5, 15 min) before: {load()}; {os.cpu_count()} cores")
    print("command:", " ".join(cmd[1:]))
    walls, cpus = [], []
    for _ in range(args.repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        walls.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    print(f"whole process, {args.repeat} runs: wall median {statistics.median(walls):.2f} s "
          f"(best {min(walls):.2f}), CPU median {statistics.median(cpus):.2f} s "
          f"(best {min(cpus):.2f})")
    print("where the time goes (one fresh process):")
    code = PHASES.format(t_end=args.t_end, method=args.method, out=folder / "phases")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    print(f"  (that process: {time.perf_counter() - start:.2f} s wall in all)")
    print(f"load average after: {load()}")
    shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
