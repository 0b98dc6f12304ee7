"""``drillrsm cfd``: OpenFOAM campaigns — write the cases of a run sheet, run them, collect ζ.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="drillrsm").add_subparsers()
>>> register(sub).prog
'drillrsm cfd'
>>> parse_numerics("periods=4")
('periods', '4')
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

EPILOG = """\
Needs OpenFOAM v1912 for `run`, `campaign`, `validate` and `segment-study`; `cases`,
`status`, `collect` and `export` need only Python. The run sheet's factors dmin, tau,
kappa, rho, v are read in the units its .design.json names (a sheet from `drillrsm
design`), or declared with --unit NAME=UNIT; a sheet with neither is refused. zeta is a
FRACTION (zeta_percent beside it), f_n in Hz. `run` is resumable: run it again after a
kill; `collect` writes campaign/responses.csv; `export` keeps the traces and records only
(small, to ship).

examples:
  drillrsm cfd cases datasets/virtual_fsi/design.csv -o campaign/
  drillrsm cfd cases runs.csv -o campaign/ --unit dmin=mm --unit tau=Pa --unit kappa=Pa*s^n \\
      --unit rho=kg/m^3 --unit v=m/s --method free-decay --numerics periods=5 --force
  drillrsm cfd run campaign/ --jobs 2
  drillrsm cfd run campaign/ --scheduler tcp://10.0.0.5:8786
  drillrsm cfd status campaign/
  drillrsm cfd collect campaign/
  drillrsm cfd export campaign/ shipped/ --force
  drillrsm cfd campaign --jobs 2
  drillrsm cfd coefficients --work coefficients-work --jobs 1
  drillrsm cfd validate --workdir cfd-validation --only mesh-heavy-L1
  drillrsm cfd segment-study --workdir cfd3d-cases --out cfd3d-results \\
      --cases gap2-newtonian --meshes 0:0 1:0
"""


def parse_numerics(text: str) -> tuple[str, str]:
    """``NAME=VALUE`` for ``--numerics``."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: write NAME=VALUE, e.g. periods=4")
    return name.strip(), value.strip()


def _add_sheet_options(p: argparse.ArgumentParser) -> None:
    from drillstring.cfd.case import CAMPAIGN_METHODS, Numerics
    from rsm.cli.options import add_unit_option

    add_unit_option(p)
    p.add_argument("--method", choices=CAMPAIGN_METHODS, default="forced",
                   help="forced: one section forced at its wet frequency, the force gives "
                   "added mass and damping (default); free-decay: spring release of one "
                   "section; unit: the paper's experiment — the pipe unit's body and tool "
                   "joint forced at the unit's own wet frequency, integrated over the "
                   "clamped–clamped mode into its free decay (drillstring.cfd.resonance)")
    p.add_argument("--numerics", action="append", type=parse_numerics, default=[],
                   metavar="NAME=VALUE",
                   help="numerical setting of every case; repeatable; names (defaults are "
                   "the shipped campaign's): "
                   + ", ".join(f"{f.name}={f.default}" for f in
                               Numerics.__dataclass_fields__.values()))


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``cfd`` parser (subcommands cases, run, status, collect, export, campaign,
    coefficients, validate)."""
    from rsm.cli.options import add_progress

    p = subparsers.add_parser(
        "cfd", help="OpenFOAM campaigns: one case per run, run on Dask, collect zeta and f_n",
        description="Write one OpenFOAM case of the pipe section in the fluid-filled annulus "
        "per run of a run sheet, run them all (each a Dask task, resumable), and collect the "
        "damping ratio and natural frequency of every run into a responses table.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cfd_command",
                           metavar="{cases,run,status,collect,export,campaign,validate}")
    sub.required = True

    c = sub.add_parser("cases", help="write the campaign folder: one case per run",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("runs", type=Path, metavar="RUNS.csv",
                   help="run sheet: a run id column (run, run_id, id, run_order or std_order) "
                   "and the factors dmin, tau, kappa, rho, v (units from RUNS.design.json or "
                   "--unit)")
    c.add_argument("-o", "--output", type=Path, required=True, metavar="DIR",
                   help="campaign folder to create (refused if it exists, unless --force)")
    _add_sheet_options(c)
    c.add_argument("--run-column", help="run sheet column holding the run id")
    c.add_argument("--force", action="store_true", help="replace an existing campaign folder")
    add_progress(c)
    c.add_argument("--update", action="store_true",
                   help="in an existing campaign (same run sheet, method and numerics) rewrite "
                   "only the cases that are not done; done cases keep their results")
    c.set_defaults(func=run_cases)

    r = sub.add_parser("run", help="run every case that is not done (resumable)",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("campaign", type=Path, metavar="DIR")
    where = r.add_mutually_exclusive_group()
    where.add_argument("-j", "--jobs", type=int, metavar="N",
                       help="worker processes of the local Dask cluster, bound to 127.0.0.1 "
                       "(default: this machine's cores; each OpenFOAM case is serial)")
    where.add_argument("--scheduler", metavar="ADDR",
                       help="tcp://host:8786 of an existing Dask cluster whose workers have "
                       "OpenFOAM and drillrsm (another machine is contacted only with this)")
    r.add_argument("--retry-failed", action="store_true",
                   help="run failed cases again too (default: only cases never finished)")
    r.add_argument("--timeout", type=float, metavar="S",
                   help="wall-time limit per case in s; a case over it is recorded failed")
    r.add_argument("--case", action="append", metavar="NAME",
                   help="run only this case (e.g. run007); repeatable")
    r.add_argument("--no-collect", action="store_true",
                   help="do not write responses.csv at the end")
    add_progress(r)
    r.set_defaults(func=run_run)

    s = sub.add_parser("status", help="table of done / failed / running / pending cases and "
                       "wall times",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("campaign", type=Path, metavar="DIR")
    s.add_argument("--failed", action="store_true", help="list only the failed cases")
    s.set_defaults(func=run_status)

    k = sub.add_parser("collect", help="responses table of the done cases -> responses.csv",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    k.add_argument("campaign", type=Path, metavar="DIR")
    k.set_defaults(func=run_collect)

    e = sub.add_parser("export", help="copy the traces, case records and statuses (and one "
                       "case's dictionaries) into a folder to ship, e.g. under datasets/",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    e.add_argument("campaign", type=Path, metavar="DIR")
    e.add_argument("target", type=Path, metavar="TARGET")
    e.add_argument("--representative", metavar="CASE",
                   help="case whose full dictionaries are kept (default: the first)")
    e.add_argument("--force", action="store_true", help="update an existing export")
    e.set_defaults(func=run_export)

    data = Path(__file__).resolve().parents[2] / "datasets"
    g = sub.add_parser(
        "campaign", help="regenerate a shipped campaign: cases of the case-study design -> "
        "run -> export", epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write the cases of a run sheet (default: the case-study design "
        "datasets/virtual_fsi/design.csv) into --work (reused when it holds a campaign), run "
        "them with OpenFOAM (resumable: run the same command again after an interruption), "
        "collect zeta and f_n, and export the records and traces to -o.")
    g.add_argument("--work", type=Path, default=Path("openfoam-campaign-work"), metavar="DIR",
                   help="campaign folder with the full cases (default ./openfoam-campaign-work)")
    g.add_argument("-o", "--output", type=Path, default=data / "openfoam_campaign",
                   metavar="DIR", help="exported campaign (default: the source tree's "
                   "datasets/openfoam_campaign)")
    g.add_argument("--runs", type=Path, default=data / "virtual_fsi" / "design.csv",
                   metavar="RUNS.csv", help="run sheet (default: the case-study design)")
    _add_sheet_options(g)
    g.add_argument("-j", "--jobs", type=int, default=2, metavar="N",
                   help="local workers (default 2)")
    g.add_argument("--timeout", type=float, metavar="S", help="wall-time limit per case, s")
    add_progress(g)
    g.set_defaults(func=run_regenerate)

    k2 = sub.add_parser(
        "coefficients", help="geometry campaign -> dimensionless C_m/C_v models -> held-out "
        "validation -> modifying factor (one resumable command)", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Design the geometry campaign over the dimensionless box (API drill pipe, "
        "tool joints and collars in API holes; rsm.design), run its OpenFOAM sections "
        "(resumable), collect C_m and C_v with their quality state, fit the ratio to the "
        "exact Newtonian theory (rsm.fit, ln transform) and generate its code, run the "
        "held-out 5 in / 8.5 in unit through CFD and compare it with the models' prediction, "
        "and draw the modifying factor per pipe size. Run it again after an interruption: "
        "finished stages and cases are reused. -o receives the shippable results.")
    k2.add_argument("--work", type=Path, default=Path("coefficients-work"), metavar="DIR",
                    help="work folder with the full cases (default ./coefficients-work)")
    k2.add_argument("-o", "--output", type=Path, default=data / "coefficient_models",
                    metavar="DIR", help="shipped models (default: the source tree's "
                    "datasets/coefficient_models; the campaign and the held-out runs go "
                    "beside it, DIR_campaign and DIR_heldout)")
    k2.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                    help="local workers for the campaign (default 1)")
    k2.add_argument("--timeout", type=float, default=3600.0, metavar="S",
                    help="wall-time limit per case, s (default 3600)")
    k2.add_argument("--no-heldout", action="store_true",
                    help="skip the held-out unit runs (fit and figure only)")
    add_progress(k2)
    k2.set_defaults(func=run_coefficients)

    v = sub.add_parser(
        "validate", help="run the validation and convergence cases against the exact theory",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run the Newtonian OpenFOAM cases of the validation and convergence study "
        "(drillstring/docs/cfd.md) one at a time, compare zeta, f_n and C_m with the exact "
        "linear theory and print the table; finished cases in --workdir that still match "
        "are re-analysed, not rerun.")
    v.add_argument("--workdir", type=Path, required=True, metavar="DIR",
                   help="folder for the case folders")
    v.add_argument("--out", type=Path, metavar="FILE.csv",
                   help="CSV file for the table (refused if it exists)")
    v.add_argument("--only", nargs="+", metavar="NAME", help="run only these rows")
    v.add_argument("--timeout", type=float, default=900.0, metavar="S",
                   help="wall-time limit per case, s (default 900)")
    v.set_defaults(func=run_validate)

    t = sub.add_parser(
        "segment-study", help="the strip model checked in 3-D: segment runs with the tool "
        "joint vs 2-D strip sections", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run the 3-D segment (pipe body, tapers and tool joint) and the strip "
        "model's 2-D sections of each case on each mesh, one OpenFOAM process at a time, and "
        "write segment-study.csv/.md, segment-convergence.md, the force profiles along the "
        "segment and the figures to --out (drillstring/docs/cfd.md). Finished case folders "
        "whose case.json is unchanged are re-analysed, not rerun: the command resumes.")
    t.add_argument("--workdir", type=Path, required=True, metavar="DIR",
                   help="folder for the case folders (large)")
    t.add_argument("--out", type=Path, required=True, metavar="DIR",
                   help="folder for the results (small files)")
    t.add_argument("--cases", nargs="+", metavar="NAME",
                   help="cases to run (default all: concentric-newtonian, gap2-newtonian, "
                   "gap2-hb)")
    t.add_argument("--meshes", nargs="+", metavar="LEVEL:AXIAL",
                   help="meshes as cross-section level:axial level (default 0:0 1:0 0:1 0:2)")
    t.set_defaults(func=run_segment_study)
    return p


def run_cases(args: argparse.Namespace) -> int:
    from drillstring.cfd.cases import write_cases
    from rsm.cli.options import show_progress

    out = write_cases(args.runs, args.output, method=args.method,
                      numerics=dict(args.numerics), units=dict(args.unit), force=args.force,
                      update=args.update, run_column=args.run_column,
                      progress=show_progress(args))
    n = sum(1 for _ in (out / "cases").iterdir())
    print(f"drillrsm cfd: wrote {n} {args.method} case(s) to {out}/cases; run them with "
          f"`drillrsm cfd run {out}`")
    return 0


def run_run(args: argparse.Namespace) -> int:
    from drillstring.cfd.collect import collect
    from drillstring.cfd.execute import run_campaign
    from rsm.cli.options import show_progress

    summary = run_campaign(args.campaign, jobs=args.jobs, scheduler=args.scheduler,
                           retry_failed=args.retry_failed, timeout_s=args.timeout,
                           progress=show_progress(args), cases=args.case)
    print(f"drillrsm cfd: {args.campaign}: {summary}")
    for case, reason in summary.failures:
        print(f"drillrsm cfd: {case}: {reason}", file=sys.stderr)
    if not args.no_collect:
        table = collect(args.campaign)
        print(f"drillrsm cfd: responses of {int((table['state'] == 'done').sum())} done case(s) "
              f"in {args.campaign / 'responses.csv'}")
    return 1 if summary.failed else 0


def run_status(args: argparse.Namespace) -> int:
    from drillstring.cfd.folder import STATES, status_table

    table = status_table(args.campaign)
    counts = table["state"].value_counts()
    shown = table[table["state"] == "failed"] if args.failed else table
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.1f}", na_rep=""))
    wall = table.loc[table["state"] == "done", "wall_s"]
    print(f"{len(table)} cases: " + ", ".join(f"{counts.get(s, 0)} {s}" for s in STATES)
          + (f"; wall time per done case {wall.median():.0f} s median, {wall.sum():.0f} s "
             "in all" if len(wall) else ""))
    return 0


def run_collect(args: argparse.Namespace) -> int:
    from drillstring.cfd.collect import collect

    table = collect(args.campaign)
    cols = ["run", "state", "dmin", "tau", "kappa", "rho", "v", "zeta_percent", "f_n", "flags"]
    print(table[cols].to_string(index=False, float_format=lambda v: f"{v:.5g}", na_rep=""))
    print(f"wrote {args.campaign / 'responses.csv'} (zeta_percent in %, f_n in Hz)")
    return 0


def run_export(args: argparse.Namespace) -> int:
    from drillstring.cfd.export import export

    target = export(args.campaign, args.target, force=args.force,
                    representative=args.representative)
    size = sum(p.stat().st_size for p in target.rglob("*") if p.is_file())
    print(f"drillrsm cfd: exported {args.campaign} to {target} ({size / 1e6:.1f} MB)")
    return 0


def run_regenerate(args: argparse.Namespace) -> int:
    from drillstring.cfd.cases import write_cases
    from drillstring.cfd.execute import run_campaign
    from drillstring.cfd.export import export
    from drillstring.cfd.folder import CAMPAIGN_FILE
    from rsm.cli.options import show_progress

    if not (args.work / CAMPAIGN_FILE).is_file():
        write_cases(args.runs, args.work, method=args.method, numerics=dict(args.numerics),
                    units=dict(args.unit), progress=show_progress(args))
    summary = run_campaign(args.work, jobs=args.jobs, timeout_s=args.timeout,
                           progress=show_progress(args))
    print(f"drillrsm cfd: {args.work}: {summary}", flush=True)
    export(args.work, args.output, force=True)
    print(f"drillrsm cfd: exported to {args.output}")
    return 1 if summary.failed else 0


def run_coefficients(args: argparse.Namespace) -> int:
    from drillstring.cfd.coefficient_pipeline import export, run_all
    from rsm.cli.options import show_progress

    out = run_all(args.work, jobs=args.jobs, timeout_s=args.timeout,
                  progress=show_progress(args), heldout=not args.no_heldout)
    print(f"drillrsm cfd: {args.work / 'campaign'}: {out['summary']}", flush=True)
    shipped = export(args.work, args.output)
    print("drillrsm cfd: coefficient models in {models}; their campaign in {campaign}, the "
          "held-out runs in {heldout}".format(**shipped))
    return 0


def run_validate(args: argparse.Namespace) -> int:
    from drillstring.cfd.validation import markdown_table, run_all
    from drillstring.errors import SimulationError

    if args.out is not None and args.out.exists():
        raise SimulationError(f"{args.out} exists; choose another name or remove it")
    table = run_all(args.workdir, only=args.only, timeout_s=args.timeout)
    print(markdown_table(table))
    if args.out is not None:
        from rsm.fileio import write_text_atomic

        write_text_atomic(args.out, table.to_csv(index=False))
    return 0


def run_segment_study(args: argparse.Namespace) -> int:
    from drillstring.cfd.study3d import CASES, parse_mesh, run_study
    from drillstring.errors import SimulationError

    known = [c.name for c in CASES]
    unknown = [c for c in args.cases or () if c not in known]
    if unknown:
        raise SimulationError(f"--cases {' '.join(unknown)}: not a case of the study; "
                              f"choose from {', '.join(known)}")
    try:
        meshes = [parse_mesh(m) for m in args.meshes] if args.meshes else None
    except argparse.ArgumentTypeError as err:
        raise SimulationError(str(err)) from None
    failed = run_study(args.workdir, args.out, args.cases, meshes)
    if failed:
        print("drillrsm cfd segment-study: failed: " + ", ".join(failed))
    return 1 if failed else 0
