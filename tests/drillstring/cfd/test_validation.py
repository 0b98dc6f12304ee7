"""Real OpenFOAM runs against the exact linear theory (coarse cases, each under 60 s).

Tolerances come from the convergence study in drillstring/docs/cfd.md ("Validation"):
on mesh level 1 at 100 steps per period the heavy-damping (ν = 1e-4 m²/s) forced run is
within 0.1 % in f_n, 1.2 % in ζ and 0.3 % in C_m of the Chen, Wambsganss & Jendrzejczyk
(1976) solution (measured −0.07 %, +1.12 %, +0.24 %). Light damping (ν = 1e-5 m²/s, ζ = 0.0128)
is within 3 % in ζ on mesh level 2 (measured +2.00 %, f_n −0.06 %; level 1 is +2.97 %, too close
to the limit to test; water needs the mesh extrapolation of the doc). The eccentric run
(e = 20 mm) is at water viscosity, the lowest the case builder runs; its C_m over its
concentric twin's (same viscosity and mesh) is within 0.3 % of the conformal-map ratio
(measured +0.28 %), while each C_m alone sits above the inviscid value by its Stokes-layer
correction (+1.5 % concentric, where the exact viscous theory says +1.45 %; +1.8 % eccentric).
These tests need OpenFOAM (CI installs it); they fail, not skip, without it.
"""

from __future__ import annotations

import pytest

from drillstring.cfd.theory import (
    concentric_added_mass_coefficient,
    eccentric_added_mass_coefficient,
)
from drillstring.cfd.validation import run_all

pytestmark = pytest.mark.openfoam


def test_forced_heavy_damping_matches_annulus_theory(tmp_path):
    row = run_all(tmp_path, only=["mesh-heavy-L1"], progress=lambda _msg: None).iloc[0]
    # Chen et al. (1976) harmonic f_n, ζ of the paper's section at ν = 1e-4 m²/s
    # (theory.predict_section); issue 12 acceptance: f_n within 0.5 %, ζ within 3 %
    assert abs(row["f_n_error_pct"]) < 0.5
    assert abs(row["zeta_error_pct"]) < 3.0
    assert abs(row["c_m_error_pct"]) < 1.0
    assert row["flags"] == ""


def test_forced_light_damping_matches_annulus_theory(tmp_path):
    row = run_all(tmp_path, only=["mesh-light-L2"], progress=lambda _msg: None).iloc[0]
    # Chen et al. (1976) harmonic f_n, ζ of the paper's section at ν = 1e-5 m²/s
    # (theory.predict_section: ζ = 0.01283, Stokes layer 1.0 mm); issue 12 acceptance:
    # f_n within 0.5 %, ζ within 3 %
    assert row["zeta_theory"] < 0.015   # light damping: ζ about 1 %
    assert abs(row["f_n_error_pct"]) < 0.5
    assert abs(row["zeta_error_pct"]) < 3.0
    assert abs(row["c_m_error_pct"]) < 1.0
    assert row["flags"] == ""


def test_eccentric_added_mass_matches_conformal_map(tmp_path):
    table = run_all(tmp_path, only=["eccentric-L1", "mesh-water-L1"], progress=lambda _msg: None)
    eccentric, concentric = table.iloc[0], table.iloc[1]
    # inviscid C_m of the e = 20 mm annulus by the Moebius (bipolar) map (Chen 1987) and of
    # the concentric one, (b² + a²)/(b² − a²), for a = 63.5 mm, b = 0.1 m
    c_map = eccentric_added_mass_coefficient(0.0635, 0.1, 0.02)
    assert eccentric["c_m_theory"] == pytest.approx(c_map, rel=1e-12)
    ratio = c_map / concentric_added_mass_coefficient(0.0635, 0.1)
    assert eccentric["c_m"] / concentric["c_m"] == pytest.approx(ratio, rel=0.01)
    assert 0 < eccentric["c_m_error_pct"] < 2.5   # viscous layers add mass; see docstring
