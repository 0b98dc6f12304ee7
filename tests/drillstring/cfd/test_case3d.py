"""3-D segment cases: what is written, and (marker ``openfoam``) a tiny segment and a strip run.

The tiny segment (a 0.08 m joint between 0.06 m of body, level 0, ~8,000 cells, 80 steps)
runs in well under a minute on one idle core; the strip section is a 384-cell slab.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from drillstring.cfd.case import Numerics
from drillstring.cfd.case3d import SegmentCase, case_files, write_case
from drillstring.cfd.mesh3d import JointProfile
from drillstring.errors import SimulationError

TINY = JointProfile(0.04445, 0.0635, joint_length_m=0.08, body_length_m=0.06)
NEWTONIAN = dict(tau_pa=0.0, kappa_pa_sn=0.1, rho_kg_m3=1000.0, n=1.0)     # ν = 1e-4 m²/s


def test_case_files_reuse_the_2d_dictionaries_and_name_every_force():
    case = SegmentCase("tiny", TINY, joint_gap_mm=2.0, **NEWTONIAN)
    files = case_files(case)
    rec = json.loads(files["case.json"])
    assert rec["eccentricity_m"] == pytest.approx(0.1 - 0.0635 - 0.002)
    assert rec["symmetry_factor"] == 2.0
    n_layers = rec["mesh"]["n_layers"]
    assert len(rec["layers"]["zone"]) == n_layers
    assert sum(name.startswith("layer_k") for name in rec["outputs"]) == n_layers
    assert {"pipe", "zone_joint", "zone_end0", "zone_end1"} <= set(rec["outputs"])
    # the 2-D case's transport and schemes, its solvers with the DIC smoother
    assert "Newtonian" in files["constant/transportProperties"]
    assert "backward" in files["system/fvSchemes"]
    assert "DIC" in files["system/fvSolution"] and " GaussSeidel" not in files[
        "system/fvSolution"]
    assert "oscillatingDisplacement" in files["0/pointDisplacement"]
    assert "symmetryPlane" in files["0/U"] and "empty" not in files["0/U"]
    assert rec["commands"][0][:2] == ["cp", "-r"]
    slab = case_files(SegmentCase("s", TINY, joint_gap_mm=2.0, slab_radius_m=0.05,
                                  **NEWTONIAN))
    assert "empty" in slab["0/U"] and list(json.loads(slab["case.json"])["outputs"]) == ["pipe"]


def test_refusals_name_the_run_and_parameter(tmp_path):
    with pytest.raises(SimulationError, match="slab_radius_m"):
        SegmentCase("s", TINY, joint_gap_mm=None, slab_radius_m=0.07, **NEWTONIAN)
    with pytest.raises(SimulationError, match=r"d_min = 40 mm \(d_min_m=0.04\) must lie in"):
        SegmentCase("s", TINY, joint_gap_mm=40.0, **NEWTONIAN)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("user data")
    with pytest.raises(SimulationError, match="not empty"):
        write_case(SegmentCase("s", TINY, None, **NEWTONIAN), tmp_path / "mine")
    with pytest.raises(SimulationError, match="not a case written by drillrsm"):
        write_case(SegmentCase("s", TINY, None, **NEWTONIAN), tmp_path / "mine", force=True)


@pytest.mark.openfoam
def test_strip_section_matches_the_exact_concentric_theory(tmp_path):
    from drillstring.cfd.forced import analyze_forced_file
    from drillstring.cfd.runner import run_case
    from drillstring.cfd.theory import annulus_coefficients

    r = 0.05
    case = SegmentCase("slab", TINY, None, slab_radius_m=r, **NEWTONIAN,
                       numerics=Numerics(mesh_level=0, periods=2.0, frequency_hz=4.0))
    folder = write_case(case, tmp_path / "slab")
    assert run_case(folder).ok
    res = analyze_forced_file(folder / "postProcessing/pipe/0/force.dat", amplitude=5e-4,
                              frequency=4.0, section=case.joint_section, density=1000.0)
    exact = annulus_coefficients(r, 0.1, 4.0, 1e-4)
    # Chen, Wambsganss & Jendrzejczyk (1976): the 2-D validation puts level 0 within 0.3 %
    # in C_m and 1.1 % in ζ at ν = 1e-4 m²/s (docs/cfd.md); the half mesh doubles the force
    assert 2 * res.added_mass == pytest.approx(exact.added_mass(1000.0), rel=0.01)
    assert 2 * res.damping == pytest.approx(exact.damping(1000.0), rel=0.02)


@pytest.mark.openfoam
def test_tiny_segment_runs_and_its_forces_add_up(tmp_path):
    from drillstring.cfd.runner import run_case
    from drillstring.cfd.segment import StripCoefficients, analyze_segment, strip_prediction

    case = SegmentCase("tiny", TINY, None, **NEWTONIAN, numerics=Numerics(
        mesh_level=0, periods=2.0, steps_per_period=40, frequency_hz=4.0))
    folder = write_case(case, tmp_path / "tiny")
    outcome = run_case(folder)
    assert outcome.ok, outcome.log_tail
    log = (folder / "log.checkMesh").read_text()
    assert "Mesh OK." in log
    assert float(re.search(r"non-orthogonality Max: (\S+)", log).group(1)) < 40.0
    res = analyze_segment(folder)
    total = res.total
    # the force is linear in the fit: layers and zones (disjoint patches) sum to the wall
    assert res.layers["added_mass_kg"].sum() == pytest.approx(total["added_mass_kg"], rel=1e-6)
    assert res.zones["damping_n_s_m"].sum() == pytest.approx(total["damping_n_s_m"], rel=1e-6)
    # physics: a concentric segment's added mass lies between all-body and all-joint pipe,
    # and within 15 % of the strip integral of the exact section theory
    from drillstring.cfd.theory import annulus_coefficients

    length = total["length_m"]
    body, joint = (annulus_coefficients(r, 0.1, 4.0, 1e-4).added_mass(1000.0) * length
                   for r in (0.04445, 0.0635))
    assert body < total["added_mass_kg"] < joint
    theory = StripCoefficients.from_theory(np.linspace(0.04445, 0.0635, 9),
                                           wellbore_radius_m=0.1, frequency_hz=4.0,
                                           kinematic_viscosity=1e-4, density=1000.0)
    strip, _ = strip_prediction(json.loads((folder / "case.json").read_text()), theory)
    assert total["added_mass_kg"] == pytest.approx(strip["added_mass_kg"].sum(), rel=0.15)


def test_segment_study_command_refuses_unknown_cases_and_meshes(tmp_path, capsys):
    from rsm.cli.main import main

    base = ["cfd", "segment-study", "--workdir", str(tmp_path / "w"), "--out", str(tmp_path / "o")]
    assert main(base + ["--cases", "nope"]) == 2
    assert "--cases nope: not a case of the study; choose from concentric-newtonian" in (
        capsys.readouterr().err)
    assert main(base + ["--meshes", "1-0"]) == 2
    assert "--meshes '1-0': give LEVEL:AXIAL" in capsys.readouterr().err
    assert not (tmp_path / "w").exists() and not (tmp_path / "o").exists()
