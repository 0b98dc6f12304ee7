"""Coefficient models of the lateral fluid force: every model source plugs in (issue 21).

A C_m or C_v model of dimensionless groups (b/a, gap ratio, Stokes number β) reaches the
kernel like a ζ model: as arrays (a ResponseModel, its JSON, a compiled closure of
``rsm.codegen``), as a user's compiled law (:class:`drillstring.fluid_law.FluidLaw`), and
through the FMU target the same numbers come out. References: m_a' = ρπa²·C_m and
c' = ρπa²·ω·C_v (Chen et al. 1976; ``drillstring.cfd.theory``); β = ω·a²·ρ/μ_app with
μ_app = τ_y/ω + κ·ω^(n−1) (``drillstring.kernel.fluid.apparent_viscosity``).
"""

from __future__ import annotations

import math
import warnings

import fmpy
import numba
import numpy as np
import pytest

import rsm.codegen as cg
from drillstring import SimulationError, presets, simulate
from drillstring import layout as L
from drillstring.build import build_model
from drillstring.config import FluidInputs, FluidModels, apply_overrides
from drillstring.errors import ModelRangeWarning
from drillstring.fluid_law import FluidLaw
from rsm.factors import Factor
from rsm.model import ResponseModel

A, B, R_IN, LENGTH = 0.06354, 0.1, 0.0351, 9.32
FLUID = FluidInputs(kind="constant", tau=2.0, kappa=0.05, rho=1200.0, v=0.5)
#: C_m(b/a, β) and C_v(b/a, β): smooth in both groups over a box that holds the run
C_M = ResponseModel(
    factors=(Factor("radius_ratio", 1.2, 2.0, "1"), Factor("beta", 1.0, 1.0e5, "1")),
    response="C_m", response_unit="1", terms=("Intercept", "radius_ratio", "beta"),
    coefficients_actual={"Intercept": 4.6, "radius_ratio": -1.4, "beta": 1.0e-6})
C_V = ResponseModel(
    factors=(Factor("b_a", 1.2, 2.0, "1"), Factor("stokes", 1.0, 1.0e5, "1")),
    response="C_v", response_unit="1", terms=("Intercept", "b_a", "stokes"),
    coefficients_actual={"Intercept": 0.9, "b_a": -0.3, "stokes": -2.0e-6})


def _config(**models):
    cfg = presets.corrected(damping=10000.0, drag=None, fluid=FLUID, t_end=0.5)
    return apply_overrides(cfg, {f"models.{k}": v for k, v in models.items()})


def _stokes(cfg) -> tuple[float, float]:
    """(β, ω) the kernel feeds a coefficient model of element 1, computed here from the
    unit's wet frequency with the potential-flow added mass (build.element_sections)."""
    ep = build_model(cfg, 0.5).model.elem[0]
    moving = ep[L.EP_M] / LENGTH + FLUID.rho * (ep[L.EP_BORE] + ep[L.EP_POTENTIAL])
    omega = math.sqrt(ep[L.EP_KUNIT] / moving)
    mu = FLUID.tau / omega + FLUID.kappa * omega ** (FLUID.flow_index - 1.0)
    return omega * A * A * FLUID.rho / mu, omega


def test_a_coefficient_run_applies_rho_pi_a2_times_the_model():
    cfg = _config(added_mass=C_M, damping="coefficient", damping_model=C_V)
    # corrected preset: one clearance (the upset), so a is the tool joint's radius
    assert build_model(cfg, 0.5).model.elem[0, L.EP_RADIUS] == A
    res = simulate(cfg)
    beta, omega = _stokes(cfg)
    c_m = 4.6 - 1.4 * B / A + 1.0e-6 * beta
    c_v = 0.9 - 0.3 * B / A - 2.0e-6 * beta
    ref = FLUID.rho * math.pi * A * A
    # M_a = (m_a' + ρ·A_bore)·L, R = c'·L with c' = ρπa²ωC_v
    added = (ref * c_m + FLUID.rho * math.pi * R_IN ** 2) * LENGTH
    np.testing.assert_allclose(res["added_mass_e7"], added, rtol=1e-12)
    np.testing.assert_allclose(res["damping_e7"], ref * omega * c_v * LENGTH, rtol=1e-12)


def test_a_law_a_closure_and_the_model_give_one_run(tmp_path):
    model = _config(added_mass=C_M, damping="coefficient", damping_model=C_V)
    by_model = simulate(model)

    @numba.njit
    def c_m(ratio, beta):
        return 4.6 - 1.4 * ratio + 1.0e-6 * beta

    @numba.njit
    def c_v(ratio, beta):
        return 0.9 - 0.3 * ratio - 2.0e-6 * beta

    laws = _config(added_mass=FluidLaw(c_m, "1", inputs=("radius_ratio", "stokes")),
                   damping="coefficient",
                   damping_model=FluidLaw(c_v, "1", inputs=("radius_ratio", "stokes")))
    by_law = simulate(laws)
    np.testing.assert_allclose(by_law.states, by_model.states, rtol=1e-10, atol=1e-14)
    # rsm.codegen's compiled closures carry their model: the arrays path, bit-identical
    C_M.save(tmp_path / "cm.json")
    closures = _config(added_mass=cg.compile(tmp_path / "cm.json"), damping="coefficient",
                       damping_model=cg.compile(C_V))
    assert np.array_equal(simulate(closures).states, by_model.states)


def test_the_fmu_of_a_coefficient_model_gives_the_kernels_coefficient(tmp_path):
    path = cg.write_fmu(C_M, tmp_path / "c_m.fmu")
    cfg = _config(added_mass=C_M)
    beta, _ = _stokes(cfg)
    signal = np.array([(0.0, B / A, beta), (1.0, B / A, beta)],
                      dtype=[("time", float), ("radius_ratio", float), ("beta", float)])
    out = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=1.0,
                            output_interval=0.5, input=signal, output=["C_m"])
    res = simulate(cfg, t_end=0.05)
    added = float(res["added_mass_e3"][0])
    kernel = (added / LENGTH - FLUID.rho * math.pi * R_IN ** 2) / (FLUID.rho * math.pi * A * A)
    assert out["C_m"][-1] == pytest.approx(kernel, rel=1e-12)


def test_leaving_the_data_warns_with_element_time_and_factor():
    narrow = ResponseModel(factors=(Factor("stokes", 1.0, 10.0, "1"),), response="C_m",
                           response_unit="1", terms=("Intercept",),
                           coefficients_actual={"Intercept": 2.0})
    beta, _ = _stokes(_config())
    with pytest.warns(ModelRangeWarning, match=rf"models\.added_mass \(C_m\) is fed stokes = "
                                               rf"{beta:.6g} 1, outside its data's range "
                                               r"\[1, 10\] 1, first at element 1, t = 0 s"):
        simulate(_config(added_mass=narrow), t_end=0.05)


def test_an_overdamped_section_is_simulated_without_a_warning():
    # ζ = 250 %: overdamped, physics next to the wall (the CFD finds it); no range to leave
    assert FluidModels(damping="zeta", damping_value=250.0).damping_value == 250.0
    cfg = _config(damping="zeta", damping_value=250.0, zeta_convention="unit",
                  added_mass="potential")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModelRangeWarning)
        res = simulate(cfg, t_end=0.2)
    ep = build_model(cfg, 0.2).model.elem[0]
    wet = ep[L.EP_M] + FLUID.rho * (ep[L.EP_BORE] + ep[L.EP_POTENTIAL]) * LENGTH
    np.testing.assert_allclose(res["damping_e5"],
                               2.5 * 2 * math.sqrt(ep[L.EP_KUNIT] * LENGTH * wet), rtol=1e-12)


def test_bad_coefficient_inputs_are_refused_with_the_fix():
    with pytest.raises(SimulationError, match=r"added mass model response 'C_m' has unit "
                                              r"'N'; declare one of \['1', '-', 'kg/m'\]"):
        build_model(_config(added_mass=ResponseModel(
            factors=C_M.factors, response="C_m", response_unit="N", terms=C_M.terms,
            coefficients_actual=C_M.coefficients_actual)), 0.5)
    with pytest.raises(SimulationError, match="the kernel feeds a model at most 5"):
        FluidLaw(numba.njit(lambda a, b, c, d, e, f: 1.0), "1",
                 inputs=("radius", "wellbore", "stokes", "gap_ratio", "eccentricity",
                         "frequency"))
    with pytest.raises(SimulationError, match="models.damping = 'coefficient' needs "
                                              "models.damping_model"):
        build_model(_config(damping="coefficient"), 0.5)


def test_the_kernel_feeds_the_cfd_coefficient_models_groups():
    # log_gap, log_stokes and plastic as drillstring.cfd.groups defines them (the squeeze
    # flow's shear rate at the configured amplitude and the axial flow's, the CFD's cap and
    # viscosity floor), at every element's section
    from drillstring.cfd import groups
    from drillstring.kernel.fluid_force import update_sections

    assert (L.CAP_SHEAR_RATE_S, L.MU_FLOOR_PA_S) == (groups.CAP_SHEAR_RATE_S,
                                                      groups.MU_FLOOR_PA_S)
    for fluid in (FLUID, FluidInputs(kind="constant", tau=0.0, kappa=1e-4, rho=1000.0, v=0.0,
                                     flow_index=1.0)):
        cfg = apply_overrides(_config(), {"models.coefficient_frequency": 3.3,
                                          "models.coefficient_amplitude": 2.5e-4})
        cfg = apply_overrides(cfg, {"tau": fluid.tau, "kappa": fluid.kappa, "rho": fluid.rho,
                                    "v": fluid.v, "fluid.flow_index": fluid.flow_index})
        km = build_model(cfg, 0.5)
        data = km.data()
        update_sections(fluid.tau, fluid.kappa, fluid.rho, fluid.v, km.model, data)
        elem = km.model.elem
        for i in (0, 21):
            g = groups.section_groups(a=elem[i, L.EP_RADIUS], b=elem[i, L.EP_WELL], e=0.0,
                                      amplitude=2.5e-4, frequency=3.3, rho=fluid.rho,
                                      tau=fluid.tau, kappa=fluid.kappa, n=fluid.flow_index,
                                      v=fluid.v)
            q = data.quantities[i]
            assert q[L.Q_LOG_GAP] == pytest.approx(g.log_gap, rel=1e-12)
            assert q[L.Q_LOG_STOKES] == pytest.approx(g.log_stokes, rel=1e-12)
            assert q[L.Q_PLASTIC] == pytest.approx(g.plastic, rel=1e-12, abs=1e-15)


def test_a_model_of_the_section_only_is_kept_while_the_fluid_inputs_stay():
    # C_m(b/a, β) reads no gap: evaluated when the fluid inputs change (here the seeded
    # random inputs, every step), not at every right-hand side; the same model with a zero
    # eccentricity term (read at every evaluation) gives the same run bit for bit
    gap = ResponseModel(
        factors=(*C_M.factors, Factor("eccentricity", 0.0, 1.0, "1")), response="C_m",
        response_unit="1", terms=("Intercept", "radius_ratio", "beta", "eccentricity"),
        coefficients_actual={**C_M.coefficients_actual, "eccentricity": 0.0})
    runs = []
    for model in (C_M, gap):
        cfg = presets.corrected(damping=10000.0, drag=None, fluid="noise", t_end=0.3)
        runs.append(simulate(apply_overrides(cfg, {"models.added_mass": model})))
    assert np.array_equal(runs[0].states, runs[1].states)
    assert np.ptp(runs[0]["added_mass_e4"]) > 0  # the inputs did change
