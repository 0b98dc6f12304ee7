"""The model as an expression: sympy form, Horner evaluation tree, infix rendering.

Everything is built from the model's term list and its coefficients in actual
units (``ResponseModel.coefficients_actual``, derived exactly from the coded
ones), so no generated artefact ever re-expands or retypes a formula.

Evaluation uses a multivariate Horner scheme: ``p = c + x_i·p_i + x_j·p_j + …``
where each ``p_i`` is again such a form, choosing first the factor that occurs
in most of the remaining monomials. Shared factors are therefore multiplied
once (the common subexpressions of a polynomial), and the 24-term ζ model needs
fewer multiplications than its expanded sum.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(
...     factors=(Factor("x", 0, 1), Factor("y", 0, 1)), response="z",
...     terms=("Intercept", "x", "y", "x*y"),
...     coefficients_actual={"Intercept": 1.0, "x": 2.0, "y": -3.0, "x*y": 4.0})
>>> expression(m)
4.0*x*y + 2.0*x - 3.0*y + 1.0
>>> render(horner(m), ("x", "y"))
'1.0 + x*(2.0 + 4.0*y) - 3.0*y'
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias

import sympy

from rsm.errors import RsmError
from rsm.model import ResponseModel, as_model
from rsm.terms import Term, parse_term
from rsm.transform import TABLE, Algebra, Transform

if TYPE_CHECKING:
    from rsm.fit import FitResult

#: What every codegen function takes as ``model``: the data-only model, a fit
#: result (its ``.model`` is used) or the path of a model JSON file.
ModelSource: TypeAlias = "ResponseModel | FitResult | str | os.PathLike[str]"


def polynomial(model: ResponseModel) -> dict[Term, float]:
    """Nonzero monomial coefficients in actual units, keyed by exponent tuple."""
    names = model.factor_names
    return {
        parse_term(label, names): float(c)
        for label, c in model.coefficients_actual.items()
        if c != 0.0
    }


@dataclass(frozen=True)
class Horner:
    """``constant + Σ x[var]·child`` — one level of the Horner tree."""

    constant: float
    branches: tuple[tuple[int, Horner], ...] = ()


def horner(model: ResponseModel) -> Horner:
    """The Horner tree of the model's polynomial (transformed scale, actual units)."""
    return _horner(polynomial(model))


def _horner(poly: dict[Term, float]) -> Horner:
    constant = 0.0
    rest: dict[Term, float] = {}
    for term, c in poly.items():
        if any(term):
            rest[term] = c
        else:
            constant = c
    branches = []
    while rest:
        k = len(next(iter(rest)))
        counts = [sum(1 for t in rest if t[i]) for i in range(k)]
        var = max(range(k), key=lambda i: (counts[i], -i))
        inner = {}
        for t in [t for t in rest if t[var]]:
            lowered = list(t)
            lowered[var] -= 1
            inner[tuple(lowered)] = rest.pop(t)
        branches.append((var, _horner(inner)))
    return Horner(constant, tuple(branches))


def number(value: float) -> str:
    """Shortest round-trip decimal of a float64 (valid in Python, C, Modelica, 20-sim)."""
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise RsmError(f"cannot write the non-finite number {text} into generated code")
    return text


def render(tree: Horner, names: Sequence[str], fmt: Callable[[float], str] = number) -> str:
    """Infix text of a Horner tree with ``+ - * ( )`` only (common to every target)."""
    parts: list[tuple[bool, str]] = []
    if tree.constant != 0.0 or not tree.branches:
        parts.append((tree.constant < 0, fmt(abs(tree.constant))))
    for var, child in tree.branches:
        if not child.branches:
            parts.append((child.constant < 0, f"{fmt(abs(child.constant))}*{names[var]}"))
        else:
            parts.append((False, f"{names[var]}*({render(child, names, fmt)})"))
    text = ""
    for i, (negative, body) in enumerate(parts):
        if i == 0:
            text = f"-{body}" if negative else body
        else:
            text += f" - {body}" if negative else f" + {body}"
    return text


#: How each target spells the functions a back-transform needs.
SPELLING = {
    "python": {"exp": "math.exp({})", "pow": "({}) ** ({})"},
    "c": {"exp": "exp({})", "pow": "pow({}, {})"},
    "modelica": {"exp": "exp({})", "pow": "({})^({})"},
    "sidops": {"exp": "exp({})", "pow": "({})^({})"},
}


def text_algebra(target: str) -> Algebra:
    """Infix text in the spelling of ``target`` (python, c, modelica, sidops)."""
    spell = SPELLING[target]
    return Algebra(
        num=number,
        mul=lambda a, b: f"{a}*{b}",
        div=lambda a, b: f"{a}/({b})" if any(ch in b for ch in "+-*/ ") else f"{a}/{b}",
        exp=spell["exp"].format,
        pow=spell["pow"].format,
        minus=lambda body, k: f"{body} {'-' if k > 0 else '+'} {number(abs(k))}",
    )


def _sympy_number(value: float) -> sympy.Expr:
    return sympy.Integer(int(value)) if float(value).is_integer() else sympy.Float(value)


#: Sympy expressions; coefficients as sympy Floats carrying the float64 values exactly.
SYMPY = Algebra(
    num=_sympy_number,
    mul=lambda a, b: a * b,
    div=lambda a, b: a / b,
    exp=sympy.exp,
    pow=lambda a, b: a**b,
    minus=lambda body, k: body - sympy.Float(k),
)

def inverse_transform(transform: Transform, eta: Any, algebra: Algebra) -> Any:
    """The response ``g⁻¹(eta) − k`` of ``transform`` written in ``algebra``.

    >>> inverse_transform(Transform("inverse", k=-0.5), sympy.Symbol("eta"), SYMPY)
    0.5 + 1/eta
    """
    body = TABLE[transform.kind].inverse(eta, algebra, transform.lam)
    return body if transform.k == 0.0 else algebra.minus(body, transform.k)


def back_transform(transform: Transform, eta: str, target: str) -> str:
    """Infix text of the response from the linear predictor ``eta`` (``1/eta² − k`` …).

    >>> back_transform(Transform("inverse-sqrt", k=6), "eta", "c")
    '1.0/(eta*eta) - 6.0'
    """
    return inverse_transform(transform, eta, text_algebra(target))


def symbols(model: ResponseModel) -> tuple[sympy.Symbol, ...]:
    """Real sympy symbols named after the factors, in factor order."""
    return tuple(sympy.Symbol(n, real=True) for n in model.factor_names)


def _sym_horner(tree: Horner, xs: Sequence[sympy.Symbol]) -> sympy.Expr:
    expr = sympy.Float(tree.constant) if tree.constant != 0.0 else sympy.Integer(0)
    for var, child in tree.branches:
        expr = expr + xs[var] * _sym_horner(child, xs)
    return expr


def linear_predictor_expression(model: ModelSource, form: str = "expanded") -> sympy.Expr:
    """The polynomial on the transformed scale; ``form`` is ``expanded`` or ``horner``."""
    m = as_model(model)
    xs = symbols(m)
    if form == "horner":
        return _sym_horner(horner(m), xs)
    if form != "expanded":
        raise RsmError(f"form must be 'expanded' or 'horner', got {form!r}")
    return sympy.Add(*[
        sympy.Float(c) * sympy.Mul(*[x**e for x, e in zip(xs, term, strict=True)])
        for term, c in polynomial(m).items()
    ])


def expression(model: ModelSource, form: str = "expanded") -> sympy.Expr:
    """Sympy expression of the back-transformed response in actual units.

    Parameters
    ----------
    model:
        A ``ResponseModel``, a ``FitResult`` or a model JSON path.
    form:
        ``"expanded"`` (sum of monomials) or ``"horner"`` (nested evaluation form).

    Coefficients are sympy Floats carrying the float64 values exactly.

    Examples
    --------
    >>> import rsm
    >>> y = expression(rsm.datasets.path("models/drag_eq7"))
    >>> point = {"dmin": 0.036, "tau": 5, "kappa": 1, "rho": 750, "v": 0.75}
    >>> round(float(y.subs({x: point[x.name] for x in y.free_symbols})), 2)  # F_axial in N
    36.91
    """
    m = as_model(model)
    return inverse_transform(m.transform, linear_predictor_expression(m, form), SYMPY)
