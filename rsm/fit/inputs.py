"""Checking and coding the data handed to :func:`rsm.fit`.

Every problem a user can fix — a missing or non-numeric column, a NaN, a run
far outside the factor ranges, a transform undefined for the data — raises
:class:`rsm.RsmError` naming the column and the (1-based) data row.

Examples
--------
>>> import pandas as pd
>>> from rsm.factors import Factor
>>> d = prepare(pd.DataFrame({"x": [0.0, 5.0, 10.0], "y": [1.0, 2.0, 4.0]}), "y",
...             [Factor("x", 0, 10)])
>>> d.coded[:, 0].tolist()
[-1.0, 0.0, 1.0]
"""

from __future__ import annotations

import math
import numbers
import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from rsm.columns import refuse_duplicates
from rsm.errors import RsmError
from rsm.factors import Factor, check_factors, to_coded
from rsm.jsontext import sha256_hex
from rsm.transform import Transform

if TYPE_CHECKING:
    from rsm.design import Design

#: Largest |coded| value accepted when the factors come without a design: the
#: axial distance of a rotatable CCD on 16 cube points. A Design passes its own alpha.
DEFAULT_MAX_CODED = 2.0


@dataclass(frozen=True)
class FitData:
    """Validated runs: factor values actual and coded, the response raw and transformed."""

    factors: tuple[Factor, ...]
    response: str
    actual: np.ndarray
    coded: np.ndarray
    y: np.ndarray
    z: np.ndarray
    transform: Transform
    block: str | None
    block_labels: np.ndarray | None
    block_levels: tuple
    data_hash: str

    @property
    def n(self) -> int:
        """Number of runs."""
        return len(self.y)

    @property
    def names(self) -> tuple[str, ...]:
        """Factor names, in column order."""
        return tuple(f.name for f in self.factors)

    def block_matrix(self) -> np.ndarray:
        """Sum-to-zero block columns (n, b − 1): the intercept is the average over blocks."""
        if self.block_labels is None:
            return np.zeros((self.n, 0))
        levels = self.block_levels
        out = np.zeros((self.n, len(levels) - 1))
        for j, level in enumerate(levels[:-1]):
            out[self.block_labels == level, j] = 1.0
        out[self.block_labels == levels[-1], :] = -1.0
        return out


def resolve_factors(
    factors: Factor | Sequence[Factor] | Design,
) -> tuple[tuple[Factor, ...], float]:
    """Factors from a list or a design-like object, and the largest |coded| value allowed."""
    if hasattr(factors, "factors"):
        alpha = getattr(factors, "alpha", None)
        limit = max(1.0, float(alpha)) if isinstance(alpha, numbers.Real) else 1.0
        return check_factors(factors.factors), limit
    if isinstance(factors, Factor):
        factors = [factors]
    return check_factors(factors), DEFAULT_MAX_CODED


def _column(frame: pd.DataFrame, name: str, role: str) -> pd.Series:
    if name not in frame.columns:
        raise RsmError(
            f"{role} column {name!r} is not in the data; the columns are {list(frame.columns)} "
            "(check the spelling or rename the column)"
        )
    return frame[name]


def _finite(raw: pd.Series, name: str, role: str) -> np.ndarray:
    # to_numeric returns a numeric column unchanged: only convert the others
    numeric = raw if pd.api.types.is_numeric_dtype(raw.dtype) else pd.to_numeric(
        raw, errors="coerce")
    values = numeric.to_numpy(dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        i = int(bad[0])
        what = ("is missing (NaN)" if pd.isna(raw.iloc[i])
                else f"is not a finite number ({raw.iloc[i]!r})")
        raise RsmError(
            f"{role} column {name!r}: data row {i + 1} {what}; fix or remove that run"
            + (f" ({bad.size} bad rows in all)" if bad.size > 1 else "")
        )
    return values


def prepare(
    data: pd.DataFrame,
    response: str,
    factors: Factor | Sequence[Factor] | Design,
    block: str | None = None,
    transform: Transform | None = None,
    max_coded: float | None = None,
) -> FitData:
    """Validate ``data`` and code the factors (see the module docstring)."""
    if not isinstance(data, pd.DataFrame):
        raise RsmError(
            f"data must be a pandas DataFrame in actual units, got {type(data).__name__}"
        )
    factors, limit = resolve_factors(factors)
    if max_coded is not None:
        limit = float(max_coded)
    transform = Transform() if transform is None else transform
    if not isinstance(transform, Transform):
        raise RsmError(f"transform must be an rsm.Transform, got {transform!r}")
    if len(data) == 0:
        raise RsmError("the data has no rows")
    if response in {f.name for f in factors}:
        raise RsmError(f"{response!r} is both a factor and the response; a response cannot "
                       "explain itself — choose another response column or drop that factor")
    used = [f.name for f in factors] + [response] + ([block] if block else [])
    refuse_duplicates([c for c in data.columns if c in used], "the data")
    # each column is read from the frame once (for the checks and the data hash)
    raw = {f.name: _column(data, f.name, "factor") for f in factors}
    raw[response] = _column(data, response, "response")
    actual = np.column_stack([_finite(raw[f.name], f.name, "factor") for f in factors])
    y = _finite(raw[response], response, "response")
    coded = to_coded(factors, actual)
    far = np.abs(coded) > limit * (1 + 1e-9)
    if far.any():
        j = int(far.any(axis=0).argmax())  # the first factor with a run too far out
        i, f = int(far[:, j].argmax()), factors[j]
        raise RsmError(
            f"factor column {f.name!r}: data row {i + 1} has {actual[i, j]:g}, "
            f"{abs(coded[i, j]):.3g} half-ranges from the centre of [{f.low:g}, {f.high:g}] "
            f"(allowed: {limit:g}); check the value or declare the factor's low/high "
            "(or pass the design, whose axial distance sets the limit)"
        )
    _warn_if_crowded(factors, actual)
    try:
        transform.check_domain(y, name=response)
    except RsmError as exc:
        raise RsmError(f"response column {response!r}: {exc}") from exc
    z = np.asarray(transform.forward(y), dtype=float)
    _check_response_spread(z, y, response, transform)
    labels, levels = _blocks(data, block)
    digest = sha256_hex(csv_text(data, used, raw))
    return FitData(
        factors=factors, response=response, actual=actual, coded=coded, y=y,
        z=z, transform=transform, block=block,
        block_labels=labels, block_levels=levels, data_hash=digest,
    )


#: A factor whose data span less than this fraction of its declared range is warned about.
CROWDED_SPAN = 0.1
#: Largest |response| (transformed) fitted: its sums of squares must stay finite.
MAX_RESPONSE = 1e100


def _warn_if_crowded(factors: Sequence[Factor], actual: np.ndarray) -> None:
    """Warn when a factor's data fill only a sliver of its box (a unit slip: m against mm)."""
    if len(actual) < 2:
        return
    for j, f in enumerate(factors):
        lo, hi = float(actual[:, j].min()), float(actual[:, j].max())
        share = (hi - lo) / (f.high - f.low)
        if share < CROWDED_SPAN:
            unit = f" {f.unit}" if f.unit else ""
            warnings.warn(
                f"factor {f.name!r}: the data span {lo:g} to {hi:g}, {100 * share:.3g} % of the "
                f"declared range [{f.low:g}, {f.high:g}]{unit}; are they in another unit? "
                "Runs crowded into a corner of the box make the model ill-conditioned",
                stacklevel=4)


def _check_response_spread(z: np.ndarray, y: np.ndarray, response: str,
                           transform: Transform) -> None:
    """A response that does not vary, or whose squares overflow, cannot be fitted."""
    scale = float(np.max(np.abs(z)))
    what = response if transform.is_identity else transform.label(response)
    if not scale < MAX_RESPONSE:
        i = int(np.argmax(np.abs(z)))
        raise RsmError(f"response {what!r}: data row {i + 1} is {y[i]:g}, beyond "
                       f"{MAX_RESPONSE:g} where sums of squares overflow; rescale the response "
                       "(another unit) or fix that run")
    if np.ptp(z) <= 1e-12 * max(scale, 1e-300):
        raise RsmError(f"response {what!r} has no variation (every run is {y[0]:g}); there is "
                       "nothing for a model to explain — check the response column")


def csv_text(data: pd.DataFrame, columns: Sequence[str],
             read: Mapping[str, pd.Series] | None = None) -> str:
    """``data.to_csv(index=False, columns=columns)``, the text the data hash is taken of.

    A table of float64/int64 columns without NaN and with plain names is joined here
    directly, the way pandas writes it (each value as ``astype(str)``, commas,
    ``os.linesep``), several times faster than ``to_csv``; anything else goes through
    ``to_csv``. ``read`` holds columns already taken from ``data``.

    >>> frame = pd.DataFrame({"x": [0.1, -2.0, 1e-300], "n": [1, 2, 3]})
    >>> csv_text(frame, ["n", "x"]) == frame.to_csv(index=False, columns=["n", "x"])
    True
    """
    columns = list(columns)
    arrays = []
    if data.columns.is_unique and len(set(columns)) == len(columns) and all(
        isinstance(c, str) and c and not set(c) & set(',"\r\n') for c in columns
    ):
        read = read or {}
        arrays = [(read[c] if c in read else data[c]).to_numpy() for c in columns]
    if not arrays or not all(
        a.dtype == np.int64 or (a.dtype == np.float64 and not np.isnan(a).any()) for a in arrays
    ):
        return data.to_csv(index=False, columns=columns)
    cells = np.column_stack([a.astype(str) for a in arrays])
    lines = [",".join(columns), *map(",".join, cells.tolist())]
    return os.linesep.join(lines) + os.linesep


def _blocks(data: pd.DataFrame, block: str | None) -> tuple[np.ndarray | None, tuple]:
    if block is None:
        return None, ()
    if block not in data.columns:
        raise RsmError(
            f"block column {block!r} is not in the data; the columns are {list(data.columns)}"
        )
    col = data[block]
    missing = np.flatnonzero(col.isna().to_numpy())
    if missing.size:
        raise RsmError(f"block column {block!r}: data row {int(missing[0]) + 1} has no block")
    labels = col.to_numpy()
    levels = tuple(sorted(pd.unique(col), key=_level_key))
    if len(levels) < 2:
        raise RsmError(
            f"block column {block!r} has a single level ({levels[0]!r}); leave out block="
        )
    return labels, levels


def _level_key(v) -> tuple:
    if isinstance(v, numbers.Real) and not (isinstance(v, float) and math.isnan(v)):
        return (0, float(v), "")
    return (1, 0.0, str(v))


def check_runs(n: int, p: int, what: Sequence[str]) -> None:
    """At least one residual degree of freedom for ``p`` coefficients on ``n`` runs."""
    if n <= p:
        raise RsmError(
            f"{n} runs for {p} model coefficients "
            f"({', '.join(what[:6])}{', ...' if p > 6 else ''}) "
            f"leave no residual degrees of freedom; add at least {p + 1 - n} run(s), or "
            f"choose a model with at most {n - 1} coefficient(s), the intercept included"
        )
