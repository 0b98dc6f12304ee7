"""Every generated artefact evaluates to the model it came from, to 1e-12 relative.

Issue 5 ("Done when"): for random models (every transform), random fitted
models and both published models, the generated module's ``predict`` and
``predict_scalar``, ``rsm.codegen.compile(...)`` and the C function (built with
the system C compiler) agree with ``ResponseModel.predict`` /
``FitResult.predict`` to 1e-12 relative on 10,000 random points in the box.
The reference evaluates the coded-basis model matrix (or the expanded actual
sum for published models); the generated code evaluates a Horner form of the
actual-unit polynomial, so agreement checks the exact coded→actual conversion,
the Horner tree, the back-transform and the number printing together.
"""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import numpy as np
import pandas as pd
import pytest
from codegen_models import TRANSFORMS, box_points, published, random_model
from numba import njit

import rsm
import rsm.codegen as cg
from rsm.codegen.compile import load_module
from rsm.codegen.expression import symbols
from rsm.factors import Factor
from rsm.transform import Transform

N_POINTS = 10_000
RTOL = 1e-12


def _fitted_models():
    """Random fitted models from rsm.fit: quadratic, ln reduced cubic, 1/sqrt(F + 6) 2FI."""
    rng = np.random.default_rng(7)
    factors = (Factor("a", 10, 30, "C"), Factor("b", 0.5, 2.5, "bar"), Factor("c", -1, 1))
    x = np.column_stack([rng.uniform(f.low, f.high, 40) for f in factors])
    frame = pd.DataFrame(x, columns=[f.name for f in factors])
    frame["y"] = 5 + 0.3 * x[:, 0] - 2 * x[:, 1] + x[:, 0] * x[:, 2] / 10 + 0.5 * x[:, 1] ** 2
    frame["y"] += rng.normal(0, 0.2, len(frame))
    frame["z"] = np.exp(0.02 * x[:, 0] + 0.3 * x[:, 1] * x[:, 2] + rng.normal(0, 0.05, 40))
    quad = rsm.fit(frame, "y", factors, model="quadratic")
    cubic = rsm.fit(frame, "z", factors, model="cubic", select="backward",
                    transform=Transform("ln"))
    frame["F"] = 1 / (0.2 + 0.004 * x[:, 0] - 0.02 * x[:, 1] * x[:, 2]
                      + rng.normal(0, 0.002, 40)) ** 2 - 6
    drag_like = rsm.fit(frame, "F", factors, model="2fi", transform=Transform("inverse-sqrt", k=6))
    return [("fitted quadratic", quad), ("fitted ln cubic, backward", cubic),
            ("fitted 1/sqrt(F + 6) 2FI", drag_like)]


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    """(label, model, points, reference, generated module) for every model under test."""
    folder = tmp_path_factory.mktemp("generated")
    items = [(f"random {t.kind}", random_model(100 + i, t), None)
             for i, t in enumerate(TRANSFORMS)]
    items += [("zeta_eq6", published("zeta_eq6"), None), ("drag_eq7", published("drag_eq7"), None)]
    items += [(label, fit.model, fit) for label, fit in _fitted_models()]
    out = []
    for i, (label, model, fit) in enumerate(items):
        x = box_points(model, N_POINTS, seed=i)
        frame = pd.DataFrame(x, columns=list(model.factor_names))
        ref = fit.predict(frame) if fit is not None else model.predict(frame)
        # A FitResult is accepted wherever a model is (its .model is used).
        source = fit if fit is not None else model
        module = load_module(cg.write_module(source, folder / f"gen_{i}.py"))
        out.append((label, model, x, np.asarray(ref), module))
    return out


def _check(label, got, ref):
    rel = np.max(np.abs(got - ref) / np.abs(ref))
    assert rel <= RTOL, f"{label}: max relative difference {rel:.3g}"


def test_module_predict_vectorised(cases):
    for label, _, x, ref, module in cases:
        _check(label, module.predict(*x.T), ref)
        by_name = module.predict(**{f["argument"]: x[:, j] for j, f in enumerate(module.FACTORS)})
        _check(label + " (by name)", by_name, ref)


def test_module_predict_scalar(cases):
    for label, _, x, ref, module in cases:
        got = np.array([module.predict_scalar(*row) for row in x.tolist()])
        _check(label, got, ref)


def test_linear_predictor_scalar_and_c_eta(cases, c_library):
    # The transformed-scale polynomial, exported for pole guards, is the model's.
    for i, (label, model, x, _, module) in enumerate(cases):
        ref = model.linear_predictor(x[:2000])
        got = np.array([module.linear_predictor_scalar(*row) for row in x[:2000].tolist()])
        func = getattr(c_library, f"m{i}_eta")
        func.restype = ctypes.c_double
        func.argtypes = [ctypes.c_double] * len(model.factors)
        got_c = np.array([func(*row) for row in x[:2000].tolist()])
        _check(label + " (eta)", got, ref)
        _check(label + " (C eta)", got_c, ref)


def test_compile_dispatcher(cases, tmp_path, monkeypatch):
    monkeypatch.setenv("DRILLRSM_CACHE_DIR", str(tmp_path))
    for label, model, x, ref, _ in cases:
        f = cg.compile(model)
        got = np.array([f(*row) for row in x.tolist()])
        _check(label, got, ref)


def test_compiled_model_called_from_other_njit_code(cases, tmp_path, monkeypatch):
    # The simulator calls the model inside its own numba kernel: as a global
    # (closure) dispatcher and as a first-class function argument.
    monkeypatch.setenv("DRILLRSM_CACHE_DIR", str(tmp_path))
    label, model, x, ref, _ = next(c for c in cases if c[0] == "zeta_eq6")
    zeta = cg.compile(model)

    @njit
    def loop_closure(x):
        out = np.empty(x.shape[0])
        for i in range(x.shape[0]):
            out[i] = zeta(x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4])
        return out

    @njit
    def loop_argument(f, x):
        out = np.empty(x.shape[0])
        for i in range(x.shape[0]):
            out[i] = f(x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4])
        return out

    _check(label + " (closure)", loop_closure(x), ref)
    _check(label + " (argument)", loop_argument(zeta, x), ref)


@pytest.fixture(scope="module")
def c_library(cases, tmp_path_factory):
    """One shared library with every model's C function, built by the system compiler."""
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "a C compiler (cc) is required for the C agreement test"
    folder = tmp_path_factory.mktemp("c")
    includes = []
    for i, (_, model, *_rest) in enumerate(cases):
        (folder / f"m{i}.h").write_text(cg.c_source(model, name=f"m{i}"))
        includes += [f"#define M{i}_IMPLEMENTATION", f'#include "m{i}.h"']
    (folder / "all.c").write_text("\n".join(includes) + "\n")
    lib = folder / "libmodels.so"
    subprocess.run([cc, "-std=c99", "-O2", "-Wall", "-Werror", "-shared", "-fPIC",
                    "-o", str(lib), str(folder / "all.c"), "-lm"], check=True)
    return ctypes.CDLL(str(lib))


def test_c_function(cases, c_library):
    for i, (label, model, x, ref, _) in enumerate(cases):
        func = getattr(c_library, f"m{i}")
        func.restype = ctypes.c_double
        func.argtypes = [ctypes.c_double] * len(model.factors)
        got = np.array([func(*row) for row in x.tolist()])
        _check(label + " (C)", got, ref)


def test_sympy_expression_matches_reference(cases):
    # The sympy expression (both forms) is the same function: lambdify it with numpy.
    import sympy

    for label, model, x, ref, _ in cases[:9]:
        for form in ("expanded", "horner"):
            f = sympy.lambdify(symbols(model), cg.expression(model, form), "numpy")
            got = np.broadcast_to(f(*x.T), ref.shape)
            rel = np.max(np.abs(got - ref) / np.abs(ref))
            # The expanded actual-unit sum is less well conditioned than Horner.
            assert rel <= 1e-9, f"{label} ({form}): {rel:.3g}"
