"""Issue 24, files in and out: special files are refused, never read; an output never makes a
folder that was not asked for; an output's name is checked before the work.

Each test is named after the guarantee it checks (docs/guarantees.md lists them). A reader that
blocks on a FIFO would hang the test, so the FIFO cases run the command in a child process with
a deadline.
"""

import os
import subprocess
import sys

import pytest

from rsm.cli.main import main
from rsm.decay import synthetic
from rsm.errors import RsmError
from rsm.fileio import make_output_folder, open_input, write_text_atomic

MODEL = os.path.join(os.path.dirname(__file__), "..", "..", "datasets", "models",
                     "zeta_eq6.json")


def _cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    code = f"from rsm.cli.main import main; raise SystemExit(main({list(args)!r}))"
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=timeout)


def _trace_text() -> str:
    tr = synthetic(zeta=0.03, f_n=4.0, dt=0.01, duration=4.0)
    return "t,x\n" + "\n".join(f"{a:.4f},{b:.6f}" for a, b in zip(tr.t, tr.x)) + "\n"


def test_a_fifo_given_as_a_trace_is_refused_never_read(tmp_path):
    fifo = tmp_path / "run001.csv"
    os.mkfifo(fifo)
    done = _cli("decay", str(fifo), "-o", str(tmp_path / "out.csv"), "--no-progress")
    assert done.returncode == 1
    assert "is a FIFO (named pipe), not a regular file" in done.stderr


def test_a_fifo_as_an_openfoam_restart_segment_is_refused_never_read(tmp_path):
    # issue 24: a FIFO as a restart segment hung decay (and cfd collect) forever
    history = tmp_path / "postProcessing" / "sixDoF"
    (history / "0").mkdir(parents=True)
    (history / "0.5").mkdir()
    first = history / "0" / "sixDoFRigidBodyState.dat"
    tr = synthetic(zeta=0.03, f_n=4.0, dt=0.01, duration=4.0)
    first.write_text("# Motion State\n# Time\tcentreOfRotation\tcentreOfMass\n" + "".join(
        f"{t:.4f}\t(0 0 0)\t({x:.6g} 0 0)\n" for t, x in zip(tr.t, 1e-3 * tr.x)))
    os.mkfifo(history / "0.5" / "sixDoFRigidBodyState.dat")
    done = _cli("decay", str(first), "-o", str(tmp_path / "out.csv"), "--no-progress")
    assert done.returncode == 1
    assert "0.5/sixDoFRigidBodyState.dat: cannot read it: it is a FIFO" in done.stderr


@pytest.mark.parametrize("args", [
    ["fit", "{fifo}", "--response", "y", "--factor", "a:0:1", "-o", "{out}/m.json"],
    ["simulate", "--damping", "{fifo}", "--t-end", "0.01", "-o", "{out}/r.csv"],
    ["sweep", "{fifo}", "-o", "{out}/store", "--no-progress"],
    ["optimize", "{fifo}", "--goal", "y:maximize:0:1"],
], ids=["fit-data", "model-json", "sweep-spec", "optimize-model"])
def test_a_fifo_given_as_any_input_file_is_refused_never_read(tmp_path, args):
    fifo = tmp_path / "input.json"
    os.mkfifo(fifo)
    done = _cli(*[a.format(fifo=fifo, out=tmp_path) for a in args])
    assert done.returncode == 2, done.stderr
    assert "FIFO (named pipe), not a regular file" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_device_is_refused_without_being_opened():
    with pytest.raises(RsmError, match="/dev/zero: cannot read it: it is a character device"):
        open_input("/dev/zero")


def test_a_folder_is_refused_where_a_file_is_read(tmp_path):
    with pytest.raises(RsmError, match="it is a folder, not a regular file"):
        open_input(tmp_path)


def test_an_output_in_a_missing_folder_is_refused_and_no_folder_is_made(tmp_path, capsys):
    # issue 24: optimize --csv /nonexistent/x.csv created folders at the root
    target = tmp_path / "nonexistent" / "deeper" / "x.csv"
    code = main(["optimize", MODEL, "--goal", "zeta:maximize:2:8", "--csv", str(target)])
    assert code == 2 and "does not exist; create it first" in capsys.readouterr().err
    assert not (tmp_path / "nonexistent").exists()
    for argv in (["decay", str(tmp_path / "t.csv"), "-o", str(target)],
                 ["simulate", "--t-end", "0.01", "-o", str(target)],
                 ["design", "bbd", "--factor", "a:0:1", "--factor", "b:0:1", "--factor", "c:0:1",
                  "-o", str(target)]):
        (tmp_path / "t.csv").write_text(_trace_text())
        assert main(argv) == 2, argv
        assert not (tmp_path / "nonexistent").exists()


def test_a_plot_folder_is_made_one_level_only(tmp_path):
    assert make_output_folder(tmp_path / "figs").is_dir()
    with pytest.raises(RsmError, match="does not exist; create it first"):
        make_output_folder(tmp_path / "no" / "figs")
    with pytest.raises(RsmError, match="does not exist"):
        write_text_atomic(tmp_path / "no" / "x.txt", "x")
    assert not (tmp_path / "no").exists()


@pytest.mark.parametrize("name", ["", "x" * 300 + ".csv"], ids=["empty", "300-characters"])
def test_an_output_name_that_cannot_be_a_file_is_refused_before_the_design(tmp_path, capsys,
                                                                          name):
    # issue 24: design -o '' and a 300-character -o were ValueError / OSError tracebacks
    code = main(["design", "bbd", "--factor", "a:0:1", "--factor", "b:0:1", "--factor", "c:0:1",
                 "-o", str(tmp_path / name) if name else name])
    err = capsys.readouterr().err
    assert code == 2 and ("empty" in err or "longer than" in err) and "Traceback" not in err


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)


def test_a_fifo_as_a_design_record_or_its_run_sheet_is_refused_never_read(tmp_path):
    # issue 24: Design.load read design.json and its CSV with open(): a FIFO blocked it
    assert main(["design", "bbd", "--factor", "a:0:1", "--factor", "b:0:1", "--factor",
                 "c:0:1", "-o", str(tmp_path / "d.csv")]) == 0
    for name in ("d.design.json", "d.csv"):
        saved = (tmp_path / name).read_bytes()
        (tmp_path / name).unlink()
        os.mkfifo(tmp_path / name)
        done = _run("from rsm.design import Design\n"
                    f"try:\n    Design.load({str(tmp_path / 'd.csv')!r})\n"
                    "except Exception as e:\n    print(type(e).__name__, e)")
        assert done.returncode == 0, done.stderr
        assert "RsmError" in done.stdout and f"{name}: cannot read it: it is a FIFO" \
            in done.stdout
        (tmp_path / name).unlink()
        (tmp_path / name).write_bytes(saved)


def test_a_fifo_beside_a_force_history_is_not_read_as_its_motion_or_unit_record(tmp_path):
    # issue 24: decay's forced-trace check read 0/pointDisplacement and case.json with
    # read_text(), and a unit run's unit.json was read the same way: a FIFO blocked them
    (tmp_path / "0").mkdir()
    os.mkfifo(tmp_path / "0" / "pointDisplacement")
    os.mkfifo(tmp_path / "case.json")
    os.mkfifo(tmp_path / "unit.json")
    done = _run("from rsm.decay.readers.openfoam import prescribed_motion\n"
                "from drillstring.cfd.resonance import read_unit\n"
                f"print(repr(prescribed_motion({str(tmp_path)!r})), read_unit({str(tmp_path)!r}))")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["''", "{}"]
