"""20-sim (SIDOPS) equation text for a submodel with the factors as input signals.

Paste the text into the submodel's equation editor; declare the factors as
input signals and the response as an output signal in its interface (the
names are listed in the header comment).

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("x", 0, 1),), response="y",
...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": 2.0})
>>> "y = eta;" in sidops(m)
True
"""

from __future__ import annotations

from rsm.codegen.describe import equation_lines, factor_lines, provenance_lines, target_names
from rsm.codegen.expression import ModelSource, as_model, back_transform, horner, render
from rsm.codegen.names import ascii_lines, line_comments


def sidops(model: ModelSource, name: str | None = None) -> str:
    """20-sim equation text; the output signal is named ``name`` (default: the response).

    Examples
    --------
    >>> import rsm
    >>> text = sidops(rsm.datasets.path("models/drag_eq7"))
    >>> [line.strip() for line in text.splitlines() if line.startswith("    F_axial =")]
    ['F_axial = 1.0/(eta*eta) - 6.0;']
    """
    m = as_model(model)
    args, out = target_names(m, name, "output name")
    header = [
        f"Response-surface model of {m.response} [{m.response_unit or 'no unit given'}]",
        f"input signals: {', '.join(args)}; output signal: {out}",
        *factor_lines(m, args),
        "Equation (transformed scale, factors in actual units):",
        *equation_lines(m, indent="  "),
        *provenance_lines(m),
    ]
    lines = [
        *line_comments("\n".join(header), "//"),
        "variables",
        "    real eta;",
        "equations",
        f"    eta = {render(horner(m), args)};",
        f"    {out} = {back_transform(m.transform, 'eta', 'sidops')};",
    ]
    return ascii_lines(lines)
