"""``drillrsm codegen``: a model JSON → Python / C / Modelica / 20-sim / LaTeX / FMU.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="drillrsm").add_subparsers()
>>> register(sub).prog
'drillrsm codegen'
"""

from __future__ import annotations

import argparse
import json
import sys

from rsm.targets import SUFFIX


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``codegen`` parser to the ``drillrsm`` subcommands."""
    p = subparsers.add_parser(
        "codegen",
        help="generate code (Python/numba, C, Modelica, 20-sim, LaTeX) or an FMU from a model "
        "JSON",
        description="Generate code from a fitted model file (drillrsm.model/1 JSON; data only, "
        "never executed). Coefficients are written in actual units at full precision and "
        "evaluated in Horner form.",
        epilog="examples:\n"
        "  drillrsm codegen zeta_model.json --target python -o zeta_model.py\n"
        "  drillrsm codegen zeta_model.json --target c -o zeta_model.h\n"
        "  drillrsm codegen zeta_model.json --target fmu -o zeta.fmu\n"
        "  drillrsm codegen drag_eq7.json --audit --box dmin=0.03646 --bound 1930\n"
        "  drillrsm codegen zeta_model.json --target 20sim -o zeta_model.txt\n"
        "  drillrsm codegen zeta_model.json --target latex",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("model", help="model JSON file (from `drillrsm fit` or written by hand)")
    p.add_argument(
        "--target", type=target_name, choices=sorted([*SUFFIX, "fmu"]), default=None,
        help="what to generate: a standalone numpy+numba module (python), a C99 single header "
        "(c), a Modelica function (modelica), 20-sim equation text (20sim, also called "
        "sidops), LaTeX (latex) or an FMI 2.0 FMU for Model Exchange and Co-Simulation built "
        "with the system C compiler (fmu; needs -o NAME.fmu, e.g. --target fmu -o zeta.fmu); "
        "default: python, except that --audit alone prints the audit only",
    )
    p.add_argument(
        "-o", "--output", metavar="PATH", default="-",
        help="file to write (atomically; '-' or omitted prints to standard output). For "
        "--target python the file stem is the module name",
    )
    p.add_argument(
        "--name", default=None,
        help="module/function name (sanitised into an identifier); default: the response name; "
        "for fmu the modelIdentifier, default the output file stem; for python the output file "
        "stem, which must be importable (bad-name.py and class.py are refused) and which --name, "
        "if given, must equal",
    )
    p.add_argument(
        "--audit", action="store_true",
        help="audit the model over the box (range, negative fraction, transform pole, bound) "
        "and print the report to standard error; for python the box and bound also become the "
        "module's DOMAIN enforced by check_domain, for fmu the inputs' min/max and the guard "
        "that returns fmi2Error",
    )
    p.add_argument(
        "--box", action="append", default=[], metavar="NAME=LOW:HIGH",
        help="audit box of one factor in its model unit (repeatable), e.g. rho=0:1500, or "
        "NAME=VALUE to hold it fixed (e.g. dmin=0.036); other factors keep their fitted range",
    )
    p.add_argument(
        "--bound", type=float, default=None,
        help="audit: upper bound of the response (its unit), e.g. 1930 for one element's "
        "weight in N; reports the fraction of the box above it",
    )
    p.add_argument(
        "--samples", type=int, default=2**16,
        help="audit: number of Sobol sample points (rounded up to a power of two); default 65536",
    )
    p.add_argument(
        "--json", action="store_true",
        help="print the audit report as JSON instead of text",
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(func=run)
    return p


#: Other names of a target (20-sim's equation language is SIDOPS).
TARGET_ALIASES = {"20sim": "sidops", "20-sim": "sidops", "sidops+": "sidops"}


def target_name(text: str) -> str:
    """``--target`` with its aliases resolved.

    >>> target_name("20sim"), target_name("C")
    ('sidops', 'c')
    """
    return TARGET_ALIASES.get(text.lower(), text.lower())


def parse_box(specs: list[str]) -> dict[str, float | tuple[float, float]]:
    """``["rho=0:1500", "dmin=0.036"]`` → ``{"rho": (0.0, 1500.0), "dmin": 0.036}``."""
    from rsm.errors import RsmError

    box: dict[str, float | tuple[float, float]] = {}
    for spec in specs:
        name, sep, value = spec.partition("=")
        try:
            if not sep:
                raise ValueError
            parts = [float(v) for v in value.split(":")]
            if len(parts) not in (1, 2):
                raise ValueError
        except ValueError as exc:
            raise RsmError(
                f"--box {spec!r} must be NAME=LOW:HIGH or NAME=VALUE, e.g. rho=0:1500"
            ) from exc
        box[name.strip()] = parts[0] if len(parts) == 1 else (parts[0], parts[1])
    return box


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    import rsm.codegen as cg
    from rsm.codegen.names import module_name
    from rsm.errors import RsmError
    from rsm.fileio import write_text_atomic
    from rsm.model import ResponseModel

    model = ResponseModel.load(args.model)
    report = None
    to_stdout = args.output in ("-", "")
    if args.audit:
        report = cg.audit(model, box=parse_box(args.box), bound=args.bound,
                          samples=args.samples)
        text = json.dumps(report.to_dict(), indent=2) if args.json else str(report)
        if args.target is None and to_stdout:
            print(text)  # the audit is what was asked for: no module after it
            return 0
        # once: a Python module printed here carries the audit in its docstring
        if not (to_stdout and args.target in (None, "python")):
            print(text, file=sys.stderr)
    if args.target is None:
        args.target = "python"
    if args.target == "fmu":
        if to_stdout:
            raise RsmError("--target fmu writes a binary archive: give -o NAME.fmu, e.g. "
                           "-o zeta.fmu")
        path = cg.write_fmu(model, args.output, force=args.force, audit=report, name=args.name)
        print(f"wrote {path} (fmu)", file=sys.stderr)
        return 0
    if args.target == "python" and not to_stdout:
        name = module_name(args.output)
        if args.name is not None and args.name != name:
            raise RsmError(
                f"--name {args.name!r} differs from {name!r}, the name {args.output} imports "
                f"as; drop --name or write -o {Path(args.output).with_name(args.name + '.py')}"
            )
        path = cg.write_module(model, args.output, force=args.force, audit=report)
    else:
        if args.target == "python":
            source = cg.python_module(model, args.name or "model", audit=report)
        elif args.target == "latex":
            source = cg.latex(model)
        else:
            source = cg.TARGETS[args.target](model, name=args.name)
        if to_stdout:
            sys.stdout.write(source)
            return 0
        path = write_text_atomic(args.output, source, force=args.force)
    print(f"wrote {path} ({args.target})", file=sys.stderr)
    return 0
