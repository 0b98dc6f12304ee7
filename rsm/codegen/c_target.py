"""C99 single-header source: ``double NAME(double x1, …)`` and ``NAME_eta``.

Include the header anywhere for the declarations; in exactly one
translation unit define ``<NAME>_IMPLEMENTATION`` (upper case) before
including it to get the definitions (the usual single-header pattern). Link
with ``-lm``.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("x", 0, 1),), response="y",
...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": 2.0})
>>> "double y(double x)" in c_source(m)
True
"""

from __future__ import annotations

from rsm.codegen.describe import equation_lines, factor_lines, provenance_lines, target_names
from rsm.codegen.expression import ModelSource, as_model, back_transform, horner, render
from rsm.codegen.names import (
    ascii_lines,
    block_comment_text,
    distinct,
)


def header_macros(model: ModelSource, name: str | None = None) -> tuple[str, str]:
    """The include guard and the ``<NAME>_IMPLEMENTATION`` macro of :func:`c_source`.

    Never an argument's name: a factor called ``F_AXIAL_H`` would otherwise be
    expanded away by the preprocessor inside the prototypes.

    >>> import rsm
    >>> header_macros(rsm.datasets.path("models/drag_eq7"))
    ('F_AXIAL_H', 'F_AXIAL_IMPLEMENTATION')
    """
    m = as_model(model)
    args, func = target_names(m, name, "function name")
    return (distinct(f"{func.upper()}_H", args),
            distinct(f"{func.upper()}_IMPLEMENTATION", args))


def c_source(model: ModelSource, name: str | None = None) -> str:
    """C99 header text for ``model``; the function is named ``name`` (default: the response).

    Examples
    --------
    >>> import rsm
    >>> src = c_source(rsm.datasets.path("models/drag_eq7"))
    >>> [line for line in src.splitlines() if line.startswith("double F_axial(")][0]
    'double F_axial(double dmin, double tau, double kappa, double rho, double v);'
    """
    m = as_model(model)
    args, func = target_names(m, name, "function name")
    params = ", ".join(f"double {a}" for a in args)
    guard, impl = header_macros(m, name)
    comment = [
        f"{func}: response-surface model of {m.response} [{m.response_unit or 'no unit given'}]",
        "",
        "Equation (transformed scale, factors in actual units):",
        *equation_lines(m, indent="  "),
        "",
        f"{func}() returns {back_transform(m.transform, f'{func}_eta()', 'c')}.",
        "Arguments (actual units):",
        *[f"  {line}" for line in factor_lines(m, args)],
        "",
        *provenance_lines(m),
        f"Define {impl} in one translation unit before including this file.",
    ]
    lines = [
        "/*",
        *[f" * {block_comment_text(line)}".rstrip() for line in "\n".join(comment).split("\n")],
        " */",
        f"#ifndef {guard}",
        f"#define {guard}",
        "",
        "#include <math.h>",
        "",
        "/* Polynomial on the transformed scale (Horner form). */",
        f"double {func}_eta({params});",
        f"/* Back-transformed response in {block_comment_text(m.response_unit or 'its unit')}. */",
        f"double {func}({params});",
        "",
        f"#ifdef {impl}",
        f"double {func}_eta({params})",
        "{",
        f"    return {render(horner(m), args)};",
        "}",
        "",
        f"double {func}({params})",
        "{",
        f"    const double eta = {func}_eta({', '.join(args)});",
        f"    return {back_transform(m.transform, 'eta', 'c')};",
        "}",
        f"#endif /* {impl} */",
        "",
        f"#endif /* {guard} */",
    ]
    return ascii_lines(lines)
