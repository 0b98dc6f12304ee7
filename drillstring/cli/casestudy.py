"""``drillrsm casestudy``: the paper's whole pipeline on bundled data, ending in a report.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="drillrsm").add_subparsers()
>>> register(sub).prog
'drillrsm casestudy'
>>> parse_rpm("30, 50,95.5")
(30.0, 50.0, 95.5)
"""

from __future__ import annotations

import argparse
from pathlib import Path

from drillstring.casestudy import STAGES
from rsm.cli.options import add_progress, add_unit_option, show_progress

DEFAULT_OUTPUT = "casestudy-output"


def parse_rpm(text: str) -> tuple[float, ...]:
    """Comma-separated rotary speeds in rpm, each positive."""
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"--rpm {text!r}: give numbers like 30,50,95.5") from exc
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"--rpm {text!r}: give one or more positive speeds")
    return values


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``casestudy`` parser to the ``drillrsm`` subcommands."""
    p = subparsers.add_parser(
        "casestudy",
        help="run the whole case study (design → traces → ζ → refit → code → simulate → report)",
        description="Reproduce the 2022 paper's workflow end to end: a face-centred CCD "
        "(+ D-optimal runs) over d_min (mm), τ (Pa), κ (Pa·s^n), ρ (kg/m³), v (m/s); "
        "the shipped OpenFOAM campaign's runs (--source cfd), SYNTHETIC virtual-FSI decay traces "
        "(--source virtual) or your own; ζ and f_n of every run; the reduced-cubic "
        "refit of ζ; generated code; simulations of the reference string with fixed damping "
        "and with the refitted model; and report.html/report.md with figures.",
        epilog="examples:\n"
        "  drillrsm casestudy --quick -o quick-output/\n"
        "  drillrsm casestudy --rpm 30,50,120 --t-end 20 -o full-output/\n"
        "  drillrsm casestudy --quick --stages fit,codegen,simulate,report -o quick-output/ "
        "--force\n"
        "  drillrsm casestudy --traces fsi/ --runs fsi/runs.csv -o my-study/\n"
        "  drillrsm casestudy --source virtual --quick -o virtual-output/\n"
        "  drillrsm casestudy --virtual-set datasets/virtual_fsi --force",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("-o", "--output", default=DEFAULT_OUTPUT, metavar="DIR",
                   help=f"output folder (default: {DEFAULT_OUTPUT}/); existing files are not "
                   "overwritten without --force")
    p.add_argument("--quick", action="store_true",
                   help="fewer speeds (30, 50 rpm) and 3 s of simulated time, about a minute "
                   "in all, instead of 30, 50, 70, 95.5, 120 rpm and 20 s (a few minutes)")
    p.add_argument("--source", choices=("cfd", "virtual"), default=None,
                   help="where the damping data come from: 'cfd' = the shipped OpenFOAM "
                   "campaign (datasets/openfoam_campaign, read as data: no OpenFOAM needed), "
                   "'virtual' = SYNTHETIC traces of the virtual FSI lab (Eq. 6 itself). "
                   "Default: cfd when every run of the shipped campaign was run (done, or failed "
                   "with its reason), else virtual")
    p.add_argument("--traces", type=Path, metavar="DIR",
                   help="use your own decay traces from DIR instead of the virtual FSI lab "
                   "(needs --runs)")
    p.add_argument("--runs", type=Path, metavar="CSV",
                   help="run table for --traces (or --virtual-set): a run id, trace (file "
                   "name in DIR), dmin, tau, kappa, rho, v in the units CSV's .design.json "
                   "names or --unit declares (they are converted to the case study's mm, Pa, "
                   "Pa*s^n, kg/m^3, m/s)")
    add_unit_option(p, "--runs")
    p.add_argument("--virtual-set", type=Path, metavar="DIR",
                   help="only write a SYNTHETIC virtual-FSI trace set into DIR: for the "
                   "case-study design (the bundled datasets/virtual_fsi byte for byte, with "
                   "the default --seed), or for the run sheet --runs")
    p.add_argument("--rpm", type=parse_rpm, metavar="LIST",
                   help="comma-separated rotary speeds in rpm (default 30,50,70,95.5,120; "
                   "--quick: 30,50). The paper's finding 2 is judged around 50 rpm (its "
                   "Discussion) and at the speeds above 60 rpm where the string touches the "
                   "wellbore (its Conclusions; the fixed-damping string first touches between "
                   "110 and 120 rpm)")
    p.add_argument("--t-end", type=float, metavar="S",
                   help="simulated time per run in seconds (default 20; --quick: 3)")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the design's run order and the virtual lab's noise "
                   "(default: the bundled data set's seed)")
    p.add_argument("--stages", default=",".join(STAGES), metavar="LIST",
                   help="comma-separated stages to run, each reading the previous stages' "
                   f"files in DIR (default: all: {','.join(STAGES)})")
    p.add_argument("--keep-suspect", action="store_true",
                   help="refit from the CFD runs the quality gates call suspect too (default: "
                   "done runs only; drillstring.cfd.quality)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    add_progress(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    from drillstring.casestudy.design import DEFAULT_SEED
    from drillstring.casestudy.pipeline import Settings, run_casestudy
    from rsm.errors import RsmError

    if args.virtual_set is not None:
        return run_virtual_set(args)
    out = Path(args.output)
    stages = [s.strip() for s in args.stages.split(",") if s.strip()]
    if out.exists() and any(out.iterdir()) and not args.force and stages == list(STAGES):
        raise RsmError(f"{out} is not empty; pass --force to overwrite it or -o another folder")
    from drillstring.casestudy.cfd_source import default_source

    source = args.source or default_source()
    if args.traces is None and "traces" in stages:
        why = "" if args.source else " (default: " + (
            "every run of the shipped OpenFOAM campaign was run)" if source == "cfd" else
            "the shipped OpenFOAM campaign is incomplete or absent; --source cfd uses its "
            "done cases)")
        print(f"case study: damping data from the {source} source{why}")
    settings = Settings.make(
        out, quick=args.quick, rpm=args.rpm, t_end=args.t_end,
        seed=DEFAULT_SEED if args.seed is None else args.seed,
        traces=args.traces, runs=args.runs, units=tuple(args.unit), force=args.force,
        progress=show_progress(args), source=source, keep_suspect=args.keep_suspect,
    )
    report = run_casestudy(settings, stages)
    print(f"case study written to {out}/ (report: {report})")
    return 0


def run_virtual_set(args: argparse.Namespace) -> int:
    from drillstring.casestudy import virtual_lab
    from drillstring.casestudy.design import DEFAULT_SEED
    from rsm.design.runsheet import RunSheet

    seed = DEFAULT_SEED if args.seed is None else args.seed
    if args.runs is None:
        folder = virtual_lab.write_bundled_set(args.virtual_set, seed=seed, force=args.force,
                                               progress=show_progress(args))
    else:
        sheet = RunSheet.read(args.runs, units=dict(args.unit))
        folder = virtual_lab.write_trace_set(sheet, args.virtual_set, seed=seed,
                                             force=args.force, progress=show_progress(args))
    print(f"case study: SYNTHETIC virtual-FSI trace set written to {folder}/")
    return 0
