"""Code generation from a fitted model: one term list, many targets, nothing retyped.

* :func:`expression` — sympy expression of the back-transformed response;
* :func:`python_module` / :func:`write_module` — standalone numpy + numba module;
* :func:`compile` — an in-memory numba dispatcher ``f(x1, …, xk)``;
* :func:`c_source`, :func:`modelica`, :func:`sidops`, :func:`latex` — other targets;
* :func:`write_fmu` — an FMI 2.0 FMU (Model Exchange + Co-Simulation) built from the C target;
* :func:`audit` — range, sign, poles and bounds of the model over a box.

``model`` may be a ``ResponseModel``, a ``FitResult`` (its ``.model``) or the
path of a model JSON file (data only: never pickled or evaluated).

Examples
--------
>>> import rsm
>>> m = rsm.ResponseModel.load(rsm.datasets.path("models/zeta_eq6"))
>>> len(m.coefficients_actual)
24
"""

from rsm.codegen.audit import AuditReport, audit
from rsm.codegen.c_target import c_source
from rsm.codegen.compile import compile
from rsm.codegen.expression import expression
from rsm.codegen.fmu import write_fmu
from rsm.codegen.latex import latex
from rsm.codegen.modelica import modelica
from rsm.codegen.python_target import python_module, write_module
from rsm.codegen.sidops import sidops

#: The targets of ``drillrsm codegen --target`` and the function producing each (their
#: file suffixes: :data:`rsm.targets.SUFFIX`).
TARGETS = {
    "python": python_module,
    "c": c_source,
    "modelica": modelica,
    "sidops": sidops,
    "latex": latex,
}

__all__ = [
    "AuditReport", "TARGETS", "audit", "c_source", "compile", "expression", "latex",
    "modelica", "python_module", "sidops", "write_fmu", "write_module",
]
