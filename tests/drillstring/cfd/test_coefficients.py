"""Dimensionless coefficient models: groups, the exact Newtonian table, the unit prediction."""

import math

import numpy as np
import pytest

from drillstring import SimulationError
from drillstring.cfd.coefficients import CoefficientModel, predict_unit
from drillstring.cfd.eccentric import eccentric_coefficients
from drillstring.cfd.geometry_campaign import unit_model
from drillstring.cfd.groups import section_groups, shear_rate
from drillstring.cfd.newtonian_table import TABLE_RTOL, NewtonianTable, exact, table_error
from drillstring.cfd.theory import (
    annulus_coefficients,
    concentric_added_mass_coefficient,
    eccentric_added_mass_coefficient,
)
from drillstring.cfd.unit import PipeUnitModel
from rsm import Factor, ResponseModel, Transform
from rsm.datasets import path as dataset_path


@pytest.fixture(scope="module")
def table():
    return NewtonianTable.read(dataset_path("coefficient_models/newtonian_table"))


def test_a_newtonian_fluid_has_its_own_viscosity_and_no_plastic_share():
    g = section_groups(a=0.0635, b=0.1, e=0.01, amplitude=5e-4, frequency=4.0, rho=1000.0,
                       tau=0.0, kappa=0.1, n=1.0, v=1.0)
    assert g.viscosity == 0.1 and g.plastic == 0.0
    assert g.stokes == pytest.approx(1000 * 2 * math.pi * 4.0 * 0.0635 ** 2 / 0.1, rel=1e-14)
    assert g.eccentricity == pytest.approx(0.01 / 0.0365, rel=1e-14)
    assert g.log_gap == pytest.approx(math.log(0.0365 / 0.0635), rel=1e-14)


def test_the_shear_rate_is_the_squeeze_and_the_axial_slot_rate_combined():
    a, b, amp, f, v = 0.0635, 0.1, 5e-4, 3.0, 0.5
    squeeze = 6 * 2 * math.pi * f * amp * a / (b - a) ** 2   # 6ū/h, ū = ωA a/(b − a)
    axial = 6 * v / (b - a)                                  # Newtonian slot, 6v/h
    assert shear_rate(a, b, amp, f) == pytest.approx(squeeze, rel=1e-14)
    assert shear_rate(a, b, amp, f, v) == pytest.approx(math.hypot(squeeze, axial), rel=1e-14)


def test_below_the_cap_a_yield_stress_fluid_is_the_cfd_s_newtonian_nu0():
    # rheology.py: bi-viscosity HB, ν = min(ν0, ν(γ̇)) with ν0 = ν(γ̇_c = 1 1/s): at a shear
    # rate below the cap the CFD's fluid is Newtonian with μ0 = τ0 + κ
    g = section_groups(a=0.05, b=0.1, e=0.0, amplitude=1e-5, frequency=3.0, rho=1200.0,
                       tau=5.0, kappa=1.0, n=0.7)
    assert g.shear_rate < 1.0
    assert g.viscosity == pytest.approx(5.0 + 1.0, rel=1e-14)
    assert g.plastic == pytest.approx(5.0 / 6.0, rel=1e-14)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"tau": 0.0, "kappa": 0.0}, "inviscid"),
    ({"e": 0.06}, "0 ≤ e < b − a"),
    ({"amplitude": 0.0}, "amplitude=0.0"),
])
def test_bad_section_inputs_name_the_parameter(kwargs, message):
    base = dict(a=0.05, b=0.1, e=0.0, amplitude=1e-4, frequency=3.0, rho=1000.0, tau=1.0,
                kappa=0.1, n=0.7)
    with pytest.raises(SimulationError, match=message):
        section_groups(**{**base, **kwargs})


def test_the_concentric_exact_value_is_chen_1976():
    a, f = 0.05, 4.0
    b = a * (1 + math.exp(-0.4))
    nu = 2 * math.pi * f * a * a / 10 ** 2.5
    c = annulus_coefficients(a, b, f, nu)
    assert exact(-0.4, 0.0, 2.5) == pytest.approx((c.c_m, c.c_v), rel=1e-12)
    # and the eccentric solution reduces to it at a vanishing offset (two-centre multipoles)
    e = eccentric_coefficients(a, b, 1e-9, f, nu)
    assert (e.c_m, e.c_v) == pytest.approx((c.c_m, c.c_v), rel=1e-7)


def test_the_table_interpolates_the_exact_theory_within_its_tolerance(table):
    err = table_error(table, n=10, seed=11)
    assert err["err_m"].abs().max() < TABLE_RTOL
    assert err["err_v"].abs().max() < TABLE_RTOL


def test_the_table_reaches_the_potential_flow_limit(table):
    # Chen et al. 1976: ν → 0 gives C_m = (b² + a²)/(b² − a²), approached as the Stokes
    # layer thins, O(β^-1/2): the excess falls by √10 per decade of β; eccentric: the
    # conformal map (Chen 1987)
    for log_gap in (-1.2, -0.5, 0.3):
        b = 1.0 + math.exp(log_gap)
        pot = concentric_added_mass_coefficient(1.0, b)
        excess = [float(table(log_gap, 0.0, s)[0]) / pot - 1 for s in (5.0, 6.0)]
        assert 0 < excess[1] < 1e-2
        assert excess[0] / excess[1] == pytest.approx(math.sqrt(10), rel=0.1)
        c_m, _ = table(log_gap, 0.8, 6.0)
        pot = eccentric_added_mass_coefficient(1.0, b, 0.8 * (b - 1.0))
        assert float(c_m) == pytest.approx(pot, rel=2e-2)


def test_the_table_refuses_groups_outside_it(table):
    with pytest.raises(SimulationError, match="log_stokes = 7 is outside"):
        table(-0.5, 0.0, 7.0)


def _identity_model(table) -> CoefficientModel:
    factors = (Factor("log_gap", -1.5, 0.5, "1"), Factor("eccentricity", 0, 0.97, "1"),
               Factor("log_stokes", 0.5, 6.0, "1"), Factor("plastic", 0.0, 1.0, "1"))
    ratio = {c: ResponseModel(factors=factors, response=f"ratio_{c}", response_unit="1",
                              terms=("Intercept",), coefficients_actual={"Intercept": 0.0},
                              transform=Transform("ln"))
             for c in ("c_m", "c_v")}
    return CoefficientModel(table, ratio)


@pytest.mark.parametrize("nu", [1e-4, 1e-5])
def test_a_newtonian_unit_predicted_from_the_table_is_the_strip_theory(table, nu):
    # with ratio 1 the model is Chen et al. (1976) per part: the unit's free-decay root and
    # harmonic reading must be those of the strip model with the exact annulus force
    unit = PipeUnitModel()
    rho = 1000.0
    p = predict_unit(_identity_model(table), unit, unit.concentric_gap_m * 1e3, tau=0.0,
                     kappa=nu * rho, rho=rho, v=0.0, n=1.0)
    fluid = unit.theory_fluid(rho, nu)
    root, harmonic = unit.decay_root(fluid, rho), unit.harmonic(fluid, rho)
    assert p.f_n == pytest.approx(root.f_n, rel=1e-4)
    assert p.zeta == pytest.approx(root.zeta, rel=5e-3)
    assert p.f_n_harmonic == pytest.approx(harmonic.f_n, rel=1e-4)
    assert p.zeta_harmonic == pytest.approx(harmonic.zeta, rel=5e-3)


def test_a_collar_unit_is_uniform():
    u = unit_model("DC-6.5x2.25-NC46", "8.5")
    assert u.joint.outer_radius_m == u.body.outer_radius_m == pytest.approx(0.08255)
    assert np.isclose(u.mass_kg, 1378.6, atol=0.1)


def test_the_factor_uncertainty_is_root_two_times_the_held_out_rms_error():
    import pandas as pd

    from drillstring.cfd.modifying_factor import model_uncertainty

    comp = pd.DataFrame({"state": ["done", "suspect", "failed", "pending", "done"],
                         "err_zeta": [0.03, -0.04, 0.9, np.nan, np.nan]})
    # rms of 3 % and -4 % is sqrt(12.5) % ; the failed and unjudged runs do not count
    assert model_uncertainty(comp) == pytest.approx(np.sqrt(2 * 12.5e-4))
    assert np.isnan(model_uncertainty(comp.iloc[2:4]))
