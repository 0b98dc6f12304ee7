"""Batch and the ``drillrsm decay`` command: join to the run sheet, bad files, resume."""

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rsm import RsmError, datasets
from rsm.cli.main import main
from rsm.decay import batch, synthetic

FIX = Path(__file__).parent / "fixtures"
ZETAS = {1: 0.02, 2: 0.05, 3: 0.1}


def _fluent(path: Path, zeta: float) -> None:
    tr = synthetic(zeta=zeta, f_n=4.5, dt=0.03, duration=8.0)
    rows = "\n".join(f"{k + 1} {x:.8e} {t:.4f}" for k, (t, x) in enumerate(zip(tr.t, tr.x)))
    path.write_text('"d-rfile"\n"Time Step" "d" etc..\n("Time Step" "d" "flow-time")\n'
                    + rows + "\n")


@pytest.fixture
def runs(tmp_path):
    """A run sheet like `drillrsm design` writes, three traces, one broken file."""
    sheet = pd.DataFrame({"std_order": [1, 2, 3, 4], "run_order": [3, 1, 2, 4],
                          "block": 1, "tau": [1.0, 5.0, 9.0, 5.0], "rho": [1000, 1100, 1200, 1300]})
    sheet.to_csv(tmp_path / "runs.csv", index=False)
    for k, z in ZETAS.items():
        _fluent(tmp_path / f"run_{k:03d}-rfile.out", z)
    shutil.copy(FIX / "fluent_steady.out", tmp_path / "run_004-rfile.out")
    return tmp_path


def test_batch_joins_run_sheet_and_keeps_going(runs):
    files = sorted(runs.glob("run_*.out"))
    table = batch(files, runs=runs / "runs.csv", match=r"run_(\d+)", run_column="std_order")
    assert list(table.columns[:8]) == ["std_order", "run_order", "block", "tau", "rho", "zeta",
                                       "zeta_percent", "f_n"]
    assert table["zeta_percent"].to_numpy() == pytest.approx(100 * table["zeta"].to_numpy(),
                                                             nan_ok=True)
    ok = table[table["error"] == ""]
    assert dict(zip(ok["std_order"].astype(int), ok["zeta"], strict=True)) == pytest.approx(ZETAS)
    bad = table[table["std_order"] == "4"].iloc[0]
    assert "steady report file" in bad["error"] and np.isnan(bad["zeta"])
    assert table.loc[table["std_order"] == "1", "tau"].item() == 1.0


def test_run_without_trace_and_trace_without_run(runs):
    (runs / "run_004-rfile.out").unlink()
    _fluent(runs / "run_009-rfile.out", 0.03)
    table = batch(sorted(runs.glob("run_*.out")), runs=runs / "runs.csv", match=r"run_(\d+)",
                  run_column="std_order")
    errors = dict(zip(table["std_order"], table["error"], strict=True))
    assert errors["4"] == "no trace file for this run"
    assert "not in the run sheet" in errors["9"]


def test_resume_skips_journalled_traces(runs, monkeypatch):
    out = runs / "responses.csv"
    files = sorted(runs.glob("run_00[12]*.out"))
    batch(files, output=out, match=r"run_(\d+)")
    journal = out.with_suffix(".csv.jsonl")
    assert len(journal.read_text().splitlines()) == 2
    with pytest.raises(RsmError, match="exists; pass force"):
        batch(files, output=out, match=r"run_(\d+)")
    import rsm.decay.batching as b

    seen = []
    real = b._one
    monkeypatch.setattr(b, "_one", lambda rid, *a: seen.append(rid) or real(rid, *a))
    table = batch(sorted(runs.glob("run_00[123]*.out")), output=out, match=r"run_(\d+)",
                  resume=True)
    assert seen == ["3"]  # runs 1 and 2 came from the journal
    assert list(table["run"]) == ["1", "2", "3"]
    assert table["zeta"].tolist() == pytest.approx([0.02, 0.05, 0.1])


def test_cli_writes_responses_and_fails_on_bad_file(runs, capsys):
    out = runs / "responses.csv"
    rc = main(["decay", str(runs / "run_*.out"), "--runs", str(runs / "runs.csv"), "--match",
               r"run_(\d+)", "--run-column", "std_order", "-o", str(out), "--plots",
               str(runs / "plots"), "--no-progress"])
    assert rc == 1  # run 4 is a steady file
    err = capsys.readouterr().err
    assert "run 4" in err and "steady" in err
    table = pd.read_csv(out)
    assert table.loc[table["std_order"] == 2, "zeta"].item() == pytest.approx(0.05, rel=1e-4)
    assert sorted(p.name for p in (runs / "plots").iterdir()) == ["1.png", "2.png", "3.png"]


def test_cli_json_and_exit_zero(runs, capsys):
    rc = main(["decay", str(runs / "run_001-rfile.out"), "--json", "--method", "logdec"])
    assert rc == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows[0]["run"] == "run_001-rfile" and rows[0]["method"] == "logdec"
    assert rows[0]["zeta"] == pytest.approx(0.02, rel=0.03)


def test_parallel_jobs_match_serial(runs):
    files = sorted(runs.glob("run_00[123]*.out"))
    serial = batch(files, match=r"run_(\d+)")
    parallel = batch(files, match=r"run_(\d+)", jobs=2)
    assert parallel["zeta"].tolist() == pytest.approx(serial["zeta"].tolist(), rel=1e-12)


def test_bundled_virtual_fsi_set_recovers_generator_truth():
    # The case study's own traces: Fluent report files at the paper's 0.03 s step, 3 s,
    # ζ 2–28 % from the published Eq. 6 (datasets/virtual_fsi/README.md, truth.csv).
    folder = datasets.path("virtual_fsi")
    table = batch(sorted(folder.glob("run*-rfile.out")), runs=folder / "runs.csv",
                  match=r"run(\d+)-rfile")
    truth = pd.read_csv(folder / "truth.csv")
    assert table["run"].tolist() == truth["run"].astype(str).tolist()  # run-sheet order
    assert (table["error"] == "").all()
    assert table["zeta"].to_numpy() == pytest.approx(truth["zeta_percent"] / 100, rel=0.02)
    assert table["f_n"].to_numpy() == pytest.approx(truth["f_n_hz"], rel=0.005)
    assert list(table.columns[:9]) == ["run", "std_order", "block", "dmin", "tau", "kappa",
                                       "rho", "v", "trace"]


def test_integer_run_sheet_columns_stay_integers(runs):
    _fluent(runs / "run_009-rfile.out", 0.03)  # a trace without a run adds an empty row
    for files in (sorted(runs.glob("run_00[1-4]*.out")), sorted(runs.glob("run_*.out"))):
        table = batch(files, runs=runs / "runs.csv", match=r"run_(\d+)", run_column="std_order")
        assert table["run_order"].head(4).tolist() == [3, 1, 2, 4]
        first = table.to_csv(index=False).splitlines()[1].split(",")
        assert first[:5] == ["1", "3", "1", "1.0", "1000"]  # std, run, block, tau, rho


def test_resume_reanalyses_when_options_or_file_change(runs, capsys):
    # Issue 4: a journalled row is reused only for the same file (size, mtime) and options.
    out = runs / "responses.csv"
    files = [str(runs / "run_001-rfile.out"), str(runs / "run_002-rfile.out")]
    assert main(["decay", *files, "-o", str(out), "--no-progress"]) == 0
    assert set(pd.read_csv(out)["method"]) != {"logdec"}
    capsys.readouterr()
    assert main(["decay", *files, "-o", str(out), "--resume", "--method", "logdec",
                 "--no-progress"]) == 0
    assert "2 re-analysed: options or file changed" in capsys.readouterr().err
    table = pd.read_csv(out)
    assert set(table["method"]) == {"logdec"}
    # Same options again: both rows come from the journal.
    again = batch(files, output=out, method="logdec", resume=True)
    assert again.attrs == {"resumed": 2, "reanalysed": 0}
    # A rewritten file (ζ 0.02 → 0.08) is analysed again; the other is not.
    _fluent(runs / "run_001-rfile.out", 0.08)
    changed = batch(files, output=out, method="logdec", resume=True)
    assert changed.attrs == {"resumed": 1, "reanalysed": 1}
    # Truth from the generator: synthetic(zeta=0.08) (logdec within 3 %, issue 4).
    assert changed["zeta"].tolist() == pytest.approx([0.08, 0.05], rel=0.03)
    window = batch(files, output=out, method="logdec", resume=True,
                   analyze_options={"n_peaks": 5})
    assert window.attrs == {"resumed": 0, "reanalysed": 2}


def test_saved_plot_is_a_bare_figure_written_once(tmp_path):
    from rsm.decay import analyze, plot

    res = analyze(synthetic(zeta=0.05, f_n=4.5, dt=0.01, duration=4.0))
    fig = plot(res, save=tmp_path / "a.png")
    assert fig.canvas.manager is None  # no pyplot figure, the user's backend is untouched
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(RsmError, match="exists"):
        plot(res, save=tmp_path / "a.png")


def test_a_subset_of_traces_is_not_reported_as_failures(tmp_path, capsys):
    # issue 23: decaying 9 of the 78 bundled traces reported "78 rows, 69 failed" and exit 1
    bundled = datasets.path("virtual_fsi")
    traces = [str(bundled / f"run00{i}-rfile.out") for i in (1, 2, 3)]
    out = tmp_path / "responses.csv"
    assert main(["decay", *traces, "--runs", str(bundled / "runs.csv"), "--match",
                 r"run(\d+)", "-o", str(out), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert ("78 rows, 3 trace(s) analysed, 0 failed, 75 run-sheet row(s) without a trace "
            "(4, 5, 6, 7, 8, ...)") in err
    assert "no trace file" not in err  # one summary line, not 75 error lines
    table = pd.read_csv(out)
    assert table["zeta"].notna().sum() == 3
