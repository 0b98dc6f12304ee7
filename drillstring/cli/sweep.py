"""``drillrsm sweep``: many simulations on Dask, resumable, with optional uncertainty.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="drillrsm").add_subparsers()
>>> register(sub).prog
'drillrsm sweep'
>>> parse_assignment("contact.stiffness=1e6")
('contact.stiffness', 1000000.0)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rsm.cli.options import DeprecatedAlias, add_progress, show_progress

PRESETS = ("reference-2022", "corrected")
#: Override names the uncertainty samples set (dotted paths of StringConfig).
MODEL_FIELDS = {"damping": "models.damping_model", "drag": "models.drag_model"}


def parse_assignment(text: str) -> tuple[str, object]:
    """``NAME=VALUE`` with VALUE parsed as a number or boolean when it is one."""
    from drillstring.sweeps.grid import parse_value

    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: write NAME=VALUE, e.g. rho=1200")
    return name.strip(), parse_value(value)


def parse_grid_option(text: str) -> str:
    """One ``--grid NAME=VALUES``; the older ``a=1,2,b=3`` (several names in one option, the
    comma separating both names and values) still parses, with a warning.

    >>> parse_grid_option("rpm=30:90:30")
    'rpm=30:90:30'
    """
    if text.count("=") > 1:
        print(f"drillrsm sweep: warning: --grid {text!r} names several parameters; write one "
              "--grid per parameter (e.g. --grid rpm=30:90:30 --grid rho=1000,1200), where "
              "the comma separates values only", file=sys.stderr)
    return text


def parse_range(text: str) -> tuple[str, tuple[float, float]]:
    """``NAME=LOW:HIGH`` for --sample-range."""
    name, sep, value = text.partition("=")
    try:
        low, high = (float(v) for v in value.split(":"))
    except ValueError:
        sep = ""
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: write NAME=LOW:HIGH, e.g. tau=0:10")
    return name.strip(), (low, high)


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``sweep`` parser to the ``drillrsm`` subcommands."""
    p = subparsers.add_parser(
        "sweep",
        help="run many simulations (grid, samples, uncertainty) on Dask into a Parquet store",
        description="Simulate a preset at every point of a grid and/or of space-filling samples, "
        "each point a Dask task, each finished point written at once to a Parquet store keyed "
        "by the SHA-256 of its full configuration. Re-running resumes: stored points are "
        "skipped, so a killed sweep loses only its in-flight points. Failed points are stored "
        "with their error and the sweep goes on. Exit status 0 when every point succeeded, 1 "
        "when some failed, 2 for bad input.",
        epilog="Units are those of the configuration fields: rpm in rev/min, rho kg/m^3, tau Pa,\n"
        "kappa Pa*s^n, v m/s, t_end s, zeta percent.\n\n"
        "examples:\n"
        "  drillrsm sweep --grid rpm=30:120:10 --grid rho=1000,1200 --set t_end=20 \\\n"
        "      -o store/ --report store/report.html\n"
        "  drillrsm sweep --grid rpm=30,50 --t-end 5 --draws 20 \\\n"
        "      --damping zeta_model.json -o store-uq/ --report uncertainty.html\n"
        "  drillrsm sweep spec.toml -o store/ --scheduler tcp://10.0.0.5:8786",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", nargs="?", type=Path, metavar="SPEC.toml",
                   help="sweep spec file: preset, t_end, [base], [grid], [samples], "
                   "[uncertainty], [run] tables (see drillstring.sweeps.grid.load_spec); "
                   "options given here override it")
    p.add_argument("--grid", action="append", default=[], type=parse_grid_option,
                   metavar="NAME=VALUES",
                   help="one swept parameter: NAME=v1,v2,... or NAME=START:STOP:STEP (STOP "
                   "included); repeat the option per parameter (--grid rpm=30:120:10 --grid "
                   "rho=1000,1200); the full factorial runs")
    p.add_argument("-o", "--output", "--store", dest="store", type=Path, required=True,
                   metavar="DIR", help="the sweep store directory (created; reused to resume)")
    p.add_argument("--preset", choices=PRESETS, default=None,
                   help="base configuration (default: the spec's, else reference-2022)")
    p.add_argument("--set", dest="overrides", action="append", type=parse_assignment,
                   default=[], metavar="NAME=VALUE",
                   help="fixed override of the base configuration, by short name (rpm, rho, "
                   "tau, kappa, v, t_end, zeta, ...) or dotted path (contact.stiffness); "
                   "repeatable")
    p.add_argument("--t-end", type=float, metavar="S",
                   help="simulated time per point, s (same as --set t_end=S)")
    p.add_argument("--samples", type=int, metavar="N",
                   help="add N space-filling samples over the --sample-range boxes (each "
                   "combined with every grid point)")
    p.add_argument("--sample-range", action="append", type=parse_range, default=[],
                   metavar="NAME=LOW:HIGH", help="range of a sampled parameter; repeatable")
    p.add_argument("--sample-method", choices=("lhs", "random"), default="lhs",
                   help="Latin hypercube (default) or independent uniform samples")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the samples and the uncertainty draws (default: the spec's, "
                   "else 0); the same seed gives the same points, so a run resumes")
    p.add_argument("--scheduler", metavar="ADDR",
                   help="tcp://host:8786 to use an existing Dask cluster (connecting to another "
                   "machine happens only with this option), 'processes' for a local cluster "
                   "(the default: workers bound to 127.0.0.1), 'serial' to run in this process")
    p.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                   help="longest wait in s for the scheduler given by --scheduler (default 10); "
                   "the address is checked and connected to before the store is created")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the local cluster (default: the machine's cores)")
    p.add_argument("--draws", type=int, metavar="N",
                   help="propagate fit uncertainty: N draws (a count, not a percentage) of the "
                   "--damping/--drag MODEL.json coefficients from their fitted covariance, "
                   "simulated at every point; reports median and interval per point")
    p.add_argument("--uncertainty", dest="draws", type=int, action=DeprecatedAlias,
                   new="--draws", metavar="N", help=argparse.SUPPRESS)
    p.add_argument("--damping", metavar="SPEC",
                   help="lateral damping of every point, as in drillrsm simulate: fixed:R "
                   "(N*s/m), zeta:PERCENT, eq6, MODEL.json or py:MODULE.py; a MODEL.json written "
                   "by drillrsm fit (with covariance_coded) is what --draws samples. "
                   "Default: the preset's (eq6)")
    p.add_argument("--drag", metavar="SPEC",
                   help="axial drag of every point, as in drillrsm simulate: none, eq7, "
                   "MODEL.json or py:MODULE.py (a MODEL.json is sampled by --draws). "
                   "Default: the preset's (eq7)")
    for kind in ("damping", "drag"):
        p.add_argument(f"--{kind}-model", dest=kind, action=DeprecatedAlias, new=f"--{kind}",
                       metavar="JSON", help=f"deprecated name of --{kind}")
    p.add_argument("--level", type=float, default=None,
                   help="central interval level of --draws (default: the spec's, else "
                   "0.95)")
    p.add_argument("--series", action="store_true",
                   help="also store every point's time series (series/<point_id>.parquet); "
                   "plain sweeps only")
    p.add_argument("--resume", action=argparse.BooleanOptionalAction, default=True,
                   help="skip points already stored (default); --no-resume recomputes them "
                   "and needs --force when some are stored")
    p.add_argument("--force", action="store_true",
                   help="allow --no-resume to replace stored points and --report to overwrite")
    p.add_argument("--report", type=Path, metavar="PATH.html",
                   help="write an HTML report with PNG figures beside it")
    add_progress(p)
    p.set_defaults(func=run)
    return p


def _base_config(preset: str, overrides: dict, sources: dict):
    from drillstring import presets
    from drillstring.config import apply_overrides

    config = getattr(presets, preset.replace("-", "_"))(**sources)
    return apply_overrides(config, overrides) if overrides else config


def run(args: argparse.Namespace) -> int:
    from drillstring.errors import SimulationError
    from drillstring.sweeps.grid import combine, grid_points, load_spec, parse_grid, sample_points

    spec = load_spec(args.spec) if args.spec else {"preset": "reference-2022", "base": {},
                                                   "points": [{}], "uncertainty": {}, "run": {}}
    overrides = dict(spec["base"])
    overrides.update(dict(args.overrides))
    if args.t_end is not None:
        overrides["t_end"] = args.t_end
    from drillstring.cli.simulate import model_source

    models, sources = {}, {}
    unc = spec["uncertainty"]
    for kind, field in MODEL_FIELDS.items():
        text = getattr(args, kind) or unc.get(kind)
        source = None if text is None else model_source(str(text))
        if isinstance(source, Path) and source.suffix.lower() == ".json":
            from rsm.model import ResponseModel

            models[field] = ResponseModel.load(source)
        elif text is not None:
            sources[kind] = source
    if MODEL_FIELDS["damping"] in models:
        overrides["models.damping"] = "model"
    for field, model in models.items():
        overrides[field] = model
    config = _base_config(args.preset or spec["preset"], overrides, sources)

    points = spec["points"]
    if args.grid:
        points = combine(points, grid_points(parse_grid(args.grid)))
    if args.samples:
        if not args.sample_range:
            raise SimulationError("--samples needs at least one --sample-range NAME=LOW:HIGH")
        points = combine(points, sample_points(dict(args.sample_range), args.samples,
                                               args.sample_method, args.seed or 0))
    run_opts = spec["run"]
    common = dict(store=args.store, points=points,
                  scheduler=args.scheduler or run_opts.get("scheduler"),
                  workers=args.workers if args.workers is not None else run_opts.get("workers"),
                  resume=args.resume, force=args.force, progress=show_progress(args),
                  connect_timeout=args.connect_timeout)
    n_unc = args.draws if args.draws is not None else unc.get("n")
    if n_unc:
        if not models:
            raise SimulationError(
                "--draws needs a fitted model to sample: --damping and/or "
                "--drag MODEL.json (or damping/drag in the spec's [uncertainty] table)"
            )
        if args.series:
            raise SimulationError("--series applies to plain sweeps, not to --draws "
                                  "(uncertainty) runs")
        from drillstring.sweeps.uncertainty import propagate

        seed = args.seed if args.seed is not None else int(unc.get("seed", 0))
        level = args.level if args.level is not None else float(unc.get("level", 0.95))
        result = propagate(config, models, int(n_unc), seed=seed, level=level, **common)
        summary = result.sweep.summary
        intervals = result.intervals()
        print(intervals.to_string(index=False, float_format=lambda v: f"{v:.6g}"))
    else:
        from drillstring.sweeps.runner import sweep

        result = sweep(config, series=args.series or bool(run_opts.get("series")), **common)
        summary = result.summary
    print(f"drillrsm sweep: {args.store}: {summary}")
    if args.report:
        from drillstring.sweeps.report import run_facts, write_report

        about = run_facts(config, args.preset or spec["preset"], result.parameters)
        for kind in models if n_unc else ():
            key = "Damping" if kind == MODEL_FIELDS["damping"] else "Drag"
            about[key] += f"; {int(n_unc)} coefficient draws from its fitted covariance"
        page = write_report(result, args.report, force=args.force, about=about)
        print(f"drillrsm sweep: report {page}")
    if summary.failed:
        print(f"drillrsm sweep: {summary.failed} point(s) failed; their errors are in the store "
              "(status 'failed'); fix and re-run to retry only those", file=sys.stderr)
        return 1
    return 0
