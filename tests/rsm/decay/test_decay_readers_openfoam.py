"""OpenFOAM function-object histories (openfoam-annulus-probe notes, "Files OpenFOAM writes").

The synthetic files follow the layout OpenFOAM v1912 writes (tab-separated, vectors in
parentheses, '#' header) and carry the exact free decay of a damped oscillator,
x(t) = X0 e^{-ζωt} cos(ω_d t), so ζ and f_n are known exactly.
"""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rsm import RsmError
from rsm.cli.main import main
from rsm.decay import analyze, read
from rsm.decay.readers import DecayReadWarning, detect
from rsm.decay.readers.openfoam import history_file, segments
from rsm.decay.readers.text import read_lines

ZETA, F_N, X0 = 0.04, 3.07, 1.5e-3  # ζ, Hz, m: the probe's ν = 1e-4 case (ζ 0.0413, 3.07 Hz)
FIX = Path(__file__).parent / "fixtures"


def decay(t):
    w = 2 * math.pi * F_N
    return X0 * np.exp(-ZETA * w * t) * np.cos(w * math.sqrt(1 - ZETA**2) * t)


def motion_text(t, x, header=("# Motion State",), bias=0.0):
    rows = [f"{ti:.6g}\t({xi + bias:.9e} 0 0.005)\t({xi + bias:.9e} 0 0.005)\t(0 0 0)\t"
            f"({-xi:.6e} 0 0)\t(0 0 0)" for ti, xi in zip(t, x)]
    return "\n".join([*header, "# Time\tcentreOfRotation\tcentreOfMass\trotation\tvelocity\tomega",
                      *rows]) + "\n"


def force_text(t, f):
    rows = [f"{ti:.6g}\t({fi:.9e} 1e-09 0)\t({0.9 * fi:.9e} 0 0)\t({0.1 * fi:.9e} 0 0)"
            for ti, fi in zip(t, f)]
    return "\n".join(["# Force", "# CofR                : (0 0 0)", "#",
                      "# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y "
                      "pressure_z)\t(viscous_x viscous_y viscous_z)", *rows]) + "\n"


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def case(tmp_path):
    """A case folder with a motion history in two restart segments and a force history."""
    t1, t2 = np.arange(1, 601) * 1e-3, np.arange(551, 1501) * 1e-3
    pp = tmp_path / "run001" / "postProcessing"
    # The first run reached 0.6 s; the restart from the write time 0.55 s recomputed
    # 0.551-0.6 s: the old rows there carry a 1 mm bias, so keeping them would show.
    write(pp / "sixDoFRigidBodyState" / "0" / "sixDoFRigidBodyState.dat",
          motion_text(t1[t1 <= 0.55], decay(t1[t1 <= 0.55]))
          + "".join(motion_text(t1[t1 > 0.55], decay(t1[t1 > 0.55]), header=(), bias=1e-3)
                    .splitlines(True)[1:]))
    write(pp / "sixDoFRigidBodyState" / "0.55" / "sixDoFRigidBodyState.dat",
          motion_text(t2, decay(t2)))
    write(pp / "forces" / "0" / "force.dat", force_text(t1, 239.83 * 0.3 * decay(t1)))
    return tmp_path / "run001"


def test_motion_history_is_detected_and_in_metres(case):
    f = case / "postProcessing/sixDoFRigidBodyState/0/sixDoFRigidBodyState.dat"
    assert detect(read_lines(f)) == "openfoam"
    tr = read(f)
    assert tr.source_format == "openfoam" and tr.meta["channel"] == "centreOfMass_x"
    assert tr.unit == "m" and tr.meta["original_unit"] == "m" and "unit_note" not in tr.meta
    assert tr.meta["channels"][:4] == ["Time", "centreOfRotation_x", "centreOfRotation_y",
                                       "centreOfRotation_z"]
    assert tr.meta["solver_step"] == pytest.approx(1e-3)


def test_restart_segments_are_appended_and_the_overlap_resolved(case):
    tr = read(case / "postProcessing/sixDoFRigidBodyState/0.55/sixDoFRigidBodyState.dat")
    # 550 rows of the first run up to 0.55 s, then the restart's 950 rows.
    assert len(tr) == 1500 and tr.meta["duplicates_removed"] == 50
    assert [Path(s).parent.name for s in tr.meta["segments"]] == ["0", "0.55"]
    np.testing.assert_allclose(tr.x, decay(tr.t), atol=1e-12)  # the biased rows are gone
    res = analyze(tr)
    # exact decay: ζ and the undamped f_n as generated
    assert res.zeta == pytest.approx(ZETA, rel=1e-3)
    assert res.f_n == pytest.approx(F_N, rel=1e-4)


def test_restart_written_beside_the_first_file(tmp_path):
    # A restart into the same time folder: OpenFOAM names the new file <name>_<startTime>.dat.
    t1, t2 = np.arange(1, 301) * 1e-3, np.arange(201, 901) * 1e-3
    fo = tmp_path / "postProcessing" / "motion" / "0"
    write(fo / "sixDoFRigidBodyState.dat", motion_text(t1, decay(t1), bias=0.0))
    write(fo / "sixDoFRigidBodyState_0.2.dat", motion_text(t2, decay(t2)))
    assert [p.name for p in segments(fo / "sixDoFRigidBodyState.dat")] == [
        "sixDoFRigidBodyState.dat", "sixDoFRigidBodyState_0.2.dat"]
    tr = read(fo / "sixDoFRigidBodyState.dat")
    assert len(tr) == 900 and tr.meta["duplicates_removed"] == 100


def test_force_history_total_x_in_newtons_per_slab(case):
    tr = read(case / "postProcessing/forces/0/force.dat")
    assert tr.meta["channel"] == "total_x" and tr.unit == "N"
    assert "slab depth" in tr.meta["per"]
    assert tr.x[0] == pytest.approx(239.83 * 0.3 * decay(np.array([1e-3]))[0])
    viscous = read(case / "postProcessing/forces/0/force.dat", signal="viscous_x")
    np.testing.assert_allclose(viscous.x, 0.1 * tr.x, rtol=1e-8)


def test_case_folder_reads_its_motion_history(case):
    assert history_file(case).name == "sixDoFRigidBodyState.dat"
    assert len(read(case)) == 1500
    (case / "postProcessing" / "sixDoFRigidBodyState").rename(case / "other")
    assert history_file(case).name == "force.dat"  # no motion history: the force one


def test_folder_without_results_is_one_clear_error(tmp_path):
    with pytest.raises(RsmError, match=r"not an OpenFOAM case with results"):
        read(tmp_path)


def test_bad_number_names_line_and_column(tmp_path):
    t = np.arange(1, 50) * 1e-3
    lines = motion_text(t, decay(t)).splitlines()
    lines[10] = lines[10].replace("(0 0 0)", "(0 nan 0)", 1)
    f = write(tmp_path / "sixDoFRigidBodyState.dat", "\n".join(lines) + "\n")
    # line 11 of the file; column 9 = rotation_y (Time, 3 + 3 vector components, then rotation)
    with pytest.raises(RsmError, match=r"line 11, column 9: 'nan' in column 'rotation_y'"):
        read(f)


def test_column_count_mismatch_is_refused(tmp_path):
    f = write(tmp_path / "force.dat", "# Time\t(total_x total_y total_z)\tpressure\n"
              "0.1\t(1 0 0)\n0.2\t(2 0 0)\n")
    with pytest.raises(RsmError, match=r"line 2: 2 fields but the column line"):
        read(f)


def test_truncated_last_row_dropped_with_warning(tmp_path):
    t = np.arange(1, 400) * 1e-3
    text = motion_text(t, decay(t))
    f = write(tmp_path / "sixDoFRigidBodyState.dat", text[: text.rstrip().rfind("(0 0 0)")])
    with pytest.warns(DecayReadWarning, match="truncated last row"):
        tr = read(f)
    assert len(tr) == 398


def test_rotation_unit_follows_the_angle_units_header(tmp_path):
    rows = [f"{0.001 * k:g}\t(0 0 0)\t(0 0 0)\t(0 0 {k:g})\t(0 0 0)\t(0 0 0)" for k in range(1, 5)]
    f = write(tmp_path / "s.dat", motion_text([], [], header=("# Motion State",
              "# Angle Units : degrees")) + "\n".join(rows) + "\n")
    tr = read(f, signal="rotation_z")
    # degrees are kept as declared (rsm.units has no degree) and the trace says so
    assert tr.unit == "deg" and tr.x[-1] == 4.0 and "not recognised" in tr.meta["unit_note"]
    g = write(tmp_path / "r.dat", motion_text([], [], header=("# Motion State",
              "# Angle Units : radians")) + "\n".join(rows) + "\n")
    assert read(g, signal="rotation_z").unit == "rad"


def test_real_openfoam_v1912_files_read():
    # Truncated copies of files OpenFOAM v1912 wrote for two coarse campaign cases
    # (drillrsm cfd cases ... --numerics mesh_level=0): a free decay released from
    # X0 = -0.5 mm and a forced run; the values below are their first rows.
    motion = read(FIX / "openfoam_sixDoFRigidBodyState.dat")
    assert motion.source_format == "openfoam" and motion.meta["channel"] == "centreOfMass_x"
    assert len(motion) == 40 and motion.unit == "m"
    assert motion.t[0] == pytest.approx(0.007372466587)
    assert motion.x[0] == pytest.approx(-4.9431900241e-04)
    force = read(FIX / "openfoam_force.dat")
    assert force.meta["channel"] == "total_x" and force.unit == "N" and len(force) == 40
    assert force.x[0] == pytest.approx(-4.3634658519e-01)
    both = [read(FIX / f, signal=s).x for f, s in (("openfoam_force.dat", "pressure_x"),
                                                   ("openfoam_force.dat", "viscous_x"))]
    np.testing.assert_allclose(both[0] + both[1], force.x, rtol=1e-9)  # total = p + viscous


def test_decay_cli_on_a_campaign_folder(case, tmp_path):
    t = np.arange(1, 1001) * 1e-3
    write(case.parent / "run002" / "postProcessing/sixDoFRigidBodyState/0/"
          "sixDoFRigidBodyState.dat", motion_text(t, decay(t)))
    runs = write(tmp_path / "runs.csv", "run,dmin\n1,0.0\n2,36.5\n")
    out = tmp_path / "responses.csv"
    # `drillrsm decay CAMPAIGN/`: every case folder in it is one trace
    assert main(["decay", str(case.parent), "--runs", str(runs), "--match", r"run(\d+)",
                 "-o", str(out)]) == 0
    table = pd.read_csv(out)
    assert table["run"].tolist() == [1, 2]
    np.testing.assert_allclose(table["zeta"], ZETA, rtol=2e-3)
