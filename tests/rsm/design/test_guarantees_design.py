"""Issue 15, design stage: reserved run-sheet columns, all-or-nothing output, size and seed checks.

Each test is named after the guarantee it checks (docs/guarantees.md lists them).
"""

import json

import pandas as pd
import pytest

import rsm
from rsm import RsmError
from rsm.cli.main import main
from rsm.fileio import write_files_atomic
from rsm.limits import raised


@pytest.mark.parametrize("name", ["run_order", "std_order", "block"])
def test_a_factor_cannot_take_a_run_sheet_column_name(name):
    with pytest.raises(RsmError, match=f"'{name}' is a column the toolkit writes itself"):
        rsm.factorial([rsm.Factor(name, 0, 1), rsm.Factor("b", 0, 1)], seed=1)


def test_a_design_file_with_a_reserved_factor_name_is_refused_on_load(tmp_path):
    d = rsm.factorial([rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)], seed=3)
    csv, js = d.save(tmp_path / "runs.csv")
    data = json.loads(js.read_text())
    data["factors"][0]["name"] = "run_order"  # what an older version wrote
    js.write_text(json.dumps(data))
    with pytest.raises(RsmError, match="runs.design.json.*'run_order' is a column"):
        rsm.Design.load(csv)


def test_augment_refuses_a_run_sheet_with_a_repeated_column(tmp_path):
    d = rsm.factorial([rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)], seed=3)
    csv, _ = d.save(tmp_path / "runs.csv")
    lines = csv.read_text().splitlines()
    csv.write_text("\n".join([lines[0] + ",a", *(f"{r},9" for r in lines[1:])]) + "\n")
    code = main(["design", "optimal", "--augment", str(csv), "--model", "linear", "--runs", "6",
                 "-o", str(tmp_path / "aug.csv"), "--seed", "1"])
    assert code == 2
    assert not (tmp_path / "aug.csv").exists()


def test_a_run_sheet_and_its_design_file_are_written_all_or_nothing(tmp_path, capsys):
    (tmp_path / "some_dir").mkdir()
    code = main(["design", "ccd", "--factor", "a:0:1", "--factor", "b:0:1",
                 "-o", str(tmp_path / "some_dir"), "--force"])
    assert code == 2
    assert "is a directory" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["some_dir"]  # no lone design.json


def test_multi_file_write_restores_the_old_files_when_one_rename_fails(tmp_path, monkeypatch):
    import os

    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old a")
    b.write_text("old b")
    real = os.replace
    calls = []

    def flaky(src, dst):
        calls.append(dst)
        if len(calls) == 2:  # the second file's rename fails
            raise OSError("disk full")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", flaky)
    with pytest.raises(OSError, match="disk full"):
        write_files_atomic({a: "new a", b: "new b"}, force=True)
    monkeypatch.setattr(os, "replace", real)
    assert (a.read_text(), b.read_text()) == ("old a", "old b")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]


def test_a_negative_seed_is_a_clean_error(capsys):
    assert main(["design", "ccd", "--factor", "a:0:1", "--factor", "b:0:1", "-o", "never.csv",
                 "--seed", "-5"]) == 2
    assert "seed must be at least 0, got -5" in capsys.readouterr().err


def test_a_30_factor_factorial_is_refused_with_its_size_before_allocating():
    factors = [rsm.Factor(f"f{i}", 0, 1) for i in range(30)]
    # 2^30 = 1.07e9 runs of 30 columns; refused from the estimate, not by a MemoryError
    with pytest.raises(RsmError, match=r"1\.07e\+09 runs.*DRILLRSM_MAX_MEMORY"):
        rsm.factorial(factors)


def test_an_optimal_design_of_1e8_runs_is_refused_with_its_size():
    factors = [rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)]
    with pytest.raises(RsmError, match=r"1e\+08 runs.*memory limit"):
        rsm.optimal_design(factors, "linear", 100_000_000, seed=1)


def test_the_size_limit_can_be_raised(monkeypatch):
    factors = [rsm.Factor(f"f{i}", 0, 1) for i in range(12)]
    with raised(memory=1e3), pytest.raises(RsmError, match="memory limit of 1e\\+03"):
        rsm.factorial(factors, randomize=False)
    monkeypatch.setenv("DRILLRSM_MAX_MEMORY", "1e3")
    with pytest.raises(RsmError, match="memory limit"):
        rsm.factorial(factors, randomize=False)
    monkeypatch.setenv("DRILLRSM_MAX_MEMORY", "1e9")
    assert len(rsm.factorial(factors, randomize=False)) == 2**12


def test_a_run_sheet_reader_checks_the_sheet_against_its_design_file(tmp_path):
    d = rsm.factorial([rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)], seed=3)
    csv, _ = d.save(tmp_path / "runs.csv")
    sheet = pd.read_csv(csv)
    sheet.loc[0, "run_order"] = 99
    sheet.to_csv(csv, index=False)
    with pytest.raises(RsmError, match="run sheet was edited"):
        rsm.decay.batch({}, runs=csv)


def test_a_30_factor_central_composite_is_refused_with_its_size_before_allocating():
    factors = [rsm.Factor(f"f{i}", 0, 1) for i in range(30)]
    with pytest.raises(RsmError, match=r"two-level cube of 30 factors \(1\.07e\+09 runs\)"):
        rsm.central_composite(factors)
