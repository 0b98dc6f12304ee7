"""One place for each range rule: config construction, and build_model for the rest.

``drillstring.config`` refuses out-of-range values when a section is built (spec
drillstring-reference-model.md §1 values are the defaults); ``build_model`` keeps only what a
single section cannot check: choices, element numbers against n, and combinations.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from drillstring import SimulationError, StringConfig, presets
from drillstring.build import build_model
from drillstring.config import Compliance, Geometry, TopDrive, apply_overrides
from drillstring.geometry import REFERENCE_2022_UNIT


@pytest.mark.parametrize(("make", "message"), [
    # §1: 22 elements, m = 196.8 kg, L = 9.32 m; joints need >= 2 elements
    (lambda: Geometry(n_elements=1), r"geometry\.n_elements = 1 is not physical: allowed an "
                                     r"integer >= 2"),
    (lambda: replace(REFERENCE_2022_UNIT, mass_kg=0.0), r"unit\.mass_kg = 0\.0 kg .* > 0 kg"),
    (lambda: replace(REFERENCE_2022_UNIT, length_m=-9.32),
     r"unit\.length_m = -9\.32 m .* > 0 m"),
    # §1: C_A, C_B, C_S, C_T; a joint's stiffness is 1/compliance
    (lambda: Compliance(axial=0.0), r"compliance\.axial = 0\.0 m/N .* > 0 m/N"),
    (lambda: Compliance(bending=-1.0), r"compliance\.bending = -1\.0 rad/\(N·m\) .* > 0"),
    (lambda: Compliance(shear=float("nan")), r"compliance\.shear = nan m/N"),
    (lambda: Compliance(torsion=0.0), r"compliance\.torsion = 0\.0 rad/\(N·m\)"),
    # §6.1: the PID's β, τ_D, τ_I divide
    (lambda: TopDrive(beta=0.0), r"top_drive\.beta = 0\.0 is not physical: .* > 0"),
    (lambda: TopDrive(tau_d=0.0), r"top_drive\.tau_d = 0\.0 s .* > 0 s"),
    (lambda: TopDrive(tau_i=-0.1), r"top_drive\.tau_i = -0\.1 s .* > 0 s"),
])
def test_ranges_are_refused_where_the_config_is_built(make, message):
    with pytest.raises(SimulationError, match=message):
        make()


@pytest.mark.parametrize(("override", "message"), [
    # element numbers against n (§7.1 pulse on element 10, §7.2 unbalance on element 11)
    ({"pulse.element": 23}, r"pulse\.element = 23: give an element 1\.\.22, or 0 for none"),
    ({"n_elements": 5}, r"pulse\.element = 10: give an element 1\.\.5, or 0 for none"),
    ({"unbalance.element": 30, "pulse.element": 0},
     r"unbalance\.element = 30: give an element 1\.\.22"),
    # combinations: a weightless point mass needs a mass; kp/β = 1 makes the loop singular
    ({"unbalance.mass": 0.0}, r"unbalance\.mass = 0\.0: must be > 0 \(or element = 0\)"),
    ({"top_drive.kp": 0.01}, r"kp/beta = 1 makes the speed-source loop singular"),
    # a model source for damping = 'model' (set together with it, one override at a time)
    ({"models.damping": "model"}, r"models\.damping = 'model' needs models\.damping_model"),
])
def test_what_only_build_model_can_check(override, message):
    # overrides are applied one field at a time, so rules that tie fields together wait
    # for build_model
    cfg = apply_overrides(presets.reference_2022(damping=1e4, drag=None, buoyancy=False),
                          override)
    with pytest.raises(SimulationError, match=message):
        build_model(cfg, 1.0)


@pytest.mark.parametrize(("override", "message"), [
    ({"contact.law": "tangential"}, r"contact\.law = 'tangential': use one of "
                                    r"\['componentwise', 'radial'\]"),
    ({"contact.clearance": "bore"}, r"contact\.clearance = 'bore'"),
    ({"supports.bottom_frame": "rotating"}, r"supports\.bottom_frame = 'rotating'"),
    ({"models.dmin": "axial"}, r"models\.dmin = 'axial'"),
    ({"models.damping": "viscous"}, r"models\.damping = 'viscous': use one of "
                                    r"\['fixed', 'zeta', 'model', 'coefficient'\]"),
    ({"models.zeta_convention": "modal"}, r"models\.zeta_convention = 'modal': use one of "
                                          r"\['critical-shear', 'unit'\]"),
    ({"models.model_units": "mm"}, r"models\.model_units = 'mm'"),
    ({"fluid.kind": "random"}, r"fluid\.kind = 'random': use one of "
                               r"\['constant', 'series', 'noise'\]"),
])
def test_choices_are_refused_where_the_config_is_built(override, message):
    with pytest.raises(SimulationError, match=message):
        apply_overrides(presets.reference_2022(), override)


def test_choice_codes_are_the_kernel_codes():
    from drillstring import layout as L
    from drillstring.config import CHOICES

    assert CHOICES["contact", "law"].index("radial") == L.CONTACT_RADIAL
    assert CHOICES["contact", "law"].index("componentwise") == L.CONTACT_COMPONENTWISE
    assert CHOICES["models", "dmin"].index("radial") == L.DMIN_RADIAL
    assert [CHOICES["models", "damping"].index(k) for k in ("fixed", "zeta", "model")] == \
        [L.DAMP_FIXED_R, L.DAMP_FIXED_ZETA, L.DAMP_MODEL]
    # P_BOTTOM_FRAME: 0 = the file's body frame (kernel rhs._supports)
    assert CHOICES["supports", "bottom_frame"].index("body") == 0


def test_valid_edges_still_build():
    # no pulse / no unbalance (element 0) with zero unbalance mass is a valid set-up
    cfg = apply_overrides(StringConfig(), {"pulse.element": 0, "unbalance.element": 0,
                                           "unbalance.mass": 0.0, "n_elements": 2})
    assert build_model(cfg, 1.0).n_states > 0
    # the element numbers at the top of the range
    cfg = replace(cfg, pulse=replace(cfg.pulse, element=2),
                  unbalance=replace(cfg.unbalance, element=2, mass=1.0))
    assert build_model(cfg, 1.0).n_states > 0
