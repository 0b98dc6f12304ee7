"""``drillrsm confirm``: Design-Expert's Confirmation — what n new runs at a setting should give.

    drillrsm confirm zeta_model.json --at NAME=VALUE,... [--coded] [--n 3]
        [--observed 5.1,5.3,5.2] [--level 0.95] [--proportion 0.99] [-o confirm.csv]

prints the setting in actual and coded units, ŷ, the prediction interval for the mean of the
n confirmation runs and the tolerance interval of single runs, and — given the results —
whether their mean lies inside the prediction interval.
"""

from __future__ import annotations

import argparse

from rsm.cli.points import add_point_options, parse_observed
from rsm.cli.predict import add_level_options

EXAMPLES = """examples:
  drillrsm confirm zeta_model.json --at dmin=18,tau=5,kappa=1,rho=1000,v=0.75 --n 3
  drillrsm confirm yield.json --at Time=86.9,Temp=176.7 --n 3 --observed 82.4,81.9,82.6
  drillrsm confirm yield.json --at Time=0.37,Temp=0.33 --coded -o confirm.csv

Exit status 0 also when the data mean lies outside the interval (the printout says so);
the CSV's `confirmed` column is True/False then."""


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``confirm`` subcommand to the dispatcher's subparsers."""
    p = subparsers.add_parser(
        "confirm", help="confirmation runs: PI for the mean of n runs, TI, verdict on results",
        description="Intervals a confirmation experiment is judged against (Design-Expert's "
        "Confirmation): the prediction interval for the mean of n new runs at one setting "
        "and the tolerance interval of single runs, from a model file of `drillrsm fit`.",
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EXAMPLES)
    p.add_argument("model", metavar="model.json", help="model file from `drillrsm fit`")
    add_point_options(p, many=False)
    p.add_argument("--n", type=int, default=None, metavar="N",
                   help="number of confirmation runs (default: as many as --observed, else 1)")
    p.add_argument("--observed", type=parse_observed, default=None, metavar="Y1,Y2,...",
                   help="the confirmation results, in the response's unit")
    add_level_options(p)
    p.add_argument("-o", "--output", metavar="confirm.csv", default=None,
                   help="write the setting (actual and coded), ŷ and the intervals as CSV")
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Compute the intervals, print them, write the CSV when asked."""
    import pandas as pd

    from rsm.cli.options import warnings_to_stderr
    from rsm.cli.points import load_model, read_points
    from rsm.errors import RsmError
    from rsm.fileio import write_text_atomic
    from rsm.fit.confirm import confirm
    from rsm.fit.result import FitResult, warn_outside

    model = load_model(args.model)
    if len(args.at) != 1:
        raise RsmError("give exactly one setting with --at NAME=VALUE,... (a confirmation "
                       "experiment runs at one point)")
    point = read_points(args, model).iloc[0]
    if args.n is not None and args.observed is not None and args.n != len(args.observed):
        raise RsmError(f"--n {args.n} but --observed gives {len(args.observed)} result(s); "
                       "give one result per confirmation run (or drop --n)")
    n = args.n if args.n is not None else len(args.observed or [None])
    with warnings_to_stderr("confirm"):
        warn_outside(FitResult.from_model(model).fitted_box(), point.to_numpy(float)[None, :])
        result = confirm(model, point, n=n, level=args.level, proportion=args.proportion,
                         observed=args.observed)
    coded = ", ".join(f"{f.name} {f.to_coded(point[f.name]):.4g}" for f in model.factors)
    print(f"{result}\nCoded: {coded}")
    if args.output:
        frame = result.to_frame()
        settings = {f.name: point[f.name] for f in model.factors}
        settings.update({f"{f.name}_coded": f.to_coded(point[f.name]) for f in model.factors})
        frame = pd.concat([pd.DataFrame([settings], index=frame.index), frame], axis=1)
        if result.confirmed is not None:
            frame["confirmed"] = result.confirmed
        write_text_atomic(args.output, frame.rename_axis("response").to_csv(), force=args.force)
        print(f"confirmation written to {args.output}")
    return 0
