"""``drillrsm fit``: fit a response surface to a responses table (ANOVA; model JSON with -o)."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from rsm.cli.options import add_progress, show_progress
from rsm.cli.points import parse_at, parse_observed
from rsm.jsontext import plain

if TYPE_CHECKING:
    from rsm.fit.result import FitResult

MODELS = ("mean", "linear", "2fi", "quadratic", "cubic", "reduced-cubic")
SELECT = ("backward", "forward", "stepwise", "aicc", "bic")
TRANSFORMS = ("none", "sqrt", "ln", "log10", "inverse-sqrt", "inverse", "power")
DESCRIPTION = """\
Fit a response surface to a responses table and print the ANOVA (Type III partial sums of
squares) and fit statistics in Design-Expert's layout, or with --json the same as JSON.
Nothing is written unless asked: -o writes the model file (drillrsm.model/1, what codegen and
the simulator read), --report an HTML report; existing files are kept unless --force."""
EPILOG = """\
examples:
  drillrsm fit runs.csv --response zeta --design runs.design.json
  drillrsm fit runs.csv --response zeta --response-unit % --design runs.design.json \\
      --model reduced-cubic --select backward -o zeta.json --report zeta.html
  drillrsm fit chem.csv --response Yield --factor Time:80:90:min --factor Temp:170:180:degF \\
      --block Block --model "Time,Temp,Time:Temp,Time^2,Temp^2"
  drillrsm fit runs.csv --response drag --factor tau:0:10:Pa --factor v:0.5:1:m/s --box-cox
  drillrsm fit chem.csv --response Yield --factor Time:80:90:min --factor Temp:170:180:degF \
      --block Block --at Time=85,Temp=175 --confirm-at Time=86.9,Temp=176.7 \
      --observed 82.4,81.9,82.6 --goal Yield:maximize --report yield.html
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fit`` subcommand and its options to the dispatcher's subparsers."""
    parser = subparsers.add_parser(
        "fit",
        help="fit a response surface (ANOVA, backward elimination) and write the model JSON",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=EPILOG,
    )
    parser.add_argument("data", metavar="data.csv",
                        help="responses table: one row per run, factor columns in actual units")
    parser.add_argument("--response", required=True, metavar="NAME",
                        help="response column to model")
    parser.add_argument("--response-unit", default="", metavar="UNIT",
                        help="unit of the response, stored in the model file (e.g. N, %%)")
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--design", metavar="runs.design.json",
                     help="design file (or its run sheet CSV): its factors, units and ranges "
                     "define the coding, its axial distance the range check")
    src.add_argument("--factor", action="append", metavar="NAME:LOW:HIGH[:UNIT]",
                     help="a factor with its coded -1/+1 levels and unit, e.g. tau:0:10:Pa; "
                     "repeat once per factor")
    parser.add_argument("--model", default="quadratic", metavar="MODEL",
                        help=f"model space: one of {', '.join(MODELS)}, or comma-separated term "
                        "labels such as 'tau,dmin*tau,tau^2' (default: quadratic)")
    parser.add_argument("--select", choices=SELECT, default=None,
                        help="term selection: backward/forward/stepwise by p-value, or backward "
                        "by AICc/BIC (default: none, fit the whole model)")
    parser.add_argument("--alpha-out", type=float, default=0.1, metavar="P",
                        help="p-value above which a term leaves (default 0.1, Design-Expert's)")
    parser.add_argument("--alpha-in", type=float, default=0.1, metavar="P",
                        help="p-value below which a term enters (forward/stepwise; default 0.1)")
    parser.add_argument("--hierarchy", choices=("enforce", "restore", "none"), default="enforce",
                        help="enforce: a term leaves only when no remaining term contains it; "
                        "restore: eliminate freely, then add back what hierarchy needs; "
                        "none: no hierarchy (default: enforce)")
    parser.add_argument("--block", metavar="COL", default=None,
                        help="block column: block SS removed first, pure error within blocks")
    parser.add_argument("--transform", choices=TRANSFORMS, default="none",
                        help="response transform fitted on y + k (default: none)")
    parser.add_argument("--k", type=float, default=0.0,
                        help="constant added to the response before transforming (default 0)")
    parser.add_argument("--lam", type=float, default=None,
                        help="Box-Cox exponent for --transform power")
    parser.add_argument("--pred-r2-base", choices=("model", "total"), default="model",
                        help="denominator of predicted R²: SS_model + SS_residual (current "
                        "Design-Expert, default) or the corrected total (older versions)")
    parser.add_argument("-o", "--output", default=None, metavar="model.json",
                        help="model JSON to write (drillrsm.model/1); without it nothing is "
                        "written")
    parser.add_argument("--box-cox", action="store_true",
                        help="also print the Box-Cox analysis of the fitted model (best lambda, "
                        "95%% interval, recommended transform); the report always shows its plot")
    parser.add_argument("--report", metavar="report.html", default=None,
                        help="also write a standalone HTML report with the tables and plots "
                        "(each figure also as a 200 dpi PNG in <stem>_figures/ beside it)")
    post = parser.add_argument_group(
        "post-analysis (printed, and a section of --report each)",
        "the same analyses as `drillrsm predict`, `confirm` and `optimize` on the model")
    post.add_argument("--at", action="append", type=parse_at, default=[],
                      metavar="NAME=VALUE,...",
                      help="point prediction with CI, PI and TI at this setting (actual units); "
                      "repeat for more points")
    post.add_argument("--confirm-at", type=parse_at, default=None, metavar="NAME=VALUE,...",
                      help="confirmation: the PI for the mean of --observed runs at this setting")
    post.add_argument("--observed", type=parse_observed, default=None, metavar="Y1,Y2,...",
                      help="the confirmation results (with --confirm-at)")
    post.add_argument("--goal", action="append", default=[], metavar="SPEC",
                      help="an optimisation goal as in `drillrsm optimize`, e.g. "
                      "zeta:maximize (limits default to the observed range); repeatable")
    parser.add_argument("--json", action="store_true",
                        help="print the ANOVA, fit statistics and coefficients as JSON on stdout "
                        "instead of the text tables")
    parser.add_argument("--force", action="store_true",
                        help="overwrite existing model and report files")
    add_progress(parser)
    parser.set_defaults(func=run)


def as_json(result: FitResult) -> dict:
    """The ``--json`` document: ANOVA, fit statistics, coefficients (coded and actual)."""
    from rsm.fit.result import records

    return plain({
        "response": result.response,
        "transform": result.model.transform.to_dict(),
        "terms": result.terms,
        "anova": records(result.anova, "source"),
        "fit_statistics": result.stats,
        "coefficients": {
            "coded": records(result.coefficient_table(), "term"),
            "actual": dict(result.coefficients(coded=False)),
        },
        "aliased": result.aliased,
        "hierarchy_terms": result.hierarchy_terms,
        "steps": records(result.steps, "step") if len(result.steps) else [],
    })


def run(args: argparse.Namespace) -> int:
    """Fit, print the tables (or JSON), write the model and report; 0 (errors raise RsmError)."""
    import sys
    import warnings
    from pathlib import Path

    import rsm
    from rsm.cli.tables import read_table
    from rsm.errors import RsmError

    data = read_table(args.data)
    if args.design:
        factors = rsm.Design.load(args.design)
    else:
        factors = [rsm.Factor.parse(spec) for spec in args.factor]
    transform = rsm.Transform(args.transform, k=args.k,
                              lam=args.lam if args.transform == "power" else None)
    for path in filter(None, (args.output, args.report)):
        if Path(path).exists() and not args.force:
            raise RsmError(f"{path} exists; pass --force to overwrite it")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = rsm.fit(data, args.response, factors, model=args.model, select=args.select,
                             alpha_out=args.alpha_out, alpha_in=args.alpha_in,
                             hierarchy=args.hierarchy, block=args.block, transform=transform,
                             response_unit=args.response_unit, pred_r2_base=args.pred_r2_base)
        except RsmError as exc:
            raise RsmError(f"{args.data}: {exc}") from exc
    if args.output and not args.response_unit:
        print(f"drillrsm fit: warning: no --response-unit given; the model file will not say "
              f"what unit {args.response!r} is in, and the simulator refuses such a model",
              file=sys.stderr)
    for w in caught:
        print(f"drillrsm fit: warning: {w.message}", file=sys.stderr)
    box_cox = None
    if args.box_cox:
        from rsm.fit.boxcox import box_cox_of

        box_cox = box_cox_of(result)
    analyses = post_analyses(args, result)
    written = []
    if args.output:
        written.append(f"model written to {result.save(args.output, force=args.force)}")
    if args.report:
        page = rsm.report.html(result, args.report, force=args.force,
                               progress=show_progress(args), **analyses)
        written.append(f"report {page}")
    if args.json:
        doc = as_json(result)
        if box_cox is not None:
            doc["box_cox"] = plain(box_cox.to_dict())
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(result)
        if box_cox is not None:
            print(f"\n{box_cox}")
        for value in analyses.values():
            print(f"\n{value}")
    if written:
        print("; ".join(written), file=sys.stderr if args.json else sys.stdout)
    return 0


def post_analyses(args: argparse.Namespace, result: FitResult) -> dict:
    """The point prediction, confirmation and optimisation asked for, as ``rsm.report.html``'s
    keyword arguments (only those given)."""
    import rsm
    from rsm.cli.points import read_points
    from rsm.errors import RsmError
    from rsm.fit.prediction import point_prediction

    out = {}
    if args.at:
        out["predictions"] = point_prediction(result.model, read_points(
            argparse.Namespace(at=args.at, coded=False), result.model))
    if args.observed is not None and args.confirm_at is None:
        raise RsmError("--observed gives confirmation results; add --confirm-at NAME=VALUE,... "
                       "(where they were run)")
    if args.confirm_at is not None:
        point = read_points(argparse.Namespace(at=[args.confirm_at], coded=False),
                            result.model).iloc[0]
        out["confirmation"] = result.confirm(point, n=len(args.observed or [None]),
                                             observed=args.observed)
    if args.goal:
        out["optimization"] = rsm.optimize([result], args.goal)
    return out
