"""The pipe section the CFD cases oscillate: paper preset, eccentricity, errors."""

import math

import pytest

from drillstring.cfd.section import Section, paper_pipe_unit
from drillstring.cfd.theory import concentric_added_mass_coefficient, wet_frequency_hz
from drillstring.errors import SimulationError


def test_paper_unit_matches_the_reference_pipe_unit():
    s = paper_pipe_unit()
    # Plan / paper §2.1.2: upset r = 63.5 mm in a 0.1 m wellbore → concentric gap 36.5 mm,
    # the top of the case study's d_min box.
    assert s.concentric_gap_m == pytest.approx(0.0365, abs=1e-12)
    # Independent evaluation of the clamped–clamped first mode of the 9.32 m unit in air,
    # f = (β₁L)²/(2πL²)·√(EI/μ) (Blevins, Table 8-1, β₁L = 4.730041), E = 200 GPa, API 5D pipe
    # r_o = 44.45 mm, r_i = 35.1 mm, μ = 196.8 kg / 9.32 m (reference model).
    ei = 2.0e11 * math.pi * (0.04445**4 - 0.0351**4) / 4
    mu = 196.8 / 9.32
    f_beam = 4.730041**2 / (2 * math.pi * 9.32**2) * math.sqrt(ei / mu)
    assert s.dry_frequency_hz == pytest.approx(f_beam, rel=1e-5)
    assert s.mass_per_length_kg_m == pytest.approx(mu, rel=1e-4)
    # fluid in the bore moves with the pipe: ρπr_i²
    assert s.moving_mass_per_length(1000.0) - s.mass_per_length_kg_m == pytest.approx(
        1000.0 * math.pi * 0.0351**2)


def test_wet_frequency_is_the_spring_mass_with_potential_added_mass():
    s = paper_pipe_unit()
    rho = 1150.0
    added = concentric_added_mass_coefficient(0.0635, 0.1) * rho * math.pi * 0.0635**2
    expected = math.sqrt(s.stiffness_per_length_n_m2 / (s.moving_mass_per_length(rho) + added))
    assert wet_frequency_hz(s, rho) == pytest.approx(expected / (2 * math.pi), rel=1e-12)
    # eccentricity raises the added mass (Chen 1987), so the wet frequency drops
    assert wet_frequency_hz(s, rho, s.eccentricity_m(0.002)) < wet_frequency_hz(s, rho)


def test_eccentricity_from_minimum_gap():
    s = paper_pipe_unit()
    assert s.eccentricity_m(0.0365) == pytest.approx(0.0, abs=1e-15)   # concentric
    assert s.eccentricity_m(0.002) == pytest.approx(0.0345)             # e = (b − a) − d_min
    with pytest.raises(SimulationError, match="d_min=40 mm must lie in"):
        s.eccentricity_m(0.040)
    with pytest.raises(SimulationError, match="d_min=0 mm"):
        s.eccentricity_m(0.0)


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"outer_radius_m": -0.1}, "outer_radius_m"),
    ({"mass_per_length_kg_m": float("nan")}, "mass_per_length_kg_m"),
    ({"wellbore_radius_m": 0.05}, "wellbore_radius_m=0.05 must exceed"),
    ({"bore_radius_m": 0.07}, "bore_radius_m=0.07"),
])
def test_bad_section_names_the_parameter(kwargs, name):
    base = {"outer_radius_m": 0.0635, "wellbore_radius_m": 0.1, "mass_per_length_kg_m": 21.0,
            "stiffness_per_length_n_m2": 2.5e4}
    with pytest.raises(SimulationError, match=name):
        Section(**{**base, **kwargs})
