"""Design object: run sheet frame, reproducible randomisation, save/load round trip."""

import json
import tempfile
from pathlib import Path

import hypothesis.strategies as st
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings

import rsm

FIVE = [rsm.Factor.parse(s) for s in (
    "dmin:0:36.5:mm", "tau:0:10:Pa", "kappa:0:2:Pa.s^n", "rho:800:1500:kg/m^3", "v:0:1.5:m/s")]


def test_frame_columns_and_units():
    d = rsm.central_composite(FIVE, face="faced", seed=2022)
    frame = d.to_frame()
    assert list(frame.columns) == ["std_order", "run_order", "block", *d.names]
    assert frame["run_order"].tolist() == list(range(1, 49))  # the sheet is in run order
    assert sorted(frame["std_order"]) == list(range(1, 49))
    coded = d.to_frame(coded=True)
    np.testing.assert_allclose(
        rsm.Factor("dmin", 0, 36.5).to_actual(coded["dmin"].to_numpy()), frame["dmin"]
    )
    assert set(coded["tau"]) == {-1.0, 0.0, 1.0}


def test_seed_reproduces_the_run_order_and_none_records_one():
    a = rsm.box_behnken(FIVE[:3], seed=7)
    assert a.run_order.tolist() == rsm.box_behnken(FIVE[:3], seed=7).run_order.tolist()
    b = rsm.box_behnken(FIVE[:3])
    assert b.seed is not None
    assert np.array_equal(rsm.box_behnken(FIVE[:3], seed=b.seed).run_order, b.run_order)
    c = rsm.box_behnken(FIVE[:3], randomize=False)
    assert c.seed is None and c.run_order.tolist() == list(range(1, 16))


@pytest.mark.parametrize("make", [
    lambda: rsm.central_composite(FIVE, fraction="V", seed=1),
    lambda: rsm.central_composite(FIVE[:2], blocks=True, alpha="orthogonal-blocks", seed=2),
    lambda: rsm.box_behnken(FIVE[:4], blocks=True, seed=3),
    lambda: rsm.factorial(FIVE[:4], fraction="IV", center=2, seed=4),
    lambda: rsm.optimal_design(FIVE[:2], "quadratic", 8, seed=5),
])
def test_save_load_round_trip_is_identical(tmp_path, make):
    d = make()
    csv, meta = d.save(tmp_path / "runs.csv")
    assert meta.name == "runs.design.json"
    loaded = rsm.Design.load(csv)
    assert loaded == d
    assert rsm.Design.load(meta) == d
    assert np.array_equal(loaded.coded, d.coded) and loaded.alpha == d.alpha


def test_design_json_records_what_the_issue_lists(tmp_path):
    d = rsm.central_composite(FIVE, fraction="V", seed=2022)
    d.save(tmp_path / "runs.csv")
    meta = json.loads((tmp_path / "runs.design.json").read_text())
    assert meta["factors"][3] == {"name": "rho", "low": 800.0, "high": 1500.0,
                                  "unit": "kg/m^3"}
    assert meta["kind"] == "central-composite" and meta["alpha"] == 2.0
    assert meta["generators"] == "v=dmin*tau*kappa*rho" and meta["center_points"] == [6]
    assert meta["seed"] == 2022 and meta["version"] == rsm.__version__
    sheet = pd.read_csv(tmp_path / "runs.csv")
    assert list(sheet.columns) == ["std_order", "run_order", "block", *d.names]
    assert sheet["rho"].max() == pytest.approx(1150 + 2 * 350)


def test_save_refuses_to_overwrite_without_force(tmp_path):
    d = rsm.box_behnken(FIVE[:3], seed=1)
    d.save(tmp_path / "runs.csv")
    with pytest.raises(rsm.RsmError, match="exists; pass force=True"):
        rsm.box_behnken(FIVE[:3], seed=2).save(tmp_path / "runs.csv")
    assert rsm.Design.load(tmp_path / "runs.csv") == d
    other = rsm.box_behnken(FIVE[:3], seed=2)
    other.save(tmp_path / "runs.csv", force=True)
    assert rsm.Design.load(tmp_path / "runs.csv") == other


def test_edited_sheet_and_missing_json_are_caught(tmp_path):
    d = rsm.box_behnken(FIVE[:3], seed=1)
    csv, meta = d.save(tmp_path / "runs.csv")
    sheet = pd.read_csv(csv).sort_values("std_order")
    sheet.to_csv(csv, index=False)
    assert rsm.Design.load(csv) == d  # re-sorted rows still match by std_order
    sheet.loc[sheet.index[2], "tau"] = 99.0
    sheet.to_csv(csv, index=False)
    with pytest.raises(rsm.RsmError, match=r"line 4 \(std_order 3\), column 'tau'"):
        rsm.Design.load(csv)
    meta.unlink()
    with pytest.raises(rsm.RsmError, match="not found"):
        rsm.Design.load(csv)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.pop("kind"), "design file lacks the key 'kind'"),
    (lambda d: d.update(format="drillrsm.model/1"), "not a design file: format is"),
    (lambda d: d.update(run_order=[1] * 15), "run_order must be a permutation"),
    (lambda d: d.update(coded="x"), "malformed design file"),
])
def test_design_file_errors_name_the_json_path(tmp_path, edit, message):
    csv, meta = rsm.box_behnken(FIVE[:3], seed=1).save(tmp_path / "runs.csv")
    d = json.loads(meta.read_text())
    edit(d)
    meta.write_text(json.dumps(d))
    for file in (csv, meta):
        with pytest.raises(rsm.RsmError) as exc:
            rsm.Design.load(file)
        assert str(exc.value).startswith(f"{meta}: {message}")


def test_unreadable_json_and_sheet_name_their_path(tmp_path):
    csv, meta = rsm.box_behnken(FIVE[:3], seed=1).save(tmp_path / "runs.csv")
    text = meta.read_text()
    meta.write_text("[1, 2]")
    with pytest.raises(rsm.RsmError, match=r"runs\.design\.json: a design file holds a JSON "
                       "object, got list"):
        rsm.Design.load(csv)
    meta.write_text(text[:-20])
    with pytest.raises(rsm.RsmError, match=r"runs\.design\.json: not valid JSON \(line"):
        rsm.Design.load(csv)
    meta.write_text(text)
    csv.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(rsm.RsmError, match=r"runs\.csv: cannot read the run sheet"):
        rsm.Design.load(csv)
    sheet = rsm.Design.from_dict(json.loads(text)).to_frame().astype({"tau": object})
    sheet.loc[0, "tau"] = "x"
    sheet.to_csv(csv, index=False)
    with pytest.raises(rsm.RsmError, match=r"runs\.csv: line 2 \(std_order \d+\), column 'tau' "
                       "is 'x' but the design says"):
        rsm.Design.load(csv)


def test_design_rejects_inconsistent_parts():
    with pytest.raises(rsm.RsmError, match="permutation"):
        rsm.Design(factors=tuple(FIVE[:1]), coded=[[0.0], [1.0]], block=[1, 1],
                   run_order=[1, 1], kind="factorial")
    with pytest.raises(rsm.RsmError, match="shape"):
        rsm.Design(factors=tuple(FIVE[:2]), coded=[[0.0], [1.0]], block=[1, 1],
                   run_order=[1, 2], kind="factorial")


@settings(max_examples=15, deadline=None)
@given(
    lows=st.lists(st.floats(-1e4, 1e4, allow_nan=False), min_size=3, max_size=3),
    spans=st.lists(st.floats(1e-3, 1e4), min_size=3, max_size=3),
    seed=st.integers(0, 2**32 - 1),
    kind=st.sampled_from(["bbd", "ccd", "factorial"]),
)
def test_any_design_round_trips_through_its_files(lows, spans, seed, kind):
    fs = [rsm.Factor(f"x{i}", lo, lo + s, "u") for i, (lo, s) in enumerate(zip(lows, spans))]
    make = {"bbd": rsm.box_behnken, "ccd": rsm.central_composite, "factorial": rsm.factorial}
    d = make[kind](fs, seed=seed)
    with tempfile.TemporaryDirectory() as tmp:
        d.save(Path(tmp) / "runs.csv")
        assert rsm.Design.load(Path(tmp) / "runs.csv") == d
