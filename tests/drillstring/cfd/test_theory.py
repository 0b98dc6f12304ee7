"""Exact linear theory of a cylinder oscillating in a fluid annulus (drillstring.cfd.theory).

Every value is checked against a limit derived independently of the Bessel solution
(Stokes 1851, potential flow, steady Stokes flow, Stokes-layer dissipation), against an
independent numerical method (multipole collocation for the eccentric added mass) or
against the theory numbers of the OpenFOAM probe note (shared reference
openfoam-annulus-probe.md, which used the same Chen et al. 1976 solution).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drillstring import SimulationError
from drillstring.cfd.section import Section
from drillstring.cfd.theory import (
    annulus_coefficients,
    annulus_force_coefficient,
    concentric_added_mass_coefficient,
    eccentric_added_mass_coefficient,
    predict_section,
    predict_spring_mass,
    stokes_coefficients,
    stokes_force_coefficient,
)

A, B = 0.0635, 0.1            # m, the probe's pipe and wellbore radii
PROBE_MASS = 30.0             # kg/m
PROBE_K = PROBE_MASS * (2 * math.pi * 4.5) ** 2   # N/m², 4.5 Hz in vacuum


def _nu_for(beta: float, frequency: float = 1.0, radius: float = A) -> float:
    """Kinematic viscosity giving Stokes number β = ω a²/ν."""
    return 2 * math.pi * frequency * radius ** 2 / beta


def test_inviscid_limit_is_the_potential_flow_added_mass():
    # potential flow in a concentric annulus: C_m = (b² + a²)/(b² − a²) = 2.3513
    # (Chen, Wambsganss & Jendrzejczyk 1976, their β → ∞ limit; probe note)
    assert concentric_added_mass_coefficient(A, B) == pytest.approx(2.351346822504294, rel=1e-14)
    c = annulus_coefficients(A, B, 3.0, 1e-14)
    assert c.c_m == pytest.approx(2.351346822504294, rel=2e-6)
    assert 0 < c.c_v < 1e-5


def test_large_stokes_number_matches_stokes_layer_dissipation():
    # Thin Stokes layers on both walls: mean dissipation μU²/(2δ) per area with the
    # potential-flow slip velocities 2Vb²/(b²−a²) (pipe) and 2Va²/(b²−a²) (wall) gives
    # C_v √β → 2√2 (1 + α³)/(1 − α²)², α = a/b (boundary-layer energy balance; same
    # leading term as Chen et al. 1976). Error O(1/√β).
    alpha = A / B
    limit = 2 * math.sqrt(2) * (1 + alpha ** 3) / (1 - alpha ** 2) ** 2
    errors = []
    for beta in (1e4, 1e6, 1e8):
        c = annulus_coefficients(A, B, 1.0, _nu_for(beta))
        errors.append(abs(c.c_v * math.sqrt(beta) / limit - 1))
    assert errors[2] < 1e-3
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] == pytest.approx(10.0, rel=0.05)   # first-order in 1/√β


def test_low_frequency_limit_is_steady_stokes_drag_in_an_annulus():
    # Steady Stokes flow, inner cylinder translating in a fixed outer one:
    # F = 4πμV / (ln(b/a) − (b² − a²)/(b² + a²)) (Happel & Brenner, Low Reynolds number
    # hydrodynamics, 1965, cylinder in a cylinder), i.e. C_v β → 4/(ln(b/a) − (b²−a²)/(b²+a²)).
    expected = 4.0 / (math.log(B / A) - (B * B - A * A) / (B * B + A * A))
    c = annulus_coefficients(A, B, 1.0, _nu_for(1e-4))
    assert c.c_v * c.stokes_number == pytest.approx(expected, rel=1e-8)


def test_annulus_converges_to_stokes_unconfined_cylinder():
    # b → ∞: Stokes (1851) H = 1 + 4K₁(λa)/(λa K₀(λa)); the confinement correction
    # decays like (a/b)² (image of the potential dipole), so 10× b → ~100× smaller error.
    nu = _nu_for(100.0)
    s = 2j * math.pi
    stokes = stokes_force_coefficient(A, s, nu)
    errors = [abs(annulus_force_coefficient(A, A * ratio, s, nu) / stokes - 1)
              for ratio in (10.0, 100.0, 1000.0)]
    assert errors[2] < 3e-6      # ≈ 2(a/b)², the inviscid (b²+a²)/(b²−a²) − 1 at b = 1000a
    assert errors[0] / errors[1] > 50 and errors[1] / errors[2] > 50


def test_stokes_cylinder_large_frequency_asymptote():
    # Stokes (1851): for large β, H ≈ 1 + 4/√(iβ): C_m ≈ 1 + 2√2/√β, C_v ≈ 2√2/√β
    beta = 1e8
    c = stokes_coefficients(A, 1.0, _nu_for(beta))
    assert c.c_m - 1 == pytest.approx(2 * math.sqrt(2) / math.sqrt(beta), rel=1e-3)
    assert c.c_v == pytest.approx(2 * math.sqrt(2) / math.sqrt(beta), rel=1e-3)
    assert math.isinf(c.outer_radius)


def test_probe_section_frequency_and_damping():
    # Theory numbers of the OpenFOAM probe (openfoam-annulus-probe.md, "measured / theory"
    # columns): 30 kg/m, 4.5 Hz in vacuum, a = 63.5 mm, b = 0.1 m, ρ = 1000 kg/m³.
    water = predict_spring_mass(PROBE_MASS, PROBE_K, A, B, 1000.0, 1e-6)
    assert water.f_n == pytest.approx(3.1759, abs=5e-5)
    assert water.zeta == pytest.approx(0.00376, abs=5e-6)
    heavy = predict_spring_mass(PROBE_MASS, PROBE_K, A, B, 1000.0, 1e-4)
    assert heavy.f_n == pytest.approx(3.0752, abs=5e-5)
    assert heavy.zeta == pytest.approx(0.04145, abs=5e-6)
    # the harmonic frequency solves ω²(m + m_a(ω)) = k exactly
    omega = 2 * math.pi * heavy.f_n
    assert omega ** 2 * (PROBE_MASS + heavy.added_mass) == pytest.approx(PROBE_K, rel=1e-10)
    assert heavy.f_vacuum == pytest.approx(4.5, rel=1e-12)


def test_free_decay_root_solves_the_characteristic_equation():
    # x ∝ e^{st}: (m + ρπa² H(s)) s² + k = 0; light damping → both readings agree
    heavy = predict_spring_mass(PROBE_MASS, PROBE_K, A, B, 1000.0, 1e-4)
    omega = 2 * math.pi * heavy.f_n_decay
    s = complex(-heavy.zeta_decay * omega, omega * math.sqrt(1 - heavy.zeta_decay ** 2))
    m_ref = 1000.0 * math.pi * A * A
    residual = (PROBE_MASS + m_ref * annulus_force_coefficient(A, B, s, 1e-4)) * s * s + PROBE_K
    assert abs(residual) / PROBE_K < 1e-8
    # the memory of the fluid force makes ζ_decay differ from the harmonic ζ by ~2 %
    assert heavy.zeta_decay == pytest.approx(heavy.zeta, rel=0.03)
    water = predict_spring_mass(PROBE_MASS, PROBE_K, A, B, 1000.0, 1e-6)
    assert water.zeta_decay == pytest.approx(water.zeta, rel=0.005)
    assert water.f_n_decay == pytest.approx(water.f_n, rel=1e-4)


def test_predict_section_uses_the_moving_mass_with_bore_fluid():
    section = Section(A, B, PROBE_MASS - 1000.0 * math.pi * 0.03 ** 2, PROBE_K, bore_radius_m=0.03)
    via_section = predict_section(section, 1000.0, 1e-4)
    direct = predict_spring_mass(PROBE_MASS, PROBE_K, A, B, 1000.0, 1e-4)
    assert via_section.f_n == pytest.approx(direct.f_n, rel=1e-12)
    assert via_section.zeta == pytest.approx(direct.zeta, rel=1e-12)
    assert "free decay root" in str(via_section)


def _multipole_added_mass(a: float, b: float, e: float, direction: str, order: int = 40,
                          points: int = 400) -> float:
    """Independent check: potential flow by least-squares multipole collocation.

    w(z) = Σ αₙ (a/(z − e))ⁿ + Σ βₙ (z/b)ⁿ; Im w = U·y (x motion) or −U·x (y motion) plus a
    constant on the pipe, a constant on the wall; C_m from the kinetic energy
    −U ∮ φ n ds / (πa²).
    """
    theta = 2 * np.pi * np.arange(points) / points
    z_pipe, z_wall = e + a * np.exp(1j * theta), b * np.exp(1j * theta)

    def basis(z):
        cols = [(a / (z - e)) ** n for n in range(1, order + 1)]
        cols += [(z / b) ** n for n in range(1, order + 1)]
        return np.array(cols).T

    bp, bw = basis(z_pipe), basis(z_wall)
    # real unknowns: Re and Im of each complex coefficient, then the two stream constants
    rows_p = np.hstack([bp.imag, bp.real, -np.ones((points, 1)), np.zeros((points, 1))])
    rows_w = np.hstack([bw.imag, bw.real, np.zeros((points, 1)), -np.ones((points, 1))])
    data = z_pipe.imag if direction == "x" else -z_pipe.real
    sol, *_ = np.linalg.lstsq(np.vstack([rows_p, rows_w]),
                              np.concatenate([data, np.zeros(points)]), rcond=None)
    n = bp.shape[1]
    coef = sol[:n] + 1j * sol[n:2 * n]
    phi = (bp @ coef).real
    normal = np.exp(1j * theta)
    n_dir = normal.real if direction == "x" else normal.imag
    energy = -np.sum(phi * n_dir) * a * 2 * np.pi / points
    return energy / (np.pi * a * a)


@pytest.mark.parametrize("e", [0.0, 0.005, 0.02, 0.03])
def test_eccentric_added_mass_matches_multipole_collocation(e):
    # Möbius-map (bipolar) series vs an independent multipole potential-flow solution, for
    # motion along (x) and across (y) the line of centres (equal in 2D potential flow,
    # Chen 1987 ch. 2)
    series = eccentric_added_mass_coefficient(A, B, e)
    for direction in ("x", "y"):
        assert series == pytest.approx(_multipole_added_mass(A, B, e, direction), rel=1e-9)


def test_eccentric_added_mass_limits_and_probe():
    # e = 0 → (b² + a²)/(b² − a²); continuous at e → 0; grows towards contact
    assert eccentric_added_mass_coefficient(A, B, 1e-9) == pytest.approx(
        concentric_added_mass_coefficient(A, B), rel=1e-12)
    values = [eccentric_added_mass_coefficient(A, B, e) for e in (0.0, 0.01, 0.02, 0.03, 0.035)]
    assert all(x < y for x, y in zip(values, values[1:]))
    # probe note: e = 20 mm in water, inviscid conformal map → f_n = 3.1028 Hz
    m_a = 1000.0 * math.pi * A * A * eccentric_added_mass_coefficient(A, B, 0.02)
    f_n = math.sqrt(PROBE_K / (PROBE_MASS + m_a)) / (2 * math.pi)
    assert f_n == pytest.approx(3.1028, abs=5e-5)


def test_bad_input_names_the_parameter():
    with pytest.raises(SimulationError, match="outer_radius"):
        annulus_coefficients(0.1, 0.05, 3.0, 1e-6)
    with pytest.raises(SimulationError, match="kinematic_viscosity"):
        annulus_coefficients(A, B, 3.0, 0.0)
    with pytest.raises(SimulationError, match="eccentricity"):
        eccentric_added_mass_coefficient(A, B, B - A)
    with pytest.raises(SimulationError, match="frequency"):
        stokes_coefficients(A, -1.0, 1e-6)
