"""Fluid adapters: published Eq. 6/7 in the kernel, unit conversion, inputs over time.

Sources: ../shared/reference/published-models.md (coefficients, facts) and
drillstring-reference-model.md ("spec") §8, §12, §13.2-8.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from drillstring import SimulationError, presets
from drillstring.build import build_model
from drillstring.config import FluidInputs, apply_overrides
from drillstring.fluid import model_arrays, noise_knots, resolve_model, series_inputs, unit_scale
from drillstring.kernel.fluid import fluid_input
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.transform import Transform

FACTORS = (Factor("dmin", 0, 36.46, "mm"), Factor("tau", 0, 10, "Pa"),
           Factor("kappa", 0, 2, "Pa*s^n"), Factor("rho", 0, 1500, "kg/m^3"),
           Factor("v", 0, 1.5, "m/s"))
# published-models.md, Eq. 6 (ζ in percent) and Eq. 7 (1/sqrt(F + 6) = P)
EQ6 = {"Intercept": 12.54627, "dmin": -0.693954, "tau": -0.084354, "kappa": 4.24983,
       "rho": -0.001892, "v": -2.20353, "dmin*tau": 0.042799, "dmin*kappa": 0.184160,
       "dmin*rho": 0.000276, "dmin*v": 0.157667, "tau*kappa": -0.115017, "tau*v": -0.357980,
       "kappa*rho": 0.000089, "kappa*v": -3.34267, "rho*v": 0.001447, "dmin^2": 0.006495,
       "tau^2": 0.109795, "dmin*tau*kappa": -0.007902, "dmin*tau*v": 0.014765,
       "dmin*kappa*rho": -0.000118, "dmin*kappa*v": -0.083163, "dmin*rho*v": -0.000127,
       "kappa*rho*v": 0.002956, "dmin*tau^2": -0.005616}
EQ7 = {"Intercept": 0.458515, "dmin": -0.008247, "tau": -0.038522, "kappa": -0.082539,
       "rho": 1.10167e-06, "v": -0.091565, "dmin*tau": 0.002308, "dmin*kappa": -0.000031,
       "dmin*rho": -2.11882e-07, "dmin*v": 0.009765, "tau*kappa": 0.006870,
       "tau*rho": 1.01080e-06, "tau*v": -0.000888, "kappa*rho": 1.46571e-06,
       "kappa*v": -0.035233, "rho*v": -0.000028, "dmin^2": 0.000201, "tau^2": 0.000949,
       "v^2": 0.020037, "dmin*tau*rho": 1.13421e-07, "dmin*tau*v": 0.000058,
       "dmin*kappa*v": -0.000650, "tau*kappa*rho": -1.62841e-06, "tau*kappa*v": 0.001970,
       "kappa*rho*v": 0.000012, "dmin^2*tau": -0.000059, "dmin^2*v": -0.000219}
ZETA = ResponseModel(factors=FACTORS, response="zeta", response_unit="%",
                     terms=tuple(EQ6), coefficients_actual=EQ6)
DRAG = ResponseModel(factors=FACTORS, response="F_axial", response_unit="N",
                     terms=tuple(EQ7), coefficients_actual=EQ7,
                     transform=Transform("inverse-sqrt", k=6.0))
CC = 2 * np.sqrt(196.8 / 2.37e-7)


def fluid_knots(model):
    """The fluid-input knot arrays of a kernel Model, in fluid_input's argument order."""
    return model.fluid_t, model.fluid_v, model.fluid_n, model.fluid_abs


def kernel_eval(cfg, d, tau, kappa, rho, v):
    km = build_model(cfg, 1.0)
    return km.damping(d, tau, kappa, rho, v), km.drag(d, tau, kappa, rho, v)


def test_bundled_models_are_the_published_ones():
    # the dataset files (written by the codegen stage) carry exactly Eq. 6 and Eq. 7
    for name, ours in (("eq6", ZETA), ("eq7", DRAG)):
        model = resolve_model(name)
        assert dict(model.coefficients_actual) == pytest.approx(dict(ours.coefficients_actual))
        assert model.transform == ours.transform
        assert [f.unit for f in model.factors] == [f.unit for f in ours.factors]


def test_kernel_polynomials_match_the_model_objects():
    cfg = presets.corrected(damping=ZETA, drag=DRAG, drag_guard=False)
    rng = np.random.default_rng(2)
    for _ in range(50):
        d_m, tau, kappa, rho, v = (rng.uniform(0, 0.0365), rng.uniform(0, 10),
                                   rng.uniform(0, 2), rng.uniform(0, 1500), rng.uniform(0, 1.5))
        r, fa = kernel_eval(cfg, d_m, tau, kappa, rho, v)
        x = {"dmin": [d_m * 1e3], "tau": [tau], "kappa": [kappa], "rho": [rho], "v": [v]}
        # declared units: metres → mm at the adapter, ζ in percent → R = ζ/100·C_c (Eq. 6)
        assert r == pytest.approx(ZETA.predict(x)[0] / 100 * CC, rel=1e-12)
        assert fa == pytest.approx(DRAG.predict(x)[0], rel=1e-9)


def test_reference_preset_feeds_metres():
    # spec §13.2-8: at zero fluid properties ζ = 12.521 % → R = 7,216 N·s/m (d in metres)
    cfg = presets.reference_2022(damping=ZETA, drag=DRAG)
    r, fa = kernel_eval(cfg, 0.03646, 0.0, 0.0, 0.0, 0.0)
    assert 100 * r / CC == pytest.approx(12.521, abs=5e-4)
    assert r == pytest.approx(7216, abs=1)
    # spec §8.4: F_a ≈ −1.24 N at zero inputs, ≈ 37 N at (5, 1, 750, 0.75), ≈ 12 N at
    # (2, 0.5, 1200, 1.0)
    assert fa == pytest.approx(-1.24, abs=0.01)
    assert kernel_eval(cfg, 0.03646, 5, 1, 750, 0.75)[1] == pytest.approx(37.0, abs=0.5)
    assert kernel_eval(cfg, 0.03646, 2, 0.5, 1200, 1.0)[1] == pytest.approx(12.0, abs=0.5)


def test_declared_units_switch_on_the_eccentricity_dependence():
    # spec §8.5: with d in mm, ζ goes 14.17 → 11.23 % and F_a 37.1 → 20.4 N over 0 → 36.46 mm
    # at (τ, κ, ρ, v) = (5, 1, 750, 0.75); in metres the change is ~0.01 points
    ref = presets.reference_2022(damping=ZETA, drag=DRAG)
    cor = presets.corrected(damping=ZETA, drag=DRAG)
    z = [100 * kernel_eval(cor, d, 5, 1, 750, 0.75)[0] / CC for d in (0.0, 0.03646)]
    f = [kernel_eval(cor, d, 5, 1, 750, 0.75)[1] for d in (0.0, 0.03646)]
    assert z == pytest.approx([14.17, 11.23], abs=0.01)
    assert f == pytest.approx([37.1, 20.4], abs=0.1)
    zr = [100 * kernel_eval(ref, d, 5, 1, 750, 0.75)[0] / CC for d in (0.0, 0.03646)]
    assert abs(zr[0] - zr[1]) < 0.05


def test_drag_guard_caps_the_pole():
    # published-models.md: P < 0 on ~0.9 % of the box; the corrected preset caps |F_a| at m·g
    cor = presets.corrected(damping=ZETA, drag=DRAG)
    ref = presets.reference_2022(damping=ZETA, drag=DRAG)
    rng = np.random.default_rng(4)
    x = np.column_stack([rng.uniform(0, 36.46, 4000), rng.uniform(0, 10, 4000),
                         rng.uniform(0, 2, 4000), rng.uniform(0, 1500, 4000),
                         rng.uniform(0, 1.5, 4000)])
    p = DRAG.linear_predictor(x)
    k = int(np.argmin(np.abs(p)))
    point = (x[k, 0] / 1e3, *x[k, 1:])
    assert kernel_eval(cor, *point)[1] <= 196.8 * 9.8066
    # the reference (metres fed, so pass the mm number) has no guard: the pole shows
    assert kernel_eval(ref, x[k, 0], *x[k, 1:])[1] > 196.8 * 9.8066
    neg = int(np.argmin(p))
    assert p[neg] < 0
    assert kernel_eval(cor, x[neg, 0] / 1e3, *x[neg, 1:])[1] == pytest.approx(196.8 * 9.8066)


def test_noise_inputs_follow_the_20sim_rules():
    # spec §8.1: knots every 1/f from t = 0, uniform on [−A, A], abs() after interpolation,
    # equal seeds give equal normalised draws (K and v share seed 1 in DM)
    tk, xk = noise_knots(2.0, 1.5, 1, 10.0)
    tv, xv = noise_knots(1.5, 2.0, 1, 10.0)
    n = min(len(xk), len(xv))
    np.testing.assert_allclose(xk[:n] / 2.0, xv[:n] / 1.5)
    assert np.all(np.abs(xk) <= 2.0) and np.any(xk < 0)
    cfg = presets.reference_2022(damping=1e4, drag=None, buoyancy=False)
    assert cfg.fluid.kind == "noise"
    times, values, counts, absolute = fluid_knots(build_model(presets.reference_2022(),
                                                              10.0).model)
    for t in np.linspace(0, 9.9, 37):
        want = abs(np.interp(t, times[1, :counts[1]], values[1, :counts[1]]))
        assert fluid_input(t, times, values, counts, absolute, 1) == pytest.approx(want)


def test_constant_and_series_inputs():
    frame = pd.DataFrame({"t": [0.0, 2.0], "tau": [5.0, 7.0], "kappa": [1.0, 1.0],
                          "rho": [1000.0, 1200.0], "v": [0.75, 0.75]})
    cfg = apply_overrides(presets.reference_2022(), {"fluid": series_inputs(frame)})
    knots = fluid_knots(build_model(cfg, 3.0).model)
    assert fluid_input(1.0, *knots, 2) == pytest.approx(1100.0)
    assert fluid_input(3.0, *knots, 0) == pytest.approx(7.0)
    const = fluid_knots(build_model(apply_overrides(cfg, {"rho": 900}), 3.0).model)
    assert fluid_input(2.5, *const, 2) == 900.0
    with pytest.raises(SimulationError, match="increasing t"):
        build_model(apply_overrides(cfg, {"fluid": FluidInputs(kind="series",
                                                               series=((1, 0, 0, 0, 0),
                                                                       (0, 0, 0, 0, 0)))}),
                    1.0)


def test_units_and_names_are_checked():
    bad_unit = ResponseModel(factors=(Factor("dmin", 0, 1, "furlong"),), response="zeta",
                             response_unit="%", terms=("Intercept", "dmin"),
                             coefficients_actual={"Intercept": 1.0, "dmin": 1.0})
    with pytest.raises(SimulationError, match="furlong"):
        model_arrays(bad_unit, "declared", "damping")
    bad_name = ResponseModel(factors=(Factor("temperature", 0, 1, "K"),), response="zeta",
                             response_unit="%", terms=("Intercept",),
                             coefficients_actual={"Intercept": 1.0})
    with pytest.raises(SimulationError, match="temperature"):
        model_arrays(bad_name, "declared", "damping")
    with pytest.raises(SimulationError, match="unit"):
        model_arrays(ZETA, "declared", "drag")
    with pytest.raises(SimulationError, match="not available|cannot load"):
        resolve_model("/nonexistent/model.json")


def test_generated_module_and_compiled_closure_are_accepted(tmp_path):
    # the codegen stage's outputs plug in; the kernel evaluates the same model data
    from rsm import codegen
    from rsm.codegen.compile import compiled_module

    closure = codegen.compile(ZETA, folder=tmp_path)
    module = compiled_module(DRAG, folder=tmp_path)
    cfg = presets.corrected(damping=closure, drag=module, drag_guard=False)
    for d_m, tau, kappa, rho, v in ((0.01, 5.0, 1.0, 1000.0, 0.75), (0.03, 2.0, 0.5, 1200, 1.0)):
        r, fa = kernel_eval(cfg, d_m, tau, kappa, rho, v)
        assert r == pytest.approx(closure(d_m * 1e3, tau, kappa, rho, v) / 100 * CC, rel=1e-12)
        assert fa == pytest.approx(module.predict_scalar(d_m * 1e3, tau, kappa, rho, v),
                                   rel=1e-9)
    with pytest.raises(SimulationError, match="closure"):
        resolve_model(lambda x: x)


@pytest.mark.parametrize("factor_unit, response_unit, match", [
    ("", "%", "factor 'dmin' declares no unit"),
    ("mm", "", "has unit ''; declare one of"),
])
def test_undeclared_units_are_refused_not_guessed(factor_unit, response_unit, match):
    # ARCHITECTURE.md: conversion happens at the fluid adapter, never by silent
    # assumption — a unitless ζ of 12 read as a fraction would be 1200 % of critical.
    m = ResponseModel(factors=(Factor("dmin", 0, 36.5, factor_unit),), response="zeta",
                      response_unit=response_unit, terms=("Intercept", "dmin"),
                      coefficients_actual={"Intercept": 12.0, "dmin": -0.1})
    with pytest.raises(SimulationError, match=match):
        model_arrays(m, units="declared", role="damping")


def test_model_modules_load_explicitly_and_import_errors_are_reported(tmp_path):
    from drillstring.fluid import load_module
    from rsm.codegen import write_module

    good = write_module(ZETA, tmp_path / "zeta_gen.py")
    # a generated module carries its model (MODEL): the same Eq. 6 terms and coefficients
    assert resolve_model(load_module(good)).coefficients_actual == ZETA.coefficients_actual
    # a path is a configuration value: it never imports (runs) the file
    with pytest.raises(SimulationError, match="never runs code"):
        resolve_model(good)
    bad = tmp_path / "badmod.py"
    bad.write_text("raise ImportError('no numba here')\n")
    with pytest.raises(SimulationError, match=r"badmod\.py: importing the model module raised "
                                              r"ImportError: no numba here"):
        load_module(bad)
    with pytest.raises(SimulationError, match="not found"):
        load_module(tmp_path / "missing.py")


@pytest.mark.parametrize(("spec", "hint"), [("zeta:", "zeta:17.35"), ("fixed:", "fixed:10000"),
                                             ("zeta", "zeta:17.35"), ("fixed: ", "fixed:10000")])
def test_damping_spec_without_a_value_says_so(spec, hint):
    with pytest.raises(SimulationError, match=f"{spec!r} has no value; write e.g. {hint}"):
        presets.reference_2022(damping=spec)
    with pytest.raises(SimulationError, match="'zeta:x': 'x' is not a number"):
        presets.reference_2022(damping="zeta:x")


def test_fluid_adapter_converts_through_the_registry():
    # the registry (rsm.units) reads a factor's unit: milli- vs mega- by case (SI Brochure Table 7)
    assert unit_scale("kappa", "mPa*s^n", "kappa") == pytest.approx(1e3, rel=1e-15)
    assert unit_scale("kappa", "MPa*s^n", "kappa") == pytest.approx(1e-6, rel=1e-15)
    with pytest.raises(SimulationError, match="cannot convert to kg/m\\^3"):
        unit_scale("rho", "mm", "rho")
    with pytest.raises(SimulationError, match="ambiguous"):
        unit_scale("tau", "MPA", "tau")


def test_a_model_in_either_spelling_of_pa_s_n_feeds_kappa_unscaled():
    from drillstring.fluid import unit_scale

    assert unit_scale("kappa", "Pa.s^n", "kappa") == unit_scale("kappa", "Pa*s^n", "kappa") == 1.0
