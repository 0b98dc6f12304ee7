"""Configuration, overrides and presets (spec: drillstring-reference-model.md §1, §12)."""

from __future__ import annotations

import json
import math

import pytest

from drillstring import SimulationError, StringConfig, presets
from drillstring.config import apply_overrides


def test_defaults_are_the_file_values():
    c = StringConfig()
    # spec §1: m = 196.8 kg, L = 9.32 m, C_A, C_B, C_S, C_T, R_CON, k_w, R_WB, V
    assert (c.geometry.unit.mass_kg, c.geometry.unit.length_m, c.geometry.volume) == (
        196.8, 9.32, 0.0252)
    # spec §1: pipe radii 44.45 mm and 35.1 mm, upset 63.54 mm, r_w = 0.1 m
    assert (c.geometry.unit.body.outer_radius_m, c.geometry.unit.body.inner_radius_m,
            c.geometry.unit.tool_joint.outer_radius_m, c.geometry.wellbore.radius_m) == (
        0.04445, 0.0351, 0.06354, 0.1)
    assert (c.compliance.axial, c.compliance.bending, c.compliance.shear,
            c.compliance.torsion) == (1.9e-8, 1.45e-5, 2.37e-7, 1.2e-5)
    assert (c.contact.stiffness, c.contact.wall_damping) == (1e6, 100.0)
    # spec §6.1: 10 rad/s set-point is 95.49 rpm, not the comment's 100 rpm
    assert c.top_drive.rpm == pytest.approx(95.493, abs=1e-3)


def test_overrides_short_names_and_paths():
    c = apply_overrides(presets.reference_2022(), {"rpm": 120, "tau": 3, "kappa": 0.5,
                                                    "rho": 1100, "v": 1.0, "t_end": 30,
                                                    "supports.bottom_frame": "inertial"})
    assert c.top_drive.speed == pytest.approx(120 * 2 * math.pi / 60)
    assert (c.fluid.kind, c.fluid.tau, c.fluid.kappa, c.fluid.rho, c.fluid.v) == (
        "constant", 3.0, 0.5, 1100.0, 1.0)
    assert c.t_end == 30.0 and c.supports.bottom_frame == "inertial"
    assert apply_overrides(c, {"damping_r": 5000}).models.damping == "fixed"
    with pytest.raises(SimulationError, match="short names"):
        apply_overrides(c, {"speed": 3})
    with pytest.raises(SimulationError, match="cannot convert"):
        apply_overrides(c, {"rpm": "fast"})


def test_to_dict_is_canonical_json():
    c = presets.reference_2022()
    text = json.dumps(c.to_dict(), sort_keys=True)
    assert json.dumps(apply_overrides(c, {}).to_dict(), sort_keys=True) == text
    assert json.loads(text)["models"]["damping_model"] == "eq6"
    assert json.dumps(apply_overrides(c, {"rho": 1001}).to_dict(), sort_keys=True) != text


def test_presets_and_switches():
    fd = presets.reference_2022(damping=10000.0, drag=None, buoyancy=False)
    assert fd.fluid.seeds == presets.FD_SEEDS and fd.models.damping_value == 1e4
    dm = presets.reference_2022()
    assert dm.fluid.seeds == presets.DM_SEEDS and dm.models.model_units == "metres"
    assert presets.reference_2022(damping="zeta:17.35").models.damping == "zeta"
    cor = presets.corrected()
    # spec §12-13: L/(G·J) with G = 80 GPa is 3.11e-5 rad/(N·m)
    assert cor.compliance.torsion == pytest.approx(3.11e-5, rel=2e-3)
    assert (cor.contact.law, cor.contact.clearance, cor.models.dmin, cor.models.model_units,
            cor.supports.bottom_frame, cor.contact.wall_damping_always) == (
        "radial", "upset", "radial", "declared", "inertial", False)
    assert cor.models.drag_guard == pytest.approx(196.8 * 9.8066)
    keep = presets.corrected(radial_contact=False, torsion_from_g=False, drag_guard=False)
    assert keep.contact.law == "componentwise" and keep.compliance.torsion == 1.2e-5
    assert keep.models.drag_guard is None
    with pytest.raises(SimulationError, match="fluid"):
        presets.reference_2022(fluid="wavy")


@pytest.mark.parametrize(("override", "parameter", "allowed"), [
    # a density, yield stress, consistency or flow speed below zero has no meaning
    ({"rho": -5}, "fluid.rho", ">= 0 kg/m³"),
    ({"tau": float("nan")}, "fluid.tau", ">= 0 Pa"),
    ({"v": float("inf")}, "fluid.v", ">= 0 m/s"),
    # a negative damper feeds energy into the string (passivity of a resistor)
    ({"damping_r": -10}, "models.damping_value", ">= 0 N·s/m"),
    # a negative ζ likewise; ζ above 100 % is an overdamped section, simulated as it is
    ({"zeta": -1.0}, "models.damping_value", ">= 0 %"),
    ({"models.coefficient_frequency": 0.0}, "models.coefficient_frequency", "> 0 Hz"),
    ({"fluid.flow_index": 0.0}, "fluid.flow_index", "> 0"),
    ({"supports.top_damping": -1.0}, "supports.top_damping", ">= 0 N·s/m"),
    ({"contact.stiffness": 0.0}, "contact.stiffness", "> 0 N/m"),
    ({"geometry.unit.mass_kg": -196.8}, "unit.mass_kg", "> 0 kg"),
    ({"geometry.wellbore.radius_m": 0.05}, "geometry.wellbore.radius_m", "> 0.06354 m"),
    ({"compliance.shear": 0.0}, "compliance.shear", "> 0 m/N"),
    ({"n_elements": 1}, "geometry.n_elements", "integer >= 2"),
    ({"t_end": 0}, "config.t_end", "> 0 s"),
    ({"output_rate": -100}, "config.output_rate", "> 0 Hz"),
])
def test_unphysical_values_are_refused(override, parameter, allowed):
    with pytest.raises(SimulationError) as exc:
        apply_overrides(presets.reference_2022(), override)
    message = str(exc.value)
    key = next(iter(override))
    assert f"override {key!r}" in message and parameter in message and allowed in message
    assert repr(float(override[key])) in message or repr(override[key]) in message


def test_range_checks_at_construction_and_in_series():
    from drillstring.config import FluidInputs, FluidModels

    with pytest.raises(SimulationError, match=r"models.damping_value = -10.0 N·s/m"):
        FluidModels(damping="fixed", damping_value=-10.0)
    with pytest.raises(SimulationError, match=r"fluid.series row 1 .*rho = -1.0"):
        FluidInputs(kind="series", series=((0, 5, 1, 1000, 0.75), (1, 5, 1, -1.0, 0.75)))
    # the ends of the allowed ranges are accepted: no fluid, ζ = 100 % (critical), R = 0
    assert FluidInputs(tau=0, kappa=0, rho=0, v=0).rho == 0
    assert FluidModels(damping="zeta", damping_value=100.0).damping_value == 100.0
    # changing the damping kind and value together: R = 5e4 N·s/m is no valid ζ
    c = apply_overrides(presets.reference_2022(damping="zeta:17.35"), {"damping_r": 5e4})
    assert (c.models.damping, c.models.damping_value) == ("fixed", 5e4)
    # a reversed spin is physical
    assert apply_overrides(c, {"rpm": -30}).top_drive.speed < 0
