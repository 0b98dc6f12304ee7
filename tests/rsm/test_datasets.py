"""rsm.datasets: every bundled item is listed, loads as its natural object, ships in a build."""

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import rsm
from rsm import datasets

ROOT = Path(__file__).resolve().parents[2]


def test_list_names_tables_models_and_trace_sets_once():
    names = datasets.list()
    assert names == sorted(set(names))
    assert "chemreact" in names and "montgomery_11_2" in names
    # Files inside a trace set belong to the set, not to the top-level list.
    assert not any(n.startswith("virtual_fsi/") for n in names)


def test_load_csv_gives_the_published_table():
    chem = datasets.load("chemreact")
    assert isinstance(chem, pd.DataFrame)
    # Myers, Montgomery & Anderson-Cook, RSM 3e, Table 7.6 (R rsm::ChemReact): 14 runs in 2 blocks,
    # the first run at Time 80 min, Temp 170 °F has Yield 80.5 %.
    assert len(chem) == 14
    assert chem.loc[0, ["Time", "Temp", "Yield"]].tolist() == [80, 170, 80.5]
    assert sorted(chem["Block"].unique()) == [1, 2]


def test_load_model_json_gives_a_response_model(tmp_path, monkeypatch):
    model = rsm.ResponseModel(factors=(rsm.Factor("x", 0, 1),), response="y",
                              terms=("Intercept", "x"),
                              coefficients_actual={"Intercept": 1.0, "x": 2.0})
    (tmp_path / "models").mkdir()
    model.save(tmp_path / "models" / "line.json")
    monkeypatch.setattr(datasets, "data_dir", lambda: tmp_path)
    assert datasets.list() == ["models/line"]
    loaded = datasets.load("models/line")
    assert isinstance(loaded, rsm.ResponseModel)
    assert float(loaded.predict({"x": [0.5]})[0]) == 2.0


def test_trace_set_loads_as_run_table_with_absolute_trace_paths(tmp_path, monkeypatch):
    folder = tmp_path / "lab"
    folder.mkdir()
    (folder / "a.out").write_text("x\n")
    pd.DataFrame({"run": [1], "trace": ["a.out"]}).to_csv(folder / "runs.csv", index=False)
    monkeypatch.setattr(datasets, "data_dir", lambda: tmp_path)
    assert datasets.list() == ["lab"]
    assert datasets.path("lab") == folder
    runs = datasets.load("lab")
    assert Path(runs.loc[0, "trace_path"]) == (folder / "a.out").resolve()


def test_unknown_name_lists_what_exists():
    with pytest.raises(rsm.RsmError, match="available:.*chemreact"):
        datasets.load("no-such-set")


def test_json_that_is_not_a_model_is_refused(tmp_path, monkeypatch):
    (tmp_path / "other.json").write_text('{"a": 1}')
    monkeypatch.setattr(datasets, "data_dir", lambda: tmp_path)
    with pytest.raises(rsm.RsmError, match="not a drillrsm.model/1 model file"):
        datasets.load("other")


def test_built_package_ships_and_reads_every_dataset_file(tmp_path):
    # A wheel is the zipped output of build_py (bdist_wheel runs it); the venv has no `wheel`
    # package and nothing may be downloaded, so build into a folder and import rsm from there,
    # exactly as a non-editable install would.
    lib = tmp_path / "lib"
    subprocess.run([sys.executable, "setup.py", "-q", "build_py", "--build-lib", str(lib)],
                   cwd=ROOT, check=True, capture_output=True)
    shipped = {p.relative_to(lib / "rsm" / "_datasets").as_posix()
               for p in (lib / "rsm" / "_datasets").rglob("*") if p.is_file()}
    source = {p.relative_to(ROOT / "datasets").as_posix()
              for p in (ROOT / "datasets").rglob("*") if p.is_file()}
    assert source <= shipped, sorted(source - shipped)
    probe = (
        "import rsm.datasets as d, sys; root = d.data_dir(); "
        "assert root.name == '_datasets', root; "
        "[d.load(n) for n in d.list()]; print(len(d.list()))"
    )
    out = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, check=True,
                         capture_output=True, text=True, env={"PYTHONPATH": str(lib)})
    assert int(out.stdout) == len(datasets.list())
