"""Settings at which ``predict``, ``confirm`` and ``canonical``-style commands evaluate a model.

``--at NAME=VALUE,NAME=VALUE,...`` gives one setting (repeatable: one point per option),
``--points points.csv`` a table with one column per factor (extra columns are ignored), and
``--coded`` says the values are coded (−1 … +1) instead of actual units.

Examples
--------
>>> parse_at("dmin=18, tau=5")
{'dmin': 18.0, 'tau': 5.0}
>>> parse_at("dmin=18,tau")
Traceback (most recent call last):
...
argparse.ArgumentTypeError: 'tau': write NAME=VALUE pairs separated by commas, e.g. dmin=18,tau=5
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

    from rsm.model import ResponseModel


def parse_at(text: str) -> dict[str, float]:
    """``NAME=VALUE,NAME=VALUE`` → ``{NAME: VALUE}`` (finite numbers)."""
    out: dict[str, float] = {}
    for part in text.split(","):
        name, sep, value = (x.strip() for x in part.partition("="))
        if not sep or not name:
            raise argparse.ArgumentTypeError(
                f"{part.strip()!r}: write NAME=VALUE pairs separated by commas, e.g. "
                "dmin=18,tau=5")
        try:
            number = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{part.strip()!r}: {value!r} is not a number"
                                             ) from None
        if not math.isfinite(number):
            raise argparse.ArgumentTypeError(f"{part.strip()!r}: the value must be finite")
        if name in out:
            raise argparse.ArgumentTypeError(f"{text!r}: {name} is given twice")
        out[name] = number
    return out


def parse_observed(text: str) -> list[float]:
    """``5.1,5.3,5.2`` → the confirmation results (finite numbers).

    >>> parse_observed("5.1, 5.3")
    [5.1, 5.3]
    """
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give the results as numbers separated by "
                                         "commas, e.g. 5.1,5.3,5.2") from None
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"{text!r}: every result must be finite")
    return values


def add_point_options(parser: argparse.ArgumentParser, many: bool = True) -> None:
    """``--at`` (and, with ``many``, ``--points``) and ``--coded``."""
    parser.add_argument("--at", action="append", type=parse_at, default=[],
                        metavar="NAME=VALUE,...",
                        help="a setting of every factor, e.g. dmin=18,tau=5,kappa=1,rho=1000,"
                        "v=0.75" + ("; repeat for more points" if many else ""))
    if many:
        parser.add_argument("--points", metavar="points.csv", default=None,
                            help="CSV with one column per factor (more columns are ignored), "
                            "one point per row")
    parser.add_argument("--coded", action="store_true",
                        help="the values are coded (-1 = low, +1 = high), not actual units")


def read_points(args: argparse.Namespace, model: ResponseModel) -> pd.DataFrame:
    """The points of ``--at``/``--points`` in actual units, one column per factor in model order.

    Errors name the option (or the file and column) and the factors the model needs.
    """
    import pandas as pd

    from rsm.cli.tables import numeric_columns, read_table
    from rsm.errors import RsmError
    from rsm.factors import to_actual

    names = list(model.factor_names)
    frames = []
    for i, point in enumerate(args.at, start=1):
        missing = [n for n in names if n not in point]
        extra = sorted(set(point) - set(names))
        if missing or extra:
            raise RsmError(f"--at #{i}: " + "; ".join(
                ([f"missing factor(s) {missing}"] if missing else [])
                + ([f"unknown name(s) {extra}"] if extra else []))
                + f"; the model of {model.response!r} needs {names}")
        frames.append(pd.DataFrame([[point[n] for n in names]], columns=names))
    path = getattr(args, "points", None)
    if path:
        frames.append(numeric_columns(read_table(path, "points file"), names, path))
    if not frames:
        raise RsmError("give the point(s): --at NAME=VALUE,... (every factor: "
                       f"{', '.join(names)})" + (" or --points points.csv"
                                                 if hasattr(args, "points") else ""))
    points = pd.concat(frames, ignore_index=True)
    if args.coded:
        points = pd.DataFrame(to_actual(model.factors, points.to_numpy(float)), columns=names)
    points.index = pd.RangeIndex(1, len(points) + 1, name="point")
    return points


def load_model(path: str) -> ResponseModel:
    """The model JSON at ``path`` (data only; errors name the file)."""
    from rsm.model import ResponseModel

    return ResponseModel.load(path)
