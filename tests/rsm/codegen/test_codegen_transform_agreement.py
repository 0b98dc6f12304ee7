"""One back-transform, four implementations: they must agree for every transform kind.

``y = g⁻¹(eta) − k`` is written in rsm/transform.py (``Transform.inverse``, numpy), in
rsm/codegen/expression.py (one table, ``INVERSE``, rendered as sympy and as each target's
text) and in drillstring/kernel/fluid.py (``back_transform``, numba, by transform code).
For each kind, with k ≠ 0, the sympy expression, the generated Python, C, Modelica and
20-sim code and the simulator kernel are evaluated at the same linear-predictor values and
compared with ``Transform.inverse``.
"""

from __future__ import annotations

import ctypes
import math
import shutil
import subprocess

import numpy as np
import pytest
import sympy

import rsm.codegen as cg
from drillstring.kernel.fluid import back_transform as kernel_back_transform
from drillstring.layout import M_K, M_LAM, M_TRANSFORM, N_MPAR, TRANSFORM_CODES
from rsm.codegen.expression import back_transform
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.transform import KINDS, Transform

TRANSFORMS = (
    Transform("none", k=2.5),
    Transform("sqrt", k=-0.2),
    Transform("ln", k=-0.7),
    Transform("log10", k=1.5),
    Transform("inverse-sqrt", k=6.0),
    Transform("inverse", k=-0.25),
    Transform("power", k=-0.5, lam=0.33),
    Transform("power", k=1.0, lam=-0.5),
    Transform("power", k=0.75, lam=2.0),
    Transform("power", k=-1.0, lam=0.0),  # Box–Cox λ = 0 is the natural log
)
#: Linear-predictor values inside every transform's domain (eta > 0).
ETA = np.linspace(0.2, 2.5, 24)
#: float64 evaluation-order differences only.
RTOL = 1e-13


def test_every_kind_is_covered():
    assert {t.kind for t in TRANSFORMS} == set(KINDS)


def identity_model(t: Transform) -> ResponseModel:
    """A model whose linear predictor is its single factor: eta = x, so y(x) = g⁻¹(x) − k."""
    return ResponseModel(factors=(Factor("x", 0.0, 3.0),), response="y", terms=("Intercept", "x"),
                         coefficients_actual={"Intercept": 0.0, "x": 1.0}, transform=t)


def reference(t: Transform) -> np.ndarray:
    return np.asarray(t.inverse(ETA), dtype=float)


@pytest.mark.parametrize("t", TRANSFORMS, ids=repr)
def test_sympy_expression(t):
    m = identity_model(t)
    x = sympy.Symbol("x", real=True)  # rsm.codegen.expression.symbols: real factor symbols
    for form in ("expanded", "horner"):
        y = cg.expression(m, form)
        got = [float(y.subs(x, v)) for v in ETA.tolist()]
        np.testing.assert_allclose(got, reference(t), rtol=RTOL)


@pytest.mark.parametrize("t", TRANSFORMS, ids=repr)
@pytest.mark.parametrize("target", ["python", "modelica", "sidops"])
def test_generated_text(t, target):
    # The text each target inserts after `eta = <polynomial>`, read as Python (^ is **).
    text = back_transform(t, "eta", target).replace("^", "**")
    got = [eval(text, {"math": math, "exp": math.exp}, {"eta": v}) for v in ETA.tolist()]
    np.testing.assert_allclose(got, reference(t), rtol=RTOL)


@pytest.fixture(scope="module")
def c_library(tmp_path_factory):
    """The generated C header of every identity model, compiled into one library."""
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "a C compiler (cc) is required for the C agreement test"
    folder = tmp_path_factory.mktemp("c_transforms")
    includes = []
    for i, t in enumerate(TRANSFORMS):
        (folder / f"t{i}.h").write_text(cg.c_source(identity_model(t), name=f"t{i}"))
        includes += [f"#define T{i}_IMPLEMENTATION", f'#include "t{i}.h"']
    (folder / "all.c").write_text("\n".join(includes) + "\n")
    lib = folder / "libtransforms.so"
    subprocess.run([cc, "-std=c99", "-O0", "-Wall", "-Werror", "-shared", "-fPIC", "-o",
                    str(lib), str(folder / "all.c"), "-lm"], check=True)
    return ctypes.CDLL(str(lib))


@pytest.mark.parametrize("i", range(len(TRANSFORMS)), ids=[repr(t) for t in TRANSFORMS])
def test_generated_c(c_library, i):
    func = getattr(c_library, f"t{i}")
    func.restype, func.argtypes = ctypes.c_double, [ctypes.c_double]
    got = [func(v) for v in ETA.tolist()]
    np.testing.assert_allclose(got, reference(TRANSFORMS[i]), rtol=RTOL)


@pytest.mark.parametrize("t", TRANSFORMS, ids=repr)
def test_simulator_kernel(t):
    mpar = np.zeros(N_MPAR)
    mpar[M_TRANSFORM] = TRANSFORM_CODES[t.kind]
    mpar[M_K] = t.k
    mpar[M_LAM] = 0.0 if t.lam is None else t.lam
    got = [kernel_back_transform(v, mpar) for v in ETA.tolist()]
    np.testing.assert_allclose(got, reference(t), rtol=RTOL)
