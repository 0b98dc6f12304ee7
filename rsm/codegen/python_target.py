"""Standalone Python module source: numpy + numba only, never ``rsm``.

The module carries the model as data (``FACTORS``, ``RESPONSE``,
``TRANSFORM``, ``TERMS``, ``COEFFICIENTS`` in actual units, ``MODEL`` — the
whole model file as a dict, ``DOMAIN``, ``AUDIT``) and these functions:

* ``predict_scalar(x1, …, xk)`` — ``@njit(cache=True)``, positional float64
  arguments in factor order, actual units, back-transformed; callable from
  other numba code (a simulator kernel). Compiled with numba's ``numpy``
  error model: at a pole (``eta = 0``) it returns ``inf`` like C, instead of
  raising ZeroDivisionError inside the caller's kernel;
* ``linear_predictor_scalar(x1, …, xk)`` — the same for the polynomial on
  the transformed scale (a simulator guards a pole with it);
* ``predict(x1, …, xk)`` — vectorised over broadcastable arrays (positional or
  by factor name), an njit loop over ``predict_scalar``;
* ``check_domain(x1, …, xk, policy="raise")`` — the validity box, the
  transform's pole/range and an optional bound, with policy ``clip``,
  ``warn``, ``raise`` or ``extrapolate``.

Identifiers come from :mod:`rsm.codegen.names`; data constants are written with
``repr`` of plain str/float/dict values and free text only inside an escaped
docstring, so no name or note in a model file can become code.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("x", 0, 1),), response="y",
...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": 2.0})
>>> src = python_module(m, "demo")
>>> "def predict_scalar(x):" in src and "eta = 1.0 + 2.0*x" in src
True
"""

from __future__ import annotations

import json
import os
import pprint
from pathlib import Path

from rsm.codegen.audit import AuditReport, validity_domain
from rsm.codegen.describe import equation_lines, factor_lines, provenance_lines
from rsm.codegen.expression import ModelSource, as_model, back_transform, horner, render
from rsm.codegen.names import docstring_text, identifier, module_name, unique_identifiers
from rsm.fileio import write_text_atomic
from rsm.model import ResponseModel

_TEMPLATE = '''\
"""{docstring}"""

{math_import}import warnings

import numpy as np
from numba import njit

FACTORS = {factors}
RESPONSE = {response}
TRANSFORM = {transform}
TERMS = {terms}
#: Coefficients of the polynomial on the transformed scale, actual units, full precision.
COEFFICIENTS = {coefficients}
#: The whole model file (drillrsm.model/1) as plain data: rsm.ResponseModel.from_dict(MODEL).
MODEL = {model_data}
#: What check_domain enforces: the validity box, the transform's range, an upper bound.
DOMAIN = {domain}
#: Summary of rsm.codegen.audit over DOMAIN["box"] (None when no audit was run).
AUDIT = {audit}
POLICIES = ("clip", "warn", "raise", "extrapolate")


class DomainError(ValueError):
    """Inputs outside the model's validity domain (policy "raise")."""


class DomainWarning(UserWarning):
    """Inputs outside the model's validity domain (policy "warn" or "clip")."""


@njit(cache=True, error_model="numpy")
def predict_scalar({args}):
    """{response_name} at one point (float64 arguments in factor order, actual units)."""
    eta = {eta}
    return {back}


@njit(cache=True, error_model="numpy")
def linear_predictor_scalar({args}):
    """The polynomial on the transformed scale at one point (to guard a pole: eta -> 0)."""
    return {eta}


@njit(cache=True, error_model="numpy")
def _predict_loop({args}, out):
    for i in range(out.size):
        out[i] = predict_scalar({indexed})


def _columns(values):
    cols = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in values])
    # Contiguous without copying what already is (0-d inputs keep their shape).
    return [np.ascontiguousarray(c).reshape(c.shape) for c in cols]


def linear_predictor({args}):
    """The polynomial (transformed scale) at broadcastable arrays, numpy only."""
    {args_tuple} = _columns(({args},))
    return np.zeros({first}.shape) + ({eta})


def predict({args}):
    """{response_name} at broadcastable arrays (positional in factor order or by name)."""
    cols = _columns(({args},))
    shape = cols[0].shape
    out = np.empty(cols[0].size)
    _predict_loop(*[c.ravel() for c in cols], out)
    return out.reshape(shape) if shape else float(out[0])


def check_domain({args}, policy="raise"):
    """Check inputs against DOMAIN; return them as float arrays (clipped for "clip").

    "raise" raises DomainError on any point outside the box, in the transform's
    pole/invalid region or above the bound; "warn" issues a DomainWarning;
    "clip" clips to the box and warns about what clipping cannot fix (a pole
    inside the box); "extrapolate" checks nothing.
    """
    if policy not in POLICIES:
        raise ValueError(f"policy must be one of {{POLICIES}}, got {{policy!r}}")
    cols = _columns(({args},))
    if policy == "extrapolate":
        return tuple(cols)
    problems = []
    for i, factor in enumerate(FACTORS):
        low, high = DOMAIN["box"][factor["name"]]
        outside = (cols[i] < low) | (cols[i] > high)
        if policy == "clip":
            cols[i] = np.clip(cols[i], low, high)
        elif outside.any():
            problems.append(
                f"{{factor['name']}} outside {{low:g}} .. {{high:g}} {{factor['unit']}} "
                f"at {{int(outside.sum())}} point(s)"
            )
    eta = linear_predictor(*cols)
    rng = DOMAIN["transform_range"]
    if rng is not None:
        bad = eta <= rng["limit"] if rng["strict"] else eta < rng["limit"]
        if bad.any():
            what = "pole (response unbounded)" if rng["pole"] else "range"
            problems.append(
                f"the transform {{TRANSFORM['label']}} is outside its {{what}} "
                f"(eta {{'<=' if rng['strict'] else '<'}} {{rng['limit']:g}}) at "
                f"{{int(bad.sum())}} point(s)"
            )
    if DOMAIN["bound"] is not None:
        above = predict(*cols) > DOMAIN["bound"]
        if np.any(above):
            problems.append(
                f"{{RESPONSE['name']}} exceeds {{DOMAIN['bound']:g}} {{RESPONSE['unit']}} at "
                f"{{int(np.sum(above))}} point(s)"
            )
    if problems:
        message = f"{{RESPONSE['name']}} model domain: " + "; ".join(problems)
        if policy == "raise":
            raise DomainError(message)
        warnings.warn(message, DomainWarning, stacklevel=2)
    return tuple(cols)
'''


def python_module(model: ModelSource, name: str = "model",
                  audit: AuditReport | None = None) -> str:
    """Source text of a standalone module for ``model`` (see the module docstring).

    Parameters
    ----------
    model:
        ``ResponseModel``, ``FitResult`` or model JSON path.
    name:
        Module name (sanitised into an identifier; used in the docstring).
    audit:
        An :func:`rsm.codegen.audit` report: its box and bound become ``DOMAIN``
        and its summary ``AUDIT``. Without one, ``DOMAIN`` is the fitted box.

    Examples
    --------
    >>> import rsm
    >>> src = python_module(rsm.datasets.path("models/drag_eq7"), "drag")
    >>> src.splitlines()[0].lstrip('"')
    'drag: response-surface model of F_axial [N].'
    >>> "def predict_scalar(dmin, tau, kappa, rho, v):" in src
    True
    """
    m = as_model(model)
    args = unique_identifiers(m.factor_names)
    module = identifier(name, "module name")
    eta = render(horner(m), args)
    back = back_transform(m.transform, "eta", "python")
    domain = validity_domain(m, audit)
    return _TEMPLATE.format(
        docstring=docstring_text(_docstring(m, module, args, audit)),
        factors=_literal(tuple(
            {"name": f.name, "argument": a, "unit": f.unit, "low": f.low, "high": f.high}
            for a, f in zip(args, m.factors, strict=True)
        )),
        response=_literal({"name": m.response, "unit": m.response_unit}),
        transform=_literal({**m.transform.to_dict(), "label": m.transform.label(m.response)}),
        terms=_literal(tuple(m.coefficients_actual)),
        coefficients=_literal(dict(m.coefficients_actual)),
        domain=_literal(domain),
        model_data=_literal(json.loads(json.dumps(m.to_dict(), allow_nan=False))),
        audit=_literal(None if audit is None else audit.to_dict()),
        args=", ".join(args),
        args_tuple=", ".join(args) + ("," if len(args) == 1 else ""),
        first=args[0],
        indexed=", ".join(f"{a}[i]" for a in args),
        eta=eta,
        back=back,
        math_import="import math\n" if "math." in back else "",
        response_name=identifier(m.response, "response name"),
    )


def _literal(value) -> str:
    # pprint writes str/float/dict/tuple/None as Python literals (strings via repr).
    return pprint.pformat(value, width=96, sort_dicts=False, compact=True)


def _docstring(m: ResponseModel, module: str, args: tuple[str, ...], audit) -> str:
    lines = [
        f"{module}: response-surface model of {m.response}"
        + (f" [{m.response_unit}]" if m.response_unit else "") + ".",
        "",
        "Equation (transformed scale, factors in actual units):",
        "",
        *equation_lines(m),
        "",
        f"predict(...) returns the back-transformed response: {m.response} = "
        f"{back_transform(m.transform, 'eta', 'python')} with eta the polynomial "
        "(evaluated in Horner form).",
        "",
        "Factors (argument order):",
        *[f"    {line}" for line in factor_lines(m, args)],
        "",
        "Provenance:",
        *[f"    {line}" for line in provenance_lines(m)],
    ]
    if audit is not None:
        lines += ["", *str(audit).split("\n")]
    lines += [
        "",
        "Needs only numpy and numba. predict_scalar is @njit(cache=True) and may be called",
        "from other numba code with float64 positional arguments in factor order.",
    ]
    return "\n".join(lines)


def write_module(model: ModelSource, path: str | os.PathLike, force: bool = False,
                 audit: AuditReport | None = None) -> Path:
    """Write :func:`python_module` atomically to ``path`` (module name = file stem).

    Refuses (:class:`RsmError`, suggesting a file name) a path whose stem cannot be
    imported as a module, e.g. ``bad-name.py`` or ``class.py``.

    Examples
    --------
    >>> import pathlib, tempfile, rsm
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = write_module(rsm.datasets.path("models/drag_eq7"),
    ...                         pathlib.Path(tmp) / "drag.py")
    ...     print(path.name, "MODEL = {" in path.read_text())
    drag.py True
    """
    return write_text_atomic(path, python_module(model, module_name(path), audit=audit),
                             force=force)
