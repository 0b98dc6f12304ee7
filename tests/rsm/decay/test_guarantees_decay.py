"""Issue 15, decay stage: nothing of the user's is overwritten, and bad input is one RsmError.

Each test is named after the guarantee it checks (docs/guarantees.md lists them).
"""

import dataclasses
import subprocess
import sys
import warnings
from pathlib import Path

import pandas as pd
import pytest

from rsm import RsmError
from rsm.cli.main import main
from rsm.decay import analyze, batch, read, synthetic


def _trace(path: Path, zeta: float = 0.04) -> None:
    tr = synthetic(zeta=zeta, f_n=4.5, dt=0.03, duration=6.0)
    path.write_text("t [s],x [mm]\n" + "\n".join(f"{a},{1e3 * b}" for a, b in zip(tr.t, tr.x)))


@pytest.fixture
def traces(tmp_path):
    for k in (1, 2):
        _trace(tmp_path / f"run{k}.csv", 0.02 * k)
    return tmp_path


def test_resume_never_replaces_a_file_that_has_no_journal(traces):
    user = traces / "existing.csv"
    user.write_text("my,own\n1,2\n")
    with pytest.raises(RsmError, match="no journal existing.csv.jsonl beside it"):
        batch(sorted(traces.glob("run*.csv")), output=user, resume=True)
    assert user.read_text() == "my,own\n1,2\n"


def test_a_journal_is_never_deleted_without_resume_or_force(traces):
    out = traces / "responses.csv"
    files = sorted(traces.glob("run*.csv"))
    batch(files[:1], output=out)
    out.unlink()  # as after an interruption: the journal is left, the table is not
    journal = traces / "responses.csv.jsonl"
    before = journal.read_text()
    with pytest.raises(RsmError, match="holds 1 analysed trace.*--resume.*--force"):
        batch(files, output=out)
    assert journal.read_text() == before
    table = batch(files, output=out, resume=True)
    assert table.attrs["resumed"] == 1
    with pytest.warns(UserWarning, match=r"discarded the journal .*\(2 trace"):
        batch(files, output=out, force=True)


def test_an_existing_plot_is_kept_and_is_not_a_failed_analysis(traces):
    plots = traces / "plots"
    plots.mkdir()
    (plots / "1.png").write_bytes(b"user's picture")
    table = batch({"1": traces / "run1.csv", "2": traces / "run2.csv"}, plots=plots)
    assert table["error"].tolist() == ["", ""]
    assert table["zeta"].round(4).tolist() == [0.02, 0.04]  # synthetic truth
    assert "1.png exists and was kept" in table.loc[0, "warnings"]
    assert (plots / "1.png").read_bytes() == b"user's picture"
    assert (plots / "2.png").read_bytes()[:4] == b"\x89PNG"


def test_plots_drawn_by_the_plotting_process_keep_the_same_guarantees(traces):
    # a fresh interpreter runs no other thread, so the plots are drawn by a forked process
    # beside the analysis; its warnings reach the rows as the in-process ones do
    code = f"""
import pathlib
from rsm.decay import batching
used = []
def spy(todo, task, pool):
    used.append(pool)
    yield from analyse(todo, task, pool)
analyse, batching._analyse_while_plotting = batching._analyse_while_plotting, spy
folder = pathlib.Path({str(traces)!r})
(folder / "plots").mkdir()
(folder / "plots" / "1.png").write_bytes(b"user's picture")
table = batching.batch({{"1": folder / "run1.csv", "2": folder / "run2.csv",
                         "3": folder / "none.csv"}}, plots=folder / "plots")
print(len(used), table["zeta"].round(4).tolist(),
      table["warnings"].str.contains("1.png exists").tolist(),
      table["error"].str.len().gt(0).tolist())
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[0] == ("1 [0.02, 0.04, nan] [True, False, False] "
                                         "[False, False, True]")
    assert (traces / "plots" / "1.png").read_bytes() == b"user's picture"
    assert (traces / "plots" / "2.png").read_bytes()[:4] == b"\x89PNG"
    assert not (traces / "plots" / "3.png").exists()


@pytest.mark.parametrize("column", ["zeta", "error", "f_n", "path"])
def test_a_run_sheet_column_named_like_a_result_is_refused_not_overwritten(traces, column):
    sheet = pd.DataFrame({"run": [1, 2], column: [7.0, 8.0]})
    out = traces / "responses.csv"
    with pytest.raises(RsmError, match=f"'{column}' is a column the toolkit writes itself"):
        batch(sorted(traces.glob("run*.csv")), runs=sheet, match=r"run(\d+)", output=out)
    assert not out.exists() and not (traces / "responses.csv.jsonl").exists()


def test_a_run_sheet_with_a_repeated_column_is_refused(traces):
    (traces / "runs.csv").write_text("run,tau,tau\n1,2,3\n2,4,5\n")
    with pytest.raises(RsmError, match="'tau' appears 2 times"):
        batch(sorted(traces.glob("run*.csv")), runs=traces / "runs.csv", match=r"run(\d+)")


def test_an_invalid_match_regex_is_a_clean_error(traces, capsys):
    code = main(["decay", str(traces / "run1.csv"), "--match", r"run(\d+", "--no-progress"])
    assert code == 2
    assert "--match 'run(\\\\d+' is not a valid regular expression" in capsys.readouterr().err


def test_an_unknown_signal_unit_is_refused(traces, capsys):
    with pytest.raises(RsmError, match="unit 'furlong' is not one drillrsm converts"):
        read(traces / "run1.csv", unit="furlong")
    code = main(["decay", str(traces / "run1.csv"), "--unit", "furlong", "--no-progress"])
    assert code == 1  # the file's row carries the error; the batch goes on
    assert "furlong" in capsys.readouterr().err


def test_a_trace_with_a_repeated_signal_column_is_refused(tmp_path):
    p = tmp_path / "dup.csv"
    tr = synthetic(zeta=0.04, f_n=4.5, dt=0.03, duration=6.0)
    p.write_text("t,x,x\n" + "\n".join(f"{a},{b},{-b}" for a, b in zip(tr.t, tr.x)))
    with pytest.raises(RsmError, match="signal column: the column 'x' appears 2 times"):
        read(p, signal="x")


@pytest.mark.parametrize("scale", [1e300, 1e150])
def test_a_huge_amplitude_is_a_clean_error(scale):
    tr = synthetic(zeta=0.04, f_n=4.5, dt=0.01, duration=6.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # refused before any overflow
        with pytest.raises(RsmError, match="signal amplitude .* check the signal's unit"):
            analyze(dataclasses.replace(tr, x=tr.x * scale))


def test_a_large_but_finite_amplitude_still_gives_the_true_damping():
    tr = synthetic(zeta=0.04, f_n=4.5, dt=0.01, duration=6.0)
    res = analyze(dataclasses.replace(tr, x=tr.x * 1e40))
    assert res.zeta == pytest.approx(0.04, rel=1e-3)  # synthetic truth; zeta is scale-free
