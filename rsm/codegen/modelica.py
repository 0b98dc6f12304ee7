"""A Modelica function of the model (inputs in actual units, output back-transformed).

Units go into the description strings, not ``unit=`` attributes: model files
carry free-form unit text (``Pa·s^n``) that is not always valid Modelica unit
syntax.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("x", 0, 1, "m"),), response="y",
...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": 2.0})
>>> print(modelica(m).splitlines()[-1])
end y;
"""

from __future__ import annotations

from rsm.codegen.describe import equation_lines, provenance_lines, target_names
from rsm.codegen.expression import (
    ModelSource,
    as_model,
    back_transform,
    horner,
    number,
    render,
)
from rsm.codegen.names import (
    ascii_lines,
    block_comment_text,
    distinct,
    quoted_string,
)


def modelica(model: ModelSource, name: str | None = None) -> str:
    """Modelica ``function`` text; named ``name`` (default: the response).

    Examples
    --------
    >>> import rsm
    >>> modelica(rsm.datasets.path("models/drag_eq7"), name="drag").splitlines()[0]
    'function drag "Response-surface model of F_axial [N]"'
    """
    m = as_model(model)
    args, func = target_names(m, name, "function name")
    out_name = distinct("y", (*args, func))
    unit = m.response_unit or "no unit given"
    doc = [*equation_lines(m, indent=""), *provenance_lines(m)]
    lines = [
        f"function {func} {quoted_string(f'Response-surface model of {m.response} [{unit}]')}",
        *[
            f"  input Real {a} "
            + quoted_string(f"{f.name} [{f.unit or 'no unit given'}], fitted box "
                            f"{number(f.low)} .. {number(f.high)}") + ";"
            for a, f in zip(args, m.factors, strict=True)
        ],
        f"  output Real {out_name} {quoted_string(f'{m.response} [{unit}]')};",
        "protected",
        f"  Real eta {quoted_string('polynomial on the transformed scale')};",
        "algorithm",
        f"  eta := {render(horner(m), args)};",
        f"  {out_name} := {back_transform(m.transform, 'eta', 'modelica')};",
        "  /*",
        *[f"   {block_comment_text(line)}".rstrip() for line in "\n".join(doc).split("\n")],
        "  */",
        f"end {func};",
    ]
    return ascii_lines(lines)
