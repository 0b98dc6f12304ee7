"""The ``drillrsm`` command: a thin dispatcher over subcommand plugins.

Subcommands are registered through the ``drillrsm.commands`` entry-point
group (see pyproject.toml); each plugin module has ``register(subparsers)``
that adds its parser and sets ``func``. Plugins keep heavy imports (numba,
matplotlib) inside their ``func`` so ``drillrsm --help`` stays fast.
"""

from __future__ import annotations

import argparse
import sys
from importlib.metadata import entry_points, version

#: Order in which subcommands are listed (the workflow's order).
ORDER = ("design", "decay", "fit", "predict", "confirm", "canonical", "optimize", "codegen",
         "simulate", "casestudy", "sweep", "cfd")


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="drillrsm",
        description="Design experiments, analyse decay traces, fit response surfaces, "
        "generate code and simulate drill strings with fluid damping and drag.",
    )
    parser.add_argument("--version", action="version", version=f"drillrsm {version('drillrsm')}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    eps = {ep.name: ep for ep in entry_points(group="drillrsm.commands")}
    for name in sorted(eps, key=lambda n: (ORDER.index(n) if n in ORDER else len(ORDER), n)):
        try:
            register = eps[name].load()
        except ImportError as exc:
            # A broken plugin must not take the other subcommands down with it.
            broken = sub.add_parser(name, help=f"(unavailable: {exc})")
            broken.set_defaults(func=_unavailable(name, exc))
            continue
        register(sub)
    return parser


def _unavailable(name: str, exc: Exception):
    def run(_args: argparse.Namespace) -> int:
        print(f"drillrsm {name}: unavailable in this installation: {exc}", file=sys.stderr)
        return 2

    return run


def main(argv: list[str] | None = None) -> int:
    """Run ``drillrsm`` with ``argv`` (default: the process arguments); returns the exit code.

    A user error is one line on stderr and exit status 2, not a traceback:

    >>> main(["design", "bbd", "--factor", "a:0:1", "--factor", "b:0:1", "-o", "never.csv"])
    2
    """
    if (sys.argv[1:] if argv is None else argv) == ["--version"]:
        # answered before the plugins load (the cfd parser imports numpy for its help text)
        print(f"drillrsm {version('drillrsm')}")
        return 0
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except Exception as exc:
        # Each package's exception family (rsm.RsmError, drillstring.SimulationError)
        # marks itself user-facing: a clear one-line message, no traceback.
        if not getattr(exc, "user_facing", False):
            raise
        print(f"drillrsm {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"drillrsm {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
