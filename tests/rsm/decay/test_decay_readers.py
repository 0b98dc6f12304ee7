"""Readers on fixtures written from the documented layouts (decay-analysis notes §2)."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from rsm import RsmError
from rsm.decay import analyze, read
from rsm.decay.readers import DecayReadWarning, detect
from rsm.decay.readers.text import read_lines

FIX = Path(__file__).parent / "fixtures"


def _read_quiet(path, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DecayReadWarning)
        return read(path, **kw)


def test_fluent_restart_keeps_last_rows_and_drops_truncated_line():
    # Notes §2.1 (d): continuation appends and repeats steps 151-200 → keep the last
    # occurrence; (e): a crash leaves a truncated last row → dropped with a warning.
    with pytest.warns(DecayReadWarning, match=r"fluent_restart.out, line 354"):
        tr = read(FIX / "fluent_restart.out")
    assert tr.source_format == "fluent" and len(tr) == 300
    assert tr.meta["duplicates_removed"] == 50 and tr.meta["channel"] == "report-disp-y"
    assert tr.meta["solver_step"] == pytest.approx(0.01)
    # The superseded rows carried +5e-3; the restart's values are a clean decay.
    k = int(np.argmin(np.abs(tr.t - 1.75)))
    w = 2 * np.pi * 4.5
    expected = 2e-3 * np.exp(-0.03 * w * 1.75) * np.cos(w * np.sqrt(1 - 0.03**2) * 1.75)
    assert tr.x[k] == pytest.approx(expected, abs=1e-8)
    assert analyze(tr).zeta == pytest.approx(0.03, rel=1e-4)


def test_fluent_steady_file_refused():
    with pytest.raises(RsmError, match=r"fluent_steady.out, line 3, column 1: steady"):
        read(FIX / "fluent_steady.out")


def test_system_coupling_last_iteration_per_step():
    # Notes §2.2: one row per coupling iteration; the last iteration of each step is the
    # history (earlier iterations here carry 1.5× the converged value).
    tr = read(FIX / "syscoupling.csv", signal="Displacement (Weighted Average)", unit="m")
    assert tr.source_format == "syscoupling" and len(tr) == 300
    assert tr.meta["iterations_dropped"] == 600 and tr.unit == "m"
    assert tr.x[0] == pytest.approx(9.522178e-04)
    default = read(FIX / "syscoupling.csv")
    assert default.meta["channel"] == "Force (Sum): Fluid x"  # convergence series skipped
    assert analyze(tr).zeta == pytest.approx(0.03, rel=1e-4)


def test_mechanical_export_in_mm_becomes_metres():
    tr = read(FIX / "mechanical_mm.txt")
    assert tr.source_format == "mechanical" and tr.meta["channel"] == "X Axis"
    assert tr.unit == "m" and tr.meta["original_unit"] == "mm"
    assert tr.x[0] == pytest.approx(2.856653e-3)  # 2.856653 mm
    assert read(FIX / "mechanical_mm.txt", signal="Y Axis").x[0] == pytest.approx(0.285665e-3)


def test_laser_log_dropouts_and_stand_off():
    # Notes §2.4: zeros when the target is lost, "Results Lock" repeats; absolute distance.
    tr = read(FIX / "laser_ar200.csv")
    assert tr.source_format == "laser"
    assert tr.meta["dropouts"] == 4 + 6  # four zeros, a run of 7 equal values keeps its first
    assert tr.meta["stand_off"] == pytest.approx(0.085, abs=2e-4)  # 85 mm
    assert tr.meta["original_time_unit"] == "ms" and tr.dt == pytest.approx(0.005)
    assert np.all(np.abs(tr.x) < 2.5e-3)
    res = analyze(tr)
    assert res.zeta == pytest.approx(0.02, rel=1e-3) and res.f_n == pytest.approx(4.0, rel=1e-4)


def test_generic_semicolon_decimal_comma():
    tr = read(FIX / "generic_decimal_comma.csv")
    assert tr.meta["delimiter"] == ";" and tr.meta["decimal"] == ","
    assert tr.meta["channel"] == "Weg" and tr.unit == "m"
    assert tr.x[0] == pytest.approx(1.5e-3)
    assert analyze(tr).zeta == pytest.approx(0.05, rel=1e-4)


@pytest.mark.parametrize("name,fmt", [("fluent_restart.out", "fluent"),
                                      ("syscoupling.csv", "syscoupling"),
                                      ("mechanical_mm.txt", "mechanical"),
                                      ("laser_ar200.csv", "laser"),
                                      ("generic_decimal_comma.csv", "delimited")])
def test_detection_from_first_lines(name, fmt):
    assert detect(read_lines(FIX / name)) == fmt


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,where", [
    ('"r"\n"Time Step" "r etc.."\n("Time Step" "r" "flow-time")\n1 0.1 0.01\n2 x 0.02\n'
     '3 0.3 0.03\n', r"line 5, column 2: 'x' in column 'r'"),
    ('"r"\n"Time Step" "r etc.."\n("Time Step" "r" "flow-time")\n1 0.1 0.01\n2 0.2\n'
     '3 0.3 0.03\n', r"line 5: 2 fields, the header has 3"),
    ('"r"\n"a"\n("Time Step" "r" "flow-time"\n1 0.1 0.01\n', r"line 3, column \d+: column "
     "tuple is not closed"),
    ("t,x\n0,1\n0.1,nan\n0.2,3\n0.3,4\n", r"line 3, column 2: 'nan'"),
    ("Iteration,Step\n1,1\n", r"line 1, column 3: steady System Coupling"),
    ("t,x\n0,1\n0,2\n0.2,3\n", r"line 3, column 1: time 0 s does not increase"),
])
def test_malformed_files_name_file_line_column(tmp_path, text, where):
    p = _write(tmp_path, "bad.txt", text)
    with pytest.raises(RsmError, match=where) as info:
        read(p)
    assert str(p) in str(info.value)


def test_column_choice_errors_list_the_columns(tmp_path):
    p = _write(tmp_path, "two.csv", "t [s],a [mm],b [mm]\n0,1,2\n0.1,2,3\n0.2,3,4\n")
    with pytest.raises(RsmError, match=r"signal column 'c' not found; columns are"):
        read(p, signal="c")
    assert read(p, signal=2).meta["channel"] == "b"
    with pytest.raises(RsmError, match="index 5 out of range"):
        read(p, signal=5)


def test_binary_and_missing_files(tmp_path):
    with pytest.raises(RsmError, match="NUL byte"):
        read(_write(tmp_path, "b.out", "\x00\x01"))
    with pytest.raises(RsmError, match="cannot read"):
        read(tmp_path / "none.out")
    with pytest.raises(RsmError, match="format 'xls' unknown"):
        read(tmp_path / "none.out", format="xls")


def test_unit_override_and_unknown_units(tmp_path):
    tr = _read_quiet(FIX / "fluent_restart.out", unit="mm")
    assert tr.unit == "m" and tr.meta["scale"] == 1e-3
    p = _write(tmp_path, "g.csv", "t [s],x [furlong]\n0,1\n0.1,2\n0.2,3\n")
    assert "not recognised" in read(p).meta["unit_note"]
    p = _write(tmp_path, "h.csv", "t [mm],x [m]\n0,1\n0.1,2\n0.2,3\n")
    with pytest.raises(RsmError, match="not a time unit"):
        read(p)


def test_fluent_header_problems_point_at_line_3(tmp_path):
    # Notes §2.1 (c): degenerate headers ("Time Step" "flow-time") with no value column exist.
    p = _write(tmp_path, "deg.out", '"r"\n"Time Step" etc..\n("Time Step" "flow-time")\n'
               "1 0.01\n2 0.02\n3 0.03\n")
    with pytest.raises(RsmError, match=r"deg.out, line 3: degenerate report file"):
        read(p)
    p = _write(tmp_path, "nt.out", '"r"\n"Time Step" etc..\n("Time Step" "r")\n1 0.1\n2 0.2\n')
    with pytest.raises(RsmError, match=r"nt.out, line 3: no 'flow-time' column"):
        read(p)
