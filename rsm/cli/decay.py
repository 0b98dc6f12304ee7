"""``drillrsm decay``: decay traces → responses table (ζ, f_n, flags) ready for ``drillrsm fit``."""

from __future__ import annotations

import argparse
import glob
import json
import sys
from pathlib import Path

from rsm.cli.options import add_progress, show_progress

EPILOG = """\
zeta is a FRACTION (0.02 = 2 % of critical damping); f_n in Hz.

examples:
  drillrsm decay runs/*.out -o responses.csv
  drillrsm decay 'fsi/run_*-rfile.out' --runs design.csv --match 'run_(\\d+)' -o responses.csv
  drillrsm decay probe.txt --signal "Y Axis" --method logdec --json
  drillrsm decay campaign/cases --runs campaign/runs.csv --match 'run(\\d+)' -o responses.csv
      (an OpenFOAM campaign: each case folder's postProcessing motion history is one trace)
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``decay`` subcommand and its options to the dispatcher's subparsers."""
    p = subparsers.add_parser(
        "decay",
        help="decay traces → damping ratio and natural frequency",
        description="Read free-decay traces (OpenFOAM sixDoFRigidBodyState/force histories or "
        "case folders, Fluent report files, System Coupling chart CSV, Mechanical exports, "
        "laser logs, generic CSV), estimate the damping ratio and natural "
        "frequency with flags, and write one table joined to the run sheet by run id.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("traces", nargs="+", metavar="FILES_OR_GLOBS",
                   help="trace files or glob patterns (quoted globs are expanded here); an "
                   "OpenFOAM case folder is its trace, a folder of case folders all of them")
    p.add_argument("-o", "--output", help="responses CSV to write (a .jsonl journal is kept "
                   "beside it for --resume); without it the table is printed")
    p.add_argument("--runs", help="run sheet CSV (e.g. from `drillrsm design`) to join on "
                   "run id; its factor columns come first in the output")
    p.add_argument("--match", metavar="REGEX", help="regex whose first group is the run id in "
                   "each path, e.g. 'run(\\d+)' (a group named run, if any, is used instead); "
                   "default: the file stem")
    p.add_argument("--run-column", help="run-sheet column holding the run id (default: the "
                   "first of run, run_id, id, run_order, std_order)")
    p.add_argument("--method", default="auto",
                   choices=("auto", "logdec", "regression", "nls", "pencil", "hilbert"),
                   help="estimator (default auto: model fit, log decrement beside it)")
    p.add_argument("--format", default="auto",
                   choices=("auto", "openfoam", "fluent", "syscoupling", "mechanical", "laser",
                            "delimited"),
                   help="file format (default: detected from the first lines)")
    p.add_argument("--time", help="time column (name or 0-based index)")
    p.add_argument("--signal", help="signal column (name, unique part of a name, or index)")
    p.add_argument("--unit", help="unit of the signal when the file has none (e.g. mm → m)")
    p.add_argument("--start", type=float, metavar="S",
                   help="analysis window start in s (default: the largest excursion)")
    p.add_argument("--end", type=float, metavar="S", help="analysis window end in s")
    p.add_argument("--n-peaks", type=int, metavar="N",
                   help="logdec: number of periods n in Eq. 1 (default: all usable peaks)")
    p.add_argument("--plots", metavar="DIR", help="write one diagnostic PNG per trace here "
                   "(drawn by a second process while the analysis goes on)")
    p.add_argument("--json", action="store_true", help="print the table as JSON records")
    p.add_argument("--resume", action="store_true",
                   help="continue an interrupted batch: skip traces already in the journal "
                   "OUTPUT.jsonl (a trace whose file or options changed is analysed again); "
                   "an OUTPUT without that journal is never replaced by --resume")
    p.add_argument("--force", action="store_true",
                   help="replace an existing output file, discard its journal and redraw "
                   "existing plots (without it, all three are kept)")
    p.add_argument("-j", "--jobs", type=int, default=1,
                   help="worker processes (default 1; each is a fresh interpreter, ~1 s of "
                   "CPU to start, so more pay off for long traces only: for the 78 bundled "
                   "traces -j 1 is the fastest)")
    add_progress(p)
    p.set_defaults(func=run)


def expand(patterns: list[str]) -> list[str]:
    """Globs expanded (sorted); a pattern matching nothing is kept so it fails as a row.

    A folder holding OpenFOAM case folders (each with ``postProcessing/``)
    stands for those case folders.
    """
    out = []
    for pat in patterns:
        hits = sorted(glob.glob(pat)) if glob.has_magic(pat) else [pat]
        for hit in hits or [pat]:
            p = Path(hit)
            cases = sorted(c for c in p.iterdir() if (c / "postProcessing").is_dir()) \
                if p.is_dir() and not (p / "postProcessing").is_dir() else []
            out.extend([str(c) for c in cases] or [hit])
    return out


def run(args: argparse.Namespace) -> int:
    """Analyse the traces into a responses table; exit code 1 if any trace failed, else 0
    (run-sheet rows without a trace, a subset analysed, are not failures)."""
    from rsm.decay.batching import NO_TRACE, batch

    read_options = {k: getattr(args, k) for k in ("time", "signal", "unit")
                    if getattr(args, k) is not None}
    if args.format != "auto":
        read_options["format"] = args.format
    analyze_options = {k: getattr(args, k) for k in ("start", "end", "n_peaks")
                       if getattr(args, k) is not None}
    table = batch(
        expand(args.traces), method=args.method, output=args.output, runs=args.runs,
        match=args.match, run_column=args.run_column, resume=args.resume, force=args.force,
        plots=args.plots, progress=show_progress(args),
        read_options=read_options, jobs=args.jobs, analyze_options=analyze_options,
    )
    if args.json:
        print(json.dumps(json.loads(table.to_json(orient="records")), indent=1))
    elif args.output is None:
        print(table.to_string(index=False))
    errors = table["error"].fillna("")
    untraced = table[errors == NO_TRACE]
    failed = table[(errors != "") & (errors != NO_TRACE)]
    for _, row in failed.iterrows():
        print(f"drillrsm decay: run {row.iloc[0]}: {row['error']}", file=sys.stderr)
    if args.output:
        analysed = len(table) - len(untraced)
        notes = [f"{analysed} trace(s) analysed, {len(failed)} failed"]
        if len(untraced):
            ids = ", ".join(str(v) for v in untraced.iloc[:5, 0])
            notes.append(f"{len(untraced)} run-sheet row(s) without a trace ({ids}"
                         + (", ..." if len(untraced) > 5 else "") + ")")
        if args.resume:
            notes.append(f"{table.attrs.get('resumed', 0)} from the journal")
        if table.attrs.get("reanalysed"):
            notes.append(f"{table.attrs['reanalysed']} re-analysed: options or file changed")
        print(f"wrote {args.output}: {len(table)} rows, {', '.join(notes)}", file=sys.stderr)
    return 1 if len(failed) else 0
