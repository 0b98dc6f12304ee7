"""Factors and the coded <-> actual transformation.

coded = (actual - centre) / half_range with centre = (low + high)/2 and
half_range = (high - low)/2, so ``low`` and ``high`` are the -1/+1 (factorial)
levels, exactly as in Design-Expert and R ``rsm``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rsm.errors import RsmError

#: An identifier: letters, digits and '_', not starting with a digit (matched in full,
#: so a trailing newline is not an identifier either).
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def is_name(text: object) -> bool:
    r"""True for an identifier-like name (the whole string; ``'a\n'`` is not one).

    >>> is_name("dmin"), is_name("a\n"), is_name("2x")
    (True, False, False)
    """
    return isinstance(text, str) and _NAME.fullmatch(text) is not None


@dataclass(frozen=True)
class Factor:
    """A numeric factor with its factorial range and unit.

    Parameters
    ----------
    name:
        Identifier-like name (letters, digits, underscore; not starting with a
        digit). Term labels are built from it (``dmin*tau^2``) and generated
        code uses it as a variable name, so nothing else is accepted.
    low, high:
        Actual values at coded -1 and +1.
    unit:
        Unit string, e.g. ``"mm"`` or ``"kg/m^3"``; carried into designs,
        model files and generated code.

    Examples
    --------
    >>> f = Factor("tau", 0.0, 10.0, "Pa")
    >>> f.to_coded(7.5)
    0.5
    >>> f.to_actual(-1.0)
    0.0
    """

    name: str
    low: float
    high: float
    unit: str = ""

    def __post_init__(self) -> None:
        if not is_name(self.name):
            raise RsmError(
                f"factor name {self.name!r} is not an identifier; use letters, digits "
                "and '_' only, starting with a letter (e.g. 'dmin', 'rho')"
            )
        if self.name == "Intercept":
            raise RsmError("factor name 'Intercept' is reserved for the model constant; rename it")
        try:
            if isinstance(self.low, bool) or isinstance(self.high, bool):
                raise TypeError("a Boolean is not a number")
            low, high = float(self.low), float(self.high)
        except (TypeError, ValueError) as exc:
            raise RsmError(
                f"factor {self.name!r}: low/high must be numbers, got {self.low!r}, {self.high!r}"
            ) from exc
        if not (math.isfinite(low) and math.isfinite(high)):
            raise RsmError(f"factor {self.name!r}: low/high must be finite, got {low}, {high}")
        if not low < high:
            raise RsmError(
                f"factor {self.name!r}: low ({low:g}) must be below high ({high:g}); "
                "swap or widen the limits"
            )
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        if not isinstance(self.unit, str):
            raise RsmError(f"factor {self.name!r}: unit must be a string, got {self.unit!r}")

    @property
    def center(self) -> float:
        """Actual value at coded 0."""
        return (self.low + self.high) / 2.0

    @property
    def half_range(self) -> float:
        """Actual distance from the centre to coded ±1."""
        return (self.high - self.low) / 2.0

    def to_coded(self, actual: ArrayLike) -> float | np.ndarray:
        """Actual value(s) -> coded value(s)."""
        coded = (np.asarray(actual, dtype=float) - self.center) / self.half_range
        return float(coded) if coded.ndim == 0 else coded

    def to_actual(self, coded: ArrayLike) -> float | np.ndarray:
        """Coded value(s) -> actual value(s)."""
        actual = np.asarray(coded, dtype=float) * self.half_range + self.center
        return float(actual) if actual.ndim == 0 else actual

    def label(self) -> str:
        """``name [unit]`` for axis labels and tables."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def to_dict(self) -> dict:
        """JSON form ``{"name", "low", "high", "unit"}`` used by design and model files."""
        return {"name": self.name, "low": self.low, "high": self.high, "unit": self.unit}

    @classmethod
    def from_dict(cls, d: dict) -> Factor:
        """Inverse of :meth:`to_dict`; a missing key is an :class:`RsmError`."""
        if not isinstance(d, dict):
            raise RsmError(f"a factor entry must be a JSON object, got {d!r}")
        try:
            return cls(d["name"], d["low"], d["high"], d.get("unit", ""))
        except KeyError as exc:
            raise RsmError(f"factor entry {d!r} lacks the key {exc.args[0]!r}") from exc

    @classmethod
    def parse(cls, spec: str) -> Factor:
        """Parse the CLI form ``NAME:LOW:HIGH[:UNIT]``.

        >>> Factor.parse("rho:800:1500:kg/m^3")
        Factor(name='rho', low=800.0, high=1500.0, unit='kg/m^3')
        """
        parts = spec.split(":", 3)
        if len(parts) < 3:
            raise RsmError(
                f"factor spec {spec!r} must be NAME:LOW:HIGH[:UNIT], e.g. 'tau:0:10:Pa'"
            )
        name, low, high = parts[:3]
        unit = parts[3] if len(parts) == 4 else ""
        try:
            lo, hi = float(low), float(high)
        except ValueError as exc:
            raise RsmError(
                f"factor spec {spec!r}: LOW and HIGH must be numbers, e.g. 'tau:0:10:Pa'"
            ) from exc
        return cls(name, lo, hi, unit)


def check_factors(factors: Sequence[Factor]) -> tuple[Factor, ...]:
    """Validate a factor list (type, non-empty, unique names) and return it as a tuple."""
    factors = tuple(factors)
    if not factors:
        raise RsmError("at least one factor is needed")
    for f in factors:
        if not isinstance(f, Factor):
            raise RsmError(f"expected rsm.Factor objects, got {f!r}; build them with rsm.Factor()")
    names = [f.name for f in factors]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise RsmError(f"duplicate factor names {dup}; every factor needs a distinct name")
    return factors


def to_coded(factors: Sequence[Factor], actual: np.ndarray) -> np.ndarray:
    """Columns of actual values (n, k) -> coded (n, k)."""
    a = np.asarray(actual, dtype=float)
    c = np.array([f.center for f in factors])
    h = np.array([f.half_range for f in factors])
    return (a - c) / h


def to_actual(factors: Sequence[Factor], coded: np.ndarray) -> np.ndarray:
    """Columns of coded values (n, k) -> actual (n, k)."""
    x = np.asarray(coded, dtype=float)
    c = np.array([f.center for f in factors])
    h = np.array([f.half_range for f in factors])
    return x * h + c
