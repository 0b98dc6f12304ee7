"""Response transforms of the Box–Cox power family on ``y + k``.

Design-Expert names: none (λ = 1), square root (0.5), natural log (0),
base-10 log, inverse square root (−0.5), inverse (−1), or any power λ. The
constant ``k`` is added before transforming (the paper's drag model uses
``1/sqrt(F + 6)``). Fitting happens on the transformed scale; predictions and
generated code return the back-transformed value.

One table, :data:`TABLE`, holds each kind's λ, its code in the simulator kernel
and its back-transform ``g⁻¹`` written once against an :class:`Algebra`: numpy here
(:meth:`Transform.inverse`), sympy and each target's text in
:mod:`rsm.codegen.expression`. The pole rule is the table's too: every negative
power (λ < 0) has its pole at a linear predictor of 0 (:attr:`Transform.has_pole`).

Examples
--------
>>> t = Transform("inverse-sqrt", k=6.0)
>>> t.label("F")
'1/sqrt(F + 6)'
>>> round(float(t.inverse(t.forward(10.0))), 12)
10.0
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from rsm.errors import RsmError


@dataclass(frozen=True)
class Algebra:
    """The operations a back-transform is written with (numpy, sympy, a target's text)."""

    num: Callable[[float], Any]
    mul: Callable[[Any, Any], Any]
    div: Callable[[Any, Any], Any]
    exp: Callable[[Any], Any]
    pow: Callable[[Any, Any], Any]
    minus: Callable[[Any, float], Any]  # (body, k) -> body - k


#: Element-wise float64 arrays.
NUMPY = Algebra(num=float, mul=lambda a, b: a * b, div=lambda a, b: a / b, exp=np.exp,
                pow=lambda a, b: a ** b, minus=lambda body, k: body - k)


class Kind(NamedTuple):
    """One row of :data:`TABLE`."""

    #: Box–Cox λ (``log10`` is λ = 0 on another scale); None for ``power`` (given).
    lam: float | None
    #: Code of the kind in the simulator kernel (``drillstring.layout.TRANSFORM_CODES``).
    code: int
    #: ``g⁻¹(eta)`` before ``− k``, given the algebra and λ.
    inverse: Callable[[Any, Algebra, float | None], Any]


TABLE: dict[str, Kind] = {
    "none": Kind(1.0, 0, lambda e, a, lam: e),
    "sqrt": Kind(0.5, 1, lambda e, a, lam: a.mul(e, e)),
    "ln": Kind(0.0, 2, lambda e, a, lam: a.exp(e)),
    "log10": Kind(0.0, 3, lambda e, a, lam: a.pow(a.num(10.0), e)),
    "inverse-sqrt": Kind(-0.5, 4, lambda e, a, lam: a.div(a.num(1.0), a.mul(e, e))),
    "inverse": Kind(-1.0, 5, lambda e, a, lam: a.div(a.num(1.0), e)),
    "power": Kind(None, 6, lambda e, a, lam: a.exp(e) if lam == 0.0
                  else a.pow(e, a.num(1.0 / lam))),
}
KINDS = tuple(TABLE)
#: λ of each named transform.
LAMBDA = {kind: row.lam for kind, row in TABLE.items() if row.lam is not None}
#: Kernel code of each kind.
CODES = {kind: row.code for kind, row in TABLE.items()}


def has_pole(lam: float) -> bool:
    """True for a transform whose response → ∞ as the linear predictor → 0 (λ < 0)."""
    return lam < 0.0


@dataclass(frozen=True)
class Transform:
    """A response transform ``g(y + k)``.

    Parameters
    ----------
    kind:
        One of ``none``, ``sqrt``, ``ln``, ``log10``, ``inverse-sqrt``,
        ``inverse``, ``power``.
    k:
        Constant added to the response first (needed when ``min(y) <= 0``).
    lam:
        The power for ``kind="power"`` (λ = 0 means ln).
    """

    kind: str = "none"
    k: float = 0.0
    lam: float | None = None

    def __post_init__(self) -> None:
        kind = "none" if self.kind is None else str(self.kind).lower()
        if kind not in KINDS:
            raise RsmError(f"unknown transform {self.kind!r}; use one of {list(KINDS)}")
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "k", float(self.k))
        if kind == "power":
            if self.lam is None:
                raise RsmError("Transform('power') needs lam=, the Box–Cox exponent (e.g. 0.33)")
            object.__setattr__(self, "lam", float(self.lam))
        elif self.lam is not None and float(self.lam) != LAMBDA[kind]:
            raise RsmError(
                f"transform {kind!r} has λ = {LAMBDA[kind]}; lam={self.lam} contradicts it"
            )
        else:
            object.__setattr__(self, "lam", LAMBDA[kind])

    @classmethod
    def from_lambda(cls, lam: float, k: float = 0.0) -> Transform:
        """The named transform for a standard λ, else ``power``."""
        for kind in ("none", "sqrt", "ln", "inverse-sqrt", "inverse"):
            if float(lam) == LAMBDA[kind]:
                return cls(kind, k=k)
        return cls("power", k=k, lam=lam)

    @property
    def has_pole(self) -> bool:
        """True when the back-transform has a pole at a linear predictor of 0 (λ < 0)."""
        return has_pole(self.lam)

    @property
    def is_identity(self) -> bool:
        """True when the response is modelled as is (no transform, k = 0)."""
        return self.kind == "none" and self.k == 0.0

    def check_domain(self, y: ArrayLike, name: str = "response") -> None:
        """Raise :class:`RsmError` when the transform is undefined for some ``y``.

        The message counts rows from 1 (the first data row is row 1).

        >>> Transform("ln").check_domain([2.0, -1.0], name="F")
        Traceback (most recent call last):
        ...
        rsm.errors.RsmError: transform 'ln' needs F + k > 0, but data row 2 has F + k = -1; ...
        """
        if self.kind == "none":
            return
        y = np.asarray(y, dtype=float) + self.k
        strict = self.kind != "sqrt" and not (self.kind == "power" and self.lam > 0)
        bad = np.flatnonzero(y <= 0) if strict else np.flatnonzero(y < 0)
        if bad.size:
            need = "> 0" if strict else ">= 0"
            raise RsmError(
                f"transform {self.kind!r} needs {name} + k {need}, but data row {int(bad[0]) + 1} "
                f"has {name} + k = {y[bad[0]]:g}; choose a constant k > "
                f"{-float(np.min(y - self.k)):g} or another transform"
            )

    def forward(self, y: ArrayLike) -> np.ndarray:
        """Response -> transformed scale."""
        z = np.asarray(y, dtype=float) + self.k
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.kind == "none":
                return z
            if self.kind == "sqrt":
                return np.sqrt(z)
            if self.kind == "ln" or (self.kind == "power" and self.lam == 0.0):
                return np.log(z)
            if self.kind == "log10":
                return np.log10(z)
            if self.kind == "inverse-sqrt":
                return 1.0 / np.sqrt(z)
            if self.kind == "inverse":
                return 1.0 / z
            return z**self.lam

    def inverse(self, w: ArrayLike) -> np.ndarray:
        """Transformed scale -> response (``1/w² − k`` for the inverse square root)."""
        w = np.asarray(w, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return NUMPY.minus(TABLE[self.kind].inverse(w, NUMPY, self.lam), self.k)

    def label(self, response: str) -> str:
        """The transformed response as printed in equations: ``1/sqrt(F + 6)``."""
        if self.k == 0:
            inner = response
        else:
            inner = f"{response} {'+' if self.k > 0 else '-'} {abs(self.k):g}"
        wrapped = f"({inner})" if self.k != 0 else inner
        return {
            "none": wrapped if self.k else response,
            "sqrt": f"sqrt({inner})",
            "ln": f"ln({inner})",
            "log10": f"log10({inner})",
            "inverse-sqrt": f"1/sqrt({inner})",
            "inverse": f"1/{wrapped}",
            "power": f"{wrapped}^{self.lam:g}",
        }[self.kind]

    def to_dict(self) -> dict:
        """JSON form ``{"kind", "k", "lam"}``."""
        return {"kind": self.kind, "k": self.k, "lam": self.lam}

    @classmethod
    def from_dict(cls, d: dict | None) -> Transform:
        """Inverse of :meth:`to_dict`; ``None`` or ``{}`` is no transform."""
        if not d:
            return cls()
        kind = d.get("kind", "none")
        return cls(kind, k=d.get("k", 0.0), lam=d.get("lam") if kind == "power" else None)
