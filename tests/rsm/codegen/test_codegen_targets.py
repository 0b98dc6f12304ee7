"""Modelica, 20-sim and LaTeX text: the same numbers as the model, written by the term list.

The Modelica and 20-sim expressions are read back with sympy (``^`` → ``**``)
and evaluated against ``ResponseModel.predict``; the C target is compiled and
checked in test_codegen_agreement.py.
"""

from __future__ import annotations

import re

import numpy as np
import sympy
from codegen_models import TRANSFORMS, box_points, published, random_model

import rsm.codegen as cg


def _read_back(text: str, assign: str, model):
    """Evaluate the ``eta`` and response assignments of generated text with sympy."""
    found = dict(re.findall(rf"^\s*(\w+)\s*{assign}\s*(.+);$", text, re.M))
    eta_src = found.pop("eta")
    (y_src,) = found.values()
    syms = {n: sympy.Symbol(n) for n in model.factor_names}
    eta = sympy.parse_expr(eta_src.replace("^", "**"), local_dict=syms)
    y = sympy.parse_expr(y_src.replace("^", "**"), local_dict={"eta": eta})
    f = sympy.lambdify([syms[n] for n in model.factor_names], y, "numpy")
    x = box_points(model, 2000, seed=3)
    return np.broadcast_to(f(*x.T), (len(x),)), model.predict(x)


def _models():
    return [published("zeta_eq6"), published("drag_eq7"),
            *(random_model(200 + i, t) for i, t in enumerate(TRANSFORMS))]


def test_modelica_function_evaluates_to_the_model():
    for m in _models():
        text = cg.modelica(m)
        assert text.startswith(f"function {m.response} ") and text.rstrip().endswith(
            f"end {m.response};")
        assert text.count("input Real") == len(m.factors)
        got, ref = _read_back(text, ":=", m)
        np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_sidops_equations_evaluate_to_the_model():
    for m in _models():
        text = cg.sidops(m)
        assert "\nvariables\n    real eta;\nequations\n" in text
        got, ref = _read_back(text, "=", m)
        np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_latex_of_the_published_models():
    # Eq. 6 and Eq. 7 as confirmed in published-models.md: signs term by term.
    zeta = cg.latex(published("zeta_eq6"))
    assert zeta.startswith("\\begin{align*}\n\\zeta ={}& 12.54627 - 0.693954\\,\\mathit{dmin}"
                           " - 0.084354\\,\\tau + 4.24983\\,\\kappa")
    assert "- 0.005616\\,\\mathit{dmin}\\,\\tau^{2}\n\\end{align*}" in zeta
    body = zeta.split("\\end{align*}")[0]
    assert len(re.findall(r"(?:^&| )[+-] ", body, re.M)) == 23  # 24 terms
    drag = cg.latex(published("drag_eq7"))
    assert drag.startswith("\\begin{align*}\n\\frac{1}{\\sqrt{F_{\\mathrm{axial}} + 6}} ={}& "
                           "0.458515 - 0.008247\\,\\mathit{dmin}")
    assert "+ 1.10167 \\times 10^{-6}\\,\\rho" in drag
    assert "\\mathit{dmin}\\ [\\text{mm}]" in drag
