"""Benchmark: 30 s of the reference DampingModel case with constant fluid inputs.

Prints wall time and real-time factor (simulated s per wall s, JIT compile
excluded by a warm-up run) of

* the error-controlled reference (compiled ROS34PW2 Rosenbrock-W, band
  Jacobian, rtol = atol = 1e-5 as in 20-sim),
* the baseline ``scipy.integrate.solve_ivp(method="BDF")`` with the same
  compiled right-hand side and scipy's dense finite-difference Jacobian,
  measured in the same run (``--baseline-t-end`` shortens it; both are then
  compared over that span, which starts with the same start-up transient),
* the fast scheme (the same stepper at fixed steps), with the largest
  relative difference of the case-study metrics against the reference.

Usage: ``python bench/simulate.py [--t-end 30] [--baseline-t-end 30] [--steps 2e-3,4e-3]
[--fluid constant|noise] [--repeat 5] [--record DIR | --compare DIR | --added-mass |
--peer cvode]``.
Timings depend on the machine's load (printed before and after); the best and the median
of ``--repeat`` runs are reported.

``--closure`` instead measures what a compiled law costs against the array path: the
same polynomial damping and drag (ζ = 2 + 0.1·d_min[mm] + 0.002·ρ, F_a = 50 + 2·v) once as
model arrays and once as hand-written numba laws (:class:`drillstring.fluid_law.FluidLaw`,
called through a function pointer), runs interleaved, reporting the wall
time per step of the fast scheme and per right-hand-side evaluation.

``--record DIR`` saves the recorded cases (DampingModel and FixedDamping with constant and
with the seeded random inputs, 30 s, ``rosw`` and ``rosw-fixed``; the corrected preset at
120 rpm, 10 s) as states, signals and integrator counters in DIR; ``--compare DIR`` runs
them again and reports, case by case, whether the results are bit-identical to DIR's (a
kernel change that must not change results is checked this way: record on main, compare
on the branch).

``--added-mass`` instead measures what the fluid's added mass costs: the reference case
(DampingModel, constant fluid) as published and with each element's lateral added mass —
the potential-flow C_m, and a coefficient model C_m(b/a, β) of the kernel's dimensionless
groups — runs interleaved, both methods, CPU time per run and per right-hand-side
evaluation (the whole run's cost over its evaluations) and of the right-hand side alone,
with the ratios to the run without added mass (the added mass changes the dynamics, so the
step counts differ: compare the cost per evaluation). It also counts the evaluations after
the start-up (from 10 s on: the counts of a 10 s run subtracted from the whole run's, which
are deterministic) and gives the CPU ratio they imply there, evaluations × cost per
evaluation: the start-up's transient rings a lightly damped axial mode harder with the
added mass, whose resolution costs the error-controlled method its extra steps
(``drillstring/docs/benchmarks.md``).

``--peer cvode`` instead runs the same cases through SUNDIALS CVODE (scikit-sundae, a
bench/test extra) interleaved with the project's integrators, ratios printed
(``bench/cvode_peer.py``, whose options follow: ``--peer cvode --repeat 3 --case 120rpm``).

``--cases DIR`` instead runs the four reference cases of the 20-sim files
(DampingModel and FixedDamping, 30 s with constant fluid and 100 s with the
seeded random inputs), saving each result as Parquet and the file's plots
(joint-13 bending moment, hook load, element-11 contact) as PNG in DIR.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from drillstring import SimulationError, presets, simulate

#: Case-study metrics compared between the fast scheme and the reference (SimulationResult.metrics).
METRICS = ("hook_load_mean", "hook_load_std", "wob_mean", "wob_std", "bending_moment_j5_std",
           "bending_moment_j10_std", "bending_moment_j10_p2p", "bending_moment_j13_std",
           "bending_moment_j13_p2p", "bending_moment_j20_std", "contact_count", "contact_impulse",
           "contact_duration", "contact_peak")


def timed(config, t_end, repeat, **kw):
    """(best, median) wall time (s) of ``repeat`` runs and the last result."""
    walls, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = simulate(config, t_end=t_end, **kw)
        walls.append(time.perf_counter() - start)
    return min(walls), statistics.median(walls), result


def worst_difference(ref: dict, other: dict, after_keys=METRICS) -> tuple[str, float]:
    worst, name = 0.0, ""
    for key in after_keys:
        a, b = ref[key], other[key]
        diff = abs(b - a) / abs(a) if a != 0 else abs(b)
        if diff > worst:
            worst, name = diff, key
    return name, worst


PLOTS = ("bending_moment_j13_x", "hook_load", "contact_force_e11_a_x")


def reference_cases(folder) -> None:
    from pathlib import Path

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    for case, damping, drag, buoyancy in (("dm", "eq6", "eq7", True),
                                          ("fd", 10000.0, None, False)):
        for fluid, t_end in (("constant", 30.0), ("noise", 100.0)):
            cfg = presets.reference_2022(damping=damping, drag=drag, buoyancy=buoyancy,
                                         fluid=fluid)
            start = time.perf_counter()
            res = simulate(cfg, t_end=t_end, progress=True)
            wall = time.perf_counter() - start
            stem = f"{case}_{fluid}_{t_end:g}s"
            res.save(out / f"{stem}.parquet", force=True)
            res.plot(PLOTS, path=out / f"{stem}.png", force=True)
            m = res.metrics(after=5.0)
            print(f"{stem}: wall {wall:.1f} s (real-time factor {t_end / wall:.1f}); hook load "
                  f"mean {m['hook_load_mean']:.0f} N, std {m['hook_load_std']:.0f} N; joint-13 "
                  f"bending std {m['bending_moment_j13_std']:.1f} N*m; contacts "
                  f"{m['contact_count']:g}")


def recorded_cases() -> dict:
    """The cases a kernel change must reproduce bit for bit: name → (config, method, t_end)."""
    from drillstring.config import apply_overrides

    out = {}
    for case, damping, drag, buoyancy in (("dm", "eq6", "eq7", True),
                                          ("fd", 10000.0, None, False)):
        for fluid in ("constant", "noise"):
            cfg = presets.reference_2022(damping=damping, drag=drag, buoyancy=buoyancy,
                                         fluid=fluid)
            for method in ("rosw", "rosw-fixed"):
                out[f"{case}_{fluid}_{method}"] = (cfg, method, 30.0)
    fast = apply_overrides(presets.corrected(fluid="noise"), {"rpm": 120})
    for method in ("rosw", "rosw-fixed"):
        out[f"corrected_noise_120rpm_{method}"] = (fast, method, 10.0)
    return out


#: Integrator counters compared along with the states and signals.
COUNTERS = ("steps", "rejected", "jacobians", "factorizations", "rhs_evaluations")


def record(folder, compare: bool) -> int:
    """Save the recorded cases into ``folder`` or compare with it; the number that differ."""
    from pathlib import Path

    import numpy as np

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    differ = 0
    for name, (cfg, method, t_end) in recorded_cases().items():
        res = simulate(cfg, t_end=t_end, method=method)
        y, sig = res.states, res.signals
        counters = np.array([res.stats[k] for k in COUNTERS], dtype=float)
        path = out / f"{name}.npz"
        if not compare:
            np.savez(path, y=y, sig=sig.to_numpy(), names=np.array(sig.columns, dtype=str),
                     counters=counters)
            print(f"{name}: recorded {y.shape[0]} samples, counters "
                  f"{dict(zip(COUNTERS, counters.astype(int).tolist()))}")
            continue
        ref = np.load(path)
        # signals compared by name: a new signal column is reported, not a difference
        names = [str(c) for c in ref["names"]]
        added = [c for c in sig.columns if c not in names]
        same = ref["y"].shape == y.shape and np.array_equal(ref["y"], y) and all(
            c in sig.columns for c in names) and np.array_equal(
            ref["sig"], sig[names].to_numpy(), equal_nan=True) and np.array_equal(
            ref["counters"], counters)
        if same:
            print(f"{name}: bit-identical" + (f" (new signals: {len(added)}, e.g. "
                                             f"{added[0]})" if added else ""))
            continue
        differ += 1
        gap = (f"largest state difference {np.max(np.abs(ref['y'] - y)):.3g}"
               if ref["y"].shape == y.shape else f"shape {ref['y'].shape} vs {y.shape}")
        print(f"{name}: DIFFERENT ({gap}; counters {ref['counters'].astype(int).tolist()} vs "
              f"{counters.astype(int).tolist()})")
    return differ


def added_mass_overhead(t_end: float, repeat: int) -> None:
    import numpy as np

    from drillstring.build import build_model
    from drillstring.config import apply_overrides
    from drillstring.kernel.rhs import rhs
    from rsm.factors import Factor
    from rsm.model import ResponseModel

    c_m = ResponseModel(
        factors=(Factor("radius_ratio", 1.2, 2.0, "1"), Factor("stokes", 1.0, 1.0e6, "1")),
        response="C_m", response_unit="1", terms=("Intercept", "radius_ratio", "stokes"),
        coefficients_actual={"Intercept": 4.6, "radius_ratio": -1.4, "stokes": 1.0e-7})
    base = presets.reference_2022(fluid="constant")
    cfgs = {"published": base,
            "potential": apply_overrides(base, {"models.added_mass": "potential"}),
            "C_m model": apply_overrides(base, {"models.added_mass": c_m})}
    methods = ("rosw", "rosw-fixed")
    for cfg in cfgs.values():
        for method in methods:
            simulate(cfg, t_end=0.05, method=method)
    print(f"load average before: {load()}; {repeat} interleaved rounds, {t_end:g} s, "
          "reference-2022 DampingModel, constant fluid; CPU time of this process (less "
          "sensitive to the machine's load than wall time), best of the rounds")
    cpu = {(k, m): [] for k in cfgs for m in methods}
    rhs_us: dict[str, list[float]] = {k: [] for k in cfgs}
    stats = {}
    for _ in range(repeat):
        for name, cfg in cfgs.items():
            for method in methods:
                start = time.process_time()
                res = simulate(cfg, t_end=t_end, method=method)
                cpu[name, method].append(time.process_time() - start)
                stats[name, method] = res.stats
            km = build_model(cfg, 1.0)
            data, y = km.data(), res.states[-1].copy()
            dy = np.empty(km.n_states)
            start = time.process_time()
            for _ in range(20000):
                rhs(0.5, y, dy, km.model, data)
            rhs_us[name].append((time.process_time() - start) / 20000 * 1e6)
    for method in methods:
        ref = min(cpu["published", method]) / stats["published", method]["rhs_evaluations"]
        for name in cfgs:
            best, st = min(cpu[name, method]), stats[name, method]
            per_rhs = best / st["rhs_evaluations"]
            print(f"{method:10s} {name:9s}: CPU {best:.3f} s (median "
                  f"{statistics.median(cpu[name, method]):.3f} s), {st['steps']} steps, "
                  f"{st['rhs_evaluations']} rhs; CPU / published "
                  f"{best / min(cpu['published', method]):.3f}, per rhs evaluation "
                  f"{per_rhs / ref:.3f}")
    settled = {(k, m): simulate(cfg, t_end=10.0, method=m).stats for k, cfg in cfgs.items()
               for m in methods}
    for method in methods:
        ref = min(cpu["published", method]) / stats["published", method]["rhs_evaluations"]
        late_ref = (stats["published", method]["rhs_evaluations"]
                    - settled["published", method]["rhs_evaluations"])
        for name in cfgs:
            st, early = stats[name, method], settled[name, method]
            late = st["rhs_evaluations"] - early["rhs_evaluations"]
            per_rhs = min(cpu[name, method]) / st["rhs_evaluations"] / ref
            print(f"{method:10s} {name:9s} after 10 s: {st['steps'] - early['steps']} steps, "
                  f"{late} rhs ({late / late_ref:.3f} of published); CPU / published there "
                  f"{late / late_ref * per_rhs:.3f}")
    for name in cfgs:
        print(f"rhs alone {name:9s}: {min(rhs_us[name]):.3f} us/call (median "
              f"{statistics.median(rhs_us[name]):.3f}); / published "
              f"{min(rhs_us[name]) / min(rhs_us['published']):.3f}")
    print(f"load average after: {load()}")


def closure_overhead(t_end: float, repeat: int) -> None:
    import numba
    import numpy as np

    from drillstring.build import build_model
    from drillstring.config import apply_overrides
    from drillstring.fluid_law import FluidLaw
    from drillstring.kernel.rhs import rhs
    from rsm.factors import Factor
    from rsm.model import ResponseModel

    zeta = ResponseModel(
        factors=(Factor("dmin", 0, 40, "mm"), Factor("rho", 0, 1500, "kg/m^3")),
        response="zeta", response_unit="%", terms=("Intercept", "dmin", "rho"),
        coefficients_actual={"Intercept": 2.0, "dmin": 0.1, "rho": 0.002})
    drag = ResponseModel(factors=(Factor("v", 0, 1.5, "m/s"),), response="F_axial",
                         response_unit="N", terms=("Intercept", "v"),
                         coefficients_actual={"Intercept": 50.0, "v": 2.0})
    zeta_law = numba.njit(lambda d, tau, kappa, rho, v: 0.1 * d + (2.0 + 0.002 * rho))
    drag_law = numba.njit(lambda d, tau, kappa, rho, v: 50.0 + 2.0 * v)
    cases = {"arrays": (zeta, drag),
             "law": (FluidLaw(zeta_law, "%", {"dmin": "mm"}), FluidLaw(drag_law, "N"))}
    cfgs = {k: apply_overrides(presets.reference_2022(damping=d, drag=f, fluid="constant"),
                               {"models.model_units": "declared"}) for k, (d, f) in cases.items()}
    walls: dict[str, list[float]] = {k: [] for k in cfgs}
    rhs_us: dict[str, list[float]] = {k: [] for k in cfgs}
    steps = {}
    for cfg in cfgs.values():
        simulate(cfg, t_end=0.05, method="rosw-fixed")
    print(f"load average before: {load()}; {repeat} interleaved rounds, rosw-fixed h=4 ms, "
          f"{t_end:g} s, constant fluid")
    for _ in range(repeat):
        for name, cfg in cfgs.items():
            start = time.perf_counter()
            res = simulate(cfg, t_end=t_end, method="rosw-fixed")
            walls[name].append(time.perf_counter() - start)
            steps[name] = res.stats["steps"]
            km = build_model(cfg, 1.0)
            data, y = km.data(), res.states[-1].copy()
            dy = np.empty(km.n_states)
            start = time.perf_counter()
            for _ in range(5000):
                rhs(0.5, y, dy, km.model, data)
            rhs_us[name].append((time.perf_counter() - start) / 5000 * 1e6)
    per_step = {k: 1e6 * min(w) / steps[k] for k, w in walls.items()}
    for name in cfgs:
        print(f"{name}: best wall {min(walls[name]):.2f} s (median "
              f"{statistics.median(walls[name]):.2f} s), {steps[name]} steps, "
              f"{per_step[name]:.1f} us/step; rhs {min(rhs_us[name]):.2f} us/call (median "
              f"{statistics.median(rhs_us[name]):.2f})")
    print(f"law / arrays: per step {per_step['law'] / per_step['arrays']:.3f}, per rhs "
          f"{min(rhs_us['law']) / min(rhs_us['arrays']):.3f}; same steps: "
          f"{steps['law'] == steps['arrays']}")
    print(f"load average after: {load()}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--t-end", type=float, default=30.0)
    ap.add_argument("--baseline-t-end", type=float, default=None,
                    help="simulated span of the scipy baseline (default: --t-end)")
    ap.add_argument("--steps", default="2e-3,4e-3,8e-3",
                    help="fixed steps (s) of the fast scheme, comma separated")
    ap.add_argument("--after", type=float, default=5.0, help="metrics from this time on (s)")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--fluid", choices=("constant", "noise"), default="constant",
                    help="fluid inputs: the constant case (the benchmark) or the reference's "
                         "seeded random inputs (contacts after 5 s)")
    ap.add_argument("--added-mass", action="store_true",
                    help="measure the reference case with the fluid's added mass instead")
    ap.add_argument("--record", metavar="DIR",
                    help="save the recorded cases (states, signals, counters) into DIR")
    ap.add_argument("--compare", metavar="DIR",
                    help="run the recorded cases and compare them bit for bit with DIR")
    ap.add_argument("--cases", metavar="DIR",
                    help="run the four reference cases into DIR instead of the benchmark")
    ap.add_argument("--closure", action="store_true",
                    help="measure a compiled law against the array path instead")
    ap.add_argument("--peer", choices=("cvode",),
                    help="run the cases through SUNDIALS CVODE too (bench/cvode_peer.py; its "
                         "options follow)")
    args, rest = ap.parse_known_args()
    if args.peer:
        from cvode_peer import main as peer_main

        peer_main([*rest, "--repeat", str(args.repeat), "--steps", args.steps])
        return
    if rest:
        ap.error(f"unrecognized arguments: {' '.join(rest)}")
    if args.record or args.compare:
        raise SystemExit(1 if record(args.record or args.compare, bool(args.compare)) else 0)
    if args.cases:
        reference_cases(args.cases)
        return
    if args.closure:
        closure_overhead(args.t_end, max(args.repeat, 3))
        return
    if args.added_mass:
        added_mass_overhead(args.t_end, max(args.repeat, 3))
        return
    cfg = presets.reference_2022(fluid=args.fluid)
    simulate(cfg, t_end=0.05)
    simulate(cfg, t_end=0.05, method="rosw-fixed", h=1e-3)
    print(f"load average (1, 5, 15 min) before: {load()}; {os.cpu_count()} cores; "
          f"best and median of {args.repeat} runs")
    wall, median, ref = timed(cfg, args.t_end, args.repeat)
    m_ref = ref.metrics(after=args.after)
    fluid = "constant fluid (tau=5 Pa, kappa=1, rho=1000, v=0.75)" if args.fluid == "constant" \
        else "the reference's seeded random fluid inputs"
    print(f"case: reference-2022 DampingModel, {fluid}, {args.t_end:g} s")
    print(f"reference rosw rtol=1e-5: wall {wall:.2f} s (median {median:.2f} s), real-time "
          f"factor {args.t_end / wall:.1f} (median {args.t_end / median:.1f}), "
          f"{ref.stats['steps']} steps, {ref.stats['rejected']} rejected, "
          f"{ref.stats['jacobians']} Jacobians")
    span = args.baseline_t_end or args.t_end
    if span < args.t_end:
        wall_short, _, _ = timed(cfg, span, args.repeat)
    else:
        wall_short = wall
    start = time.perf_counter()
    try:
        base = simulate(cfg, t_end=span, method="bdf-dense")
    except SimulationError as exc:
        print(f"baseline scipy BDF dense-FD Jacobian over {span:g} s FAILED after "
              f"{time.perf_counter() - start:.1f} s wall: {exc}; no ratio (try a shorter "
              "--baseline-t-end)")
    else:
        wall_base = time.perf_counter() - start
        print(f"baseline scipy BDF dense-FD Jacobian over {span:g} s: wall {wall_base:.2f} s, "
              f"real-time factor {span / wall_base:.2f}, {base.stats['rhs_evaluations']} rhs "
              f"calls; reference over the same span {wall_short:.2f} s -> speed-up "
              f"{wall_base / wall_short:.1f}x")
    for h in (float(x) for x in args.steps.split(",")):
        wall_fast, median_fast, fast = timed(cfg, args.t_end, args.repeat, method="rosw-fixed",
                                             h=h)
        name, diff = worst_difference(m_ref, fast.metrics(after=args.after))
        print(f"fast rosw-fixed h={h:g} s: wall {wall_fast:.2f} s (median {median_fast:.2f} s), "
              f"real-time factor {args.t_end / wall_fast:.1f} (median "
              f"{args.t_end / median_fast:.1f}), {wall / wall_fast:.1f}x the reference, "
              f"{fast.stats['steps']} steps, {fast.stats['jacobians']} Jacobians, "
              f"{fast.stats['contact_steps_split']} contact steps split; worst metric "
              f"difference {100 * diff:.2f} % ({name})")
    print("reference metrics:", {k: round(m_ref[k], 3) for k in METRICS})
    zero = [k for k in METRICS if m_ref[k] == 0.0]
    if zero:
        print(f"zero in the reference after {args.after:g} s (compared in absolute terms): "
              f"{', '.join(zero)}")
    print(f"load average after: {load()}")


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


if __name__ == "__main__":
    main()
