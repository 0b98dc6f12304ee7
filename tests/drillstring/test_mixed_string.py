"""A string of several units: drill pipe over drill collars, each element its own section.

References: static equilibrium (the supports carry the weight, Σ m_i·g, of the elements
whatever their masses); API Spec 7-1 / RP 7G drill-collar table for the 6¼ × 2¼ in collar
(91 lb/ft = 135.4 kg/m); the potential-flow concentric added mass
C_m = (b² + a²)/(b² − a²) (Chen 1987, ch. 2), larger in the collar's smaller gap.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from drillstring import SimulationError, presets, simulate
from drillstring import layout as L
from drillstring.build import build_model
from drillstring.config import Geometry, apply_overrides
from drillstring.geometry import (
    INCH_M,
    REFERENCE_2022_UNIT,
    PipeUnit,
    StringSection,
    Tube,
    pipe_unit,
)

#: 6¼ in × 2¼ in drill collar, 91 lb/ft (API RP 7G), one element long, no tool joint upset
COLLAR = PipeUnit(name="collar-6.25x2.25", body=Tube.from_inches(6.25, 2.25),
                  tool_joint=None, length_m=REFERENCE_2022_UNIT.length_m,
                  mass_kg=91.0 * 0.45359237 / 0.3048 * REFERENCE_2022_UNIT.length_m,
                  kind="drill collar")
G = 9.8066


def _string(**models):
    geometry = Geometry(n_elements=22, sections=(StringSection(REFERENCE_2022_UNIT, 18),
                                                 StringSection(COLLAR, 4)))
    cfg = presets.corrected(damping="zeta:5", drag=None, buoyancy=False, fluid="constant")
    cfg = replace(cfg, geometry=geometry)
    return apply_overrides(cfg, {f"models.{k}": v for k, v in models.items()})


def test_each_element_has_its_units_section_and_the_joints_follow_the_bodies():
    km = build_model(_string(added_mass="potential", zeta_convention="unit"), 1.0)
    elem, joints = km.model.elem, km.model.joints
    assert elem[0, L.EP_M] == 196.8 and elem[21, L.EP_M] == pytest.approx(135.42 * 9.32,
                                                                           rel=1e-3)
    # corrected: one clearance, at the largest radius (the pipe's tool joint, the collar)
    assert elem[21, L.EP_CW] == pytest.approx(0.1 - 6.25 * INCH_M / 2, rel=1e-12)
    a, b = elem[21, L.EP_RADIUS], elem[21, L.EP_WELL]
    assert elem[21, L.EP_POTENTIAL] == pytest.approx(math.pi * a * a * (b * b + a * a)
                                                     / (b * b - a * a), rel=1e-12)
    assert elem[21, L.EP_POTENTIAL] > 2.5 * elem[0, L.EP_POTENTIAL]
    # pipe joints keep the file's compliance; collar joints the stiffness of E·I (bending)
    ref, collar = REFERENCE_2022_UNIT.body, COLLAR.body
    ratio = collar.polar_moment_m4 / ref.polar_moment_m4
    assert joints[0, L.JP_KB] == pytest.approx(1 / 1.45e-5, rel=1e-12)
    assert joints[20, L.JP_KB] == pytest.approx(ratio / 1.45e-5, rel=1e-12)
    # the pipe-to-collar joint: the two half-elements in series
    assert joints[17, L.JP_KB] == pytest.approx(2 / (1 + 1 / ratio) / 1.45e-5, rel=1e-12)


def test_a_pipe_and_collar_string_runs_and_the_supports_carry_its_weight():
    cfg = _string(added_mass="potential", zeta_convention="unit")
    res = simulate(cfg, t_end=8.0)
    elem = build_model(cfg, 1.0).model.elem
    late = res.t >= 6.0
    weight = G * elem[:, L.EP_M].sum()
    # static equilibrium: hook load + weight on bit = Σ m_i·g (no buoyancy, no drag)
    total = (res["hook_load"] + res["wob"])[late].mean()
    assert total == pytest.approx(weight, rel=2e-3)
    # the collars carry the larger added mass (smaller gap) and the larger damper
    assert res["added_mass_e22"][late].mean() > 2 * res["added_mass_e1"][late].mean()
    assert res["damping_e22"][late].mean() > res["damping_e1"][late].mean()


def test_sections_must_hold_the_elements():
    with pytest.raises(SimulationError, match="geometry.n_elements = 22 but geometry.sections "
                                              "hold 20 elements; set n_elements to 20"):
        Geometry(sections=(StringSection(REFERENCE_2022_UNIT, 16), StringSection(COLLAR, 4)))
    with pytest.raises(SimulationError, match=r"geometry\.sections\[1\]\.wellbore"):
        big = replace(COLLAR, body=Tube.from_inches(8.0, 2.25))
        Geometry(n_elements=20, sections=(StringSection(REFERENCE_2022_UNIT, 16),
                                          StringSection(big, 4)))
    assert np.isfinite(COLLAR.mass_kg)


def test_drillrsm_simulate_runs_drill_pipe_heavy_weight_and_collars(tmp_path, capsys):
    from drillstring import load_result
    from rsm.cli.main import main

    # 5 in drill pipe over 5 in heavy-weight pipe over 6½ in collars (the catalogue), 8½ in
    # hole; the collars' smaller gap carries the larger potential-flow added mass
    out = tmp_path / "bha.csv"
    code = main(["simulate", "--preset", "corrected", "--hole", "8.5", "--added-mass",
                 "potential", "--string", "5in-19.50-NC50:14,5in-HWDP-NC50:4,"
                 "DC-6.5x2.25-NC46:4", "--t-end", "0.2", "--no-progress", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    res = load_result(out)
    assert "added_mass_e22" in res.signals and "added_mass_e23" not in res.signals
    # each element its own unit's M_a = ρ·(A_bore + πa²·C_m)·L, a its largest radius (the
    # corrected preset's one clearance), b = 4.25 in
    b, rho = 4.25 * INCH_M, float(res["rho"][0])
    for e, name in ((1, "5in-19.50-NC50"), (15, "5in-HWDP-NC50"), (22, "DC-6.5x2.25-NC46")):
        unit = pipe_unit(name)
        a = unit.outer_radius_m
        c_m = (b * b + a * a) / (b * b - a * a)
        expected = rho * (unit.body.bore_area_m2 + math.pi * a * a * c_m) * unit.length_m
        assert float(res[f"added_mass_e{e}"][0]) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text, message", [
    ("5in-19.50-NC50", r"write UNIT:COUNT\[@HOLE\]"),
    ("5in:3", r"unit '5in' is not in the catalogue; known: \["),
    ("5in-19.50-NC50:3@9", r"hole '9' is not a catalogue bit size; known \(in\): \['6', "),
])
def test_a_bad_string_is_refused_with_the_fix(text, message, capsys):
    from rsm.cli.main import main

    with pytest.raises(SystemExit) as exit_:
        main(["simulate", "--string", text, "-o", "never.csv"])
    assert exit_.value.code == 2
    assert re.search(message, capsys.readouterr().err)


def test_a_string_that_does_not_fit_its_hole_names_the_fix(capsys):
    from rsm.cli.main import main

    assert main(["simulate", "--string", "DC-8x2.8125-NC56:4", "-o", "never.csv"]) == 2
    assert ("DC-8x2.8125-NC56 (outer radius 101.6 mm) does not fit in a hole of radius "
            "100.0 mm; give a larger --hole or DC-8x2.8125-NC56:4@HOLE") in \
        capsys.readouterr().err
