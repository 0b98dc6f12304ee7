"""Peer benchmark: the simulator's compiled right-hand side through SUNDIALS CVODE.

CVODE (scikit-sundae, BDF orders 1-5, Newton iteration with a direct linear solver) on
the same right-hand side (:func:`drillstring.kernel.rhs.rhs`), the same tolerances
(rtol = atol, 20-sim's convention), the same largest step (0.05 s) and the same
breakpoints (pulse edges, end of the set-point ramp: each restarts the integrator, as
the project's stepper lands on them) as :func:`drillstring.integrate.integrate`, in
three settings:

* ``band-jac``: band linear solver with the project's compiled band Jacobian (coloured
  differences, :func:`drillstring.kernel.banded.band_jacobian`), CVODE's best here;
* ``band-dq``: band linear solver with CVODE's own band difference quotients
  (kl + ku + 1 right-hand sides per Jacobian, each a Python call);
* ``band-jac-roots``: ``band-jac`` plus root finding on the wellbore gap (``rootfn``:
  one root function per element end point, the signed penetration force
  k_w·(δ − c_w) the kernel's contact law computes, zero at contact onset and release),
  non-terminal: CVODE locates each onset and release and continues.

Each right-hand side is a Python call into the compiled kernel (scikit-sundae takes
Python callables), ≈ 1 µs on top of the kernel's ≈ 6 µs: the ratios printed are against
CVODE as it can be used from Python. The project's integrators are measured in the same
process, interleaved with CVODE, on the same cases (``bench/simulate.py --peer cvode``
runs this; ``python bench/cvode_peer.py`` too):

* ``reference``: the reference-2022 DampingModel string with constant fluid, 30 s, and
  the same with each element's lateral added mass (potential-flow C_m,
  ``models.added_mass = "potential"``);
* ``120rpm``: the case study's fitted-model case at 120 rpm (``case_config("model", …)``,
  20 s), the damping model fitted by the case study's own fit stage on the shipped data
  (or ``--model PATH``).

scikit-sundae is a bench/test extra (``pip install -e '.[bench]'``), never a run-time
dependency of drillrsm.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from drillstring import layout as L
from drillstring.integrate import Solution, band_structure
from drillstring.kernel.banded import band_jacobian
from drillstring.kernel.rhs import rhs

#: CVODE settings compared: name → (Jacobian, root finding on the gap).
VARIANTS = {"band-jac": ("compiled", False), "band-dq": ("cvode", False),
            "band-jac-roots": ("compiled", True)}


# not cached on disk: a module loaded from its path (the tests do) has no importable name,
# and numba's cache entry would then name a module no other process can import
@njit(error_model="numpy")
def _band_to_dense(jb, kl: int, ku: int, out) -> None:
    """Scatter band storage ``jb[i, j - i + kl]`` into the dense template CVODE hands over."""
    n = jb.shape[0]
    for i in range(n):
        for d in range(kl + ku + 1):
            j = i + d - kl
            if 0 <= j < n:
                out[i, j] = jb[i, d]


def cvode(km, t_end: float, rtol: float = 1e-5, atol: float | None = None,
          output_rate: float = 100.0, jacobian: str = "compiled", roots: bool = False,
          max_step: float = 0.05) -> Solution:
    """Integrate the kernel model ``km`` from rest to ``t_end`` s with CVODE (BDF, band LU).

    ``jacobian``: ``"compiled"`` (the project's band Jacobian) or ``"cvode"`` (CVODE's band
    difference quotients); ``roots``: locate wall-contact onsets and releases by root
    finding on each end point's gap. Returns a :class:`~drillstring.integrate.Solution`
    like the project's integrators (stats: CVODE's right-hand sides and Jacobians, the
    right-hand sides inside the compiled Jacobian and the root function, and the contact
    events located).
    """
    from sksundae.cvode import CVODE

    n = km.n_states
    atol = rtol if atol is None else atol
    kl, ku = band_structure(km)
    data = km.data()
    ybuf, fbuf, ytmp, ftmp = (np.empty(n) for _ in range(4))
    jb = np.zeros((n, kl + ku + 1))
    extra = {"jacobian_rhs": 0, "root_rhs": 0}

    def rhsfn(t, y, yp):
        ybuf[:] = y          # CVODE's y is read-only; the kernel is compiled for writable arrays
        rhs(t, ybuf, yp, km.model, data)

    def jacfn(t, y, yp, jj):
        ybuf[:] = y
        fbuf[:] = yp
        extra["jacobian_rhs"] += band_jacobian(t, ybuf, fbuf, km.model, data, kl, ku, jb,
                                               ytmp, ftmp)
        _band_to_dense(jb, kl, ku, jj)

    n_ends = 2 * data.wk.shape[0]   # two end points per element

    def eventsfn(t, y, events):
        ybuf[:] = y
        rhs(t, ybuf, fbuf, km.model, data)
        extra["root_rhs"] += 1
        events[:] = data.wk[:, L.W_PEN, :2].ravel()

    options = {"method": "BDF", "rtol": rtol, "atol": atol, "linsolver": "band",
               "lband": kl, "uband": ku, "max_step": max_step, "max_num_steps": 1_000_000}
    if jacobian == "compiled":
        options["jacfn"] = jacfn
    elif jacobian != "cvode":
        raise ValueError(f"jacobian={jacobian!r}: use 'compiled' or 'cvode'")
    if roots:
        eventsfn.terminal = [False] * n_ends
        eventsfn.direction = [0] * n_ends
        options.update(eventsfn=eventsfn, num_events=n_ends)
    solver = CVODE(rhsfn, **options)

    n_out = int(math.floor(t_end * output_rate + 1e-9)) + 1
    t_out = np.arange(n_out) / output_rate
    y = np.zeros(n)
    ts, ys = [t_out[:1]], [y[None, :].copy()]
    nfev = njev = onsets = releases = seen = 0
    onset_times: list[float] = []
    message = None
    edges = [0.0, *(b for b in km.breakpoints if 0.0 < b < t_end), t_end]
    for a, b in zip(edges[:-1], edges[1:]):
        inside = t_out[(t_out > a) & (t_out <= b)]
        tspan = np.concatenate([[a], inside, [] if inside.size and inside[-1] == b else [b]])
        res = solver.solve(tspan, y)
        nfev += res.nfev
        njev += res.njev
        if res.i_events is not None:   # scikit-sundae keeps the events of earlier solves
            located = res.i_events[seen:]
            onset_times.extend(np.repeat(res.t_events[seen:], (located > 0).sum(axis=1)))
            seen = res.i_events.shape[0]
            onsets += int((located > 0).sum())
            releases += int((located < 0).sum())
        got = res.t.size - 1
        rows = min(got, inside.size)
        ts.append(tspan[1:1 + rows])
        ys.append(res.y[1:1 + rows])
        if not res.success:
            message = f"CVODE failed at t = {res.t[-1]:.6g} s: {res.message}"
            break
        y = res.y[-1].copy()
    stats = {"rhs_evaluations": nfev + extra["jacobian_rhs"] + extra["root_rhs"],
             "cvode_rhs": nfev, "jacobians": njev, **extra, "contact_onsets_located": onsets,
             "contact_releases_located": releases,
             "contact_onset_times": np.array(onset_times), "bandwidth": (kl, ku)}
    return Solution(np.concatenate(ts), np.vstack(ys), None, stats=stats, message=message)


def cvode_result(config, t_end: float, rtol: float = 1e-5, **kw):
    """:func:`cvode` of ``config`` as a :class:`~drillstring.SimulationResult` (signals,
    contact totals from the samples, the simulator's warnings), like ``simulate``."""
    from drillstring.build import build_model
    from drillstring.run import result_of

    km = build_model(config, t_end)
    start = time.perf_counter()
    sol = cvode(km, t_end, rtol=rtol, output_rate=float(config.output_rate), **kw)
    sol.stats["wall_time"] = time.perf_counter() - start
    sol.stats["method"] = "cvode"
    return result_of(config, km, sol, t_end, rtol, "cvode")


def fitted_model(folder: Path) -> Path:
    """The case study's fitted damping model: its own stages design → fit into ``folder``."""
    from drillstring.casestudy.cfd_source import default_source
    from drillstring.casestudy.pipeline import DAMPER_MODEL, Settings, run_casestudy

    run_casestudy(Settings.make(folder, source=default_source(), force=True),
                  stages=("design", "traces", "responses", "fit"))
    damper = folder / DAMPER_MODEL
    return damper if damper.is_file() else folder / "zeta_model.json"


def cases(model: Path | None, only: str, folder: Path) -> dict:
    """name → (config, t_end): the reference case (without and with added mass) and the case
    study's 120 rpm model case (its model fitted into ``folder`` unless ``model`` is given)."""
    from drillstring import presets
    from drillstring.casestudy.simulations import case_config
    from drillstring.config import apply_overrides

    out = {}
    if only in ("all", "reference"):
        ref = presets.reference_2022(fluid="constant")
        out["reference"] = (ref, 30.0)
        out["reference+added-mass"] = (
            apply_overrides(ref, {"models.added_mass": "potential"}), 30.0)
    if only in ("all", "120rpm"):
        if model is None:
            model = fitted_model(folder)
        out["120rpm"] = (case_config("model", model, 120.0, 20.0), 20.0)
    return out


def _timed(run):
    """(wall s, CPU s, result) of ``run()``."""
    w, c = time.perf_counter(), time.process_time()
    res = run()
    return time.perf_counter() - w, time.process_time() - c, res


def compare(cfgs: dict, repeat: int, steps: tuple[float, ...], variants: tuple[str, ...],
            rtol: float = 1e-5, after: float = 5.0) -> None:
    """Run every integrator on every case, interleaved ``repeat`` times; print the ratios."""
    import warnings

    from drillstring import simulate
    from drillstring.errors import AccuracyWarning, ModelRangeWarning

    bench_dir = str(Path(__file__).resolve().parent)
    if bench_dir not in sys.path:
        sys.path.insert(0, bench_dir)
    from simulate import METRICS, load, worst_difference

    smooth = tuple(m for m in METRICS if not m.startswith("contact_"))

    runners = {}
    for name, (cfg, t_end) in cfgs.items():
        runs = {"rosw": lambda c=cfg, t=t_end: simulate(c, t_end=t, rtol=rtol)}
        for h in steps:
            runs[f"rosw-fixed {h * 1e3:g} ms"] = \
                lambda c=cfg, t=t_end, h=h: simulate(c, t_end=t, method="rosw-fixed", h=h)
        for v in variants:
            jac, roots = VARIANTS[v]
            runs[f"cvode {v}"] = lambda c=cfg, t=t_end, j=jac, r=roots: cvode_result(
                c, t, rtol=rtol, jacobian=j, roots=r)
        runners[name] = runs
    # warm-up: compile or load every kernel (and the CVODE adapter) once, untimed
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelRangeWarning)
        for cfg, _ in cfgs.values():
            simulate(cfg, t_end=0.05)
            simulate(cfg, t_end=0.05, method="rosw-fixed")
            cvode_result(cfg, 0.05)
    print(f"load average (1, 5, 15 min) before: {load()}; {os.cpu_count()} cores; "
          f"{repeat} interleaved rounds; rtol = atol = {rtol:g}")
    walls = {(c, r): [] for c in runners for r in runners[c]}
    cpus = {k: [] for k in walls}
    results = {}
    for _ in range(repeat):
        for case, runs in runners.items():
            for label, run in runs.items():
                with warnings.catch_warnings():
                    # the fast scheme's contact-rich warning and the fitted model's range
                    # warnings (R beyond 100 % of critical at the pulse) are expected here
                    warnings.simplefilter("ignore", AccuracyWarning)
                    warnings.simplefilter("ignore", ModelRangeWarning)
                    w, c, res = _timed(run)
                walls[case, label].append(w)
                cpus[case, label].append(c)
                results[case, label] = res
    for case, (_, t_end) in cfgs.items():
        ref = results[case, "rosw"]
        m_ref = ref.metrics(after=after)
        best_ref = min(cpus[case, "rosw"])
        print(f"\ncase {case}: {t_end:g} s simulated; times in CPU s (wall s), best of "
              f"{repeat} (median); real-time factor = simulated s / best CPU s")
        for label in runners[case]:
            res, c, w = results[case, label], cpus[case, label], walls[case, label]
            st = res.stats
            work = (f"{st['steps']} steps, {st['rejected']} rejected, {st['jacobians']} "
                    f"Jacobians, {st['factorizations']} LU" if label.startswith("rosw")
                    else f"{st['cvode_rhs']} rhs + {st['jacobian_rhs']} in Jacobians + "
                         f"{st['root_rhs']} in roots, {st['jacobians']} Jacobians"
                         + (f", {st['contact_onsets_located']} onsets and "
                            f"{st['contact_releases_located']} releases located"
                            if label.endswith("roots") else ""))
            diff = ""
            if label.startswith("rosw-fixed"):
                key, worst = worst_difference(m_ref, res.metrics(after=after))
                diff = f"; worst metric vs rosw {100 * worst:.2f} % ({key})"
            elif label != "rosw":
                # CVODE's contact totals come from the 100 Hz samples, not from every step as
                # the project's integrators keep them: a different quantity (short contacts
                # fall between samples), so only the other metrics are compared; with root
                # finding, its located onsets against rosw's count
                key, worst = worst_difference(m_ref, res.metrics(after=after), smooth)
                diff = f"; worst non-contact metric vs rosw {100 * worst:.2f} % ({key})"
                if label.endswith("roots"):
                    late = int((st["contact_onset_times"] >= after).sum())
                    diff += (f"; onsets after {after:g} s: {late} located, rosw "
                             f"{m_ref['contact_count']:.0f}")
            print(f"  {label:22s} {min(c):7.3f} s ({min(w):.3f}), median "
                  f"{statistics.median(c):.3f} ({statistics.median(w):.3f}); real-time factor "
                  f"{t_end / min(c):6.1f}; {min(c) / best_ref:5.2f}x rosw's time; "
                  f"{work}{diff}")
    print(f"\nload average after: {load()}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", choices=("all", "reference", "120rpm"), default="all")
    ap.add_argument("--model", type=Path, default=None,
                    help="damping model of the 120 rpm case (default: fitted by the case "
                         "study's stages on the shipped data)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--steps", default="4e-3,2e-3",
                    help="fixed steps (s) of the fast scheme, comma separated")
    ap.add_argument("--variants", default=",".join(VARIANTS),
                    help=f"CVODE settings, comma separated, of {list(VARIANTS)}")
    args = ap.parse_args(argv)
    variants = tuple(v for v in args.variants.split(",") if v)
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        raise SystemExit(f"--variants {unknown}: use some of {list(VARIANTS)}")
    steps = tuple(float(x) for x in args.steps.split(",") if x)
    with tempfile.TemporaryDirectory(prefix="cvode-peer-") as folder:
        compare(cases(args.model, args.case, Path(folder)), max(1, args.repeat), steps,
                variants)


if __name__ == "__main__":
    main()
