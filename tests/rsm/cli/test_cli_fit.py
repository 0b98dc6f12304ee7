"""``drillrsm fit`` end to end: text and --json output, model file, report, design input,
and one-line errors (exit 2) for bad input."""

import json

import numpy as np
import pandas as pd
import pytest

import rsm
from rsm.cli.main import main

CHEM = str(rsm.datasets.path("chemreact"))
FACTORS = ["--factor", "Time:80:90:min", "--factor", "Temp:170:180:degF"]


def test_text_output_model_file_and_report(tmp_path, capsys):
    out, rep = tmp_path / "m.json", tmp_path / "r.html"
    code = main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block",
                 "-o", str(out), "--report", str(rep)])
    assert code == 0
    text = capsys.readouterr().out
    assert "Lack of Fit" in text and "Fit Statistics" in text
    loaded = rsm.load_model(out)
    # MMA-C Table 7.6 / R rsm: residual SS of the blocked quadratic
    assert loaded.anova.loc["Residual", "SS"] == pytest.approx(0.18640455, abs=5e-9)
    assert rep.read_text().startswith("<!DOCTYPE html>")
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "-o", str(out)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err


def test_json_output(tmp_path, capsys):
    code = main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block",
                 "--select", "backward", "--alpha-out", "0.1", "-o", str(tmp_path / "m.json"),
                 "--json"])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    anova = {row["source"]: row for row in doc["anova"]}
    assert "Time*Temp" not in anova  # p 0.1694 > 0.1 (R rsm), removed by backward elimination
    assert doc["steps"][0]["term"] == "Time*Temp"
    assert set(doc["fit_statistics"]) >= {"std_dev", "mean", "cv_percent", "r2", "adj_r2",
                                          "pred_r2", "press", "adeq_precision"}
    coded = {row["term"]: row["coef"] for row in doc["coefficients"]["coded"]}
    assert coded["Time"] == pytest.approx(0.932541, abs=5e-7)  # orthogonal to Time*Temp
    assert doc["coefficients"]["actual"]["Intercept"]


def test_pred_r2_base_option(tmp_path, capsys):
    docs = {}
    for base in ("model", "total"):
        assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block", "--json",
                     "--pred-r2-base", base, "-o", str(tmp_path / f"{base}.json")]) == 0
        docs[base] = json.loads(capsys.readouterr().out)
    press = docs["model"]["fit_statistics"]["press"]
    anova = {row["source"]: row for row in docs["model"]["anova"]}
    # rsm-definitions.md: Pred R² = 1 − PRESS/(SS_model + SS_res); older: over the corrected total
    assert docs["model"]["fit_statistics"]["pred_r2"] == pytest.approx(
        1 - press / (anova["Model"]["SS"] + anova["Residual"]["SS"]), rel=1e-12)
    assert docs["total"]["fit_statistics"]["pred_r2"] == pytest.approx(
        1 - press / anova["Cor Total"]["SS"], rel=1e-12)


def test_design_file_and_transform(tmp_path, capsys):
    f = [rsm.Factor("A", 0, 10, "Pa"), rsm.Factor("B", 1, 3, "m/s")]
    design = rsm.central_composite(f, seed=1)
    runs = design.to_frame(coded=False)
    x = rsm.factors.to_coded(f, runs[["A", "B"]].to_numpy())
    p = 0.4 - 0.05 * x[:, 0] + 0.03 * x[:, 1] + 0.01 * x[:, 0] ** 2
    runs["F"] = 1 / (p + np.random.default_rng(0).normal(0, 1e-3, len(p))) ** 2 - 6
    design.save(tmp_path / "runs.csv")
    runs.to_csv(tmp_path / "data.csv", index=False)
    code = main(["fit", str(tmp_path / "data.csv"), "--response", "F", "--design",
                 str(tmp_path / "runs.design.json"), "--transform", "inverse-sqrt", "--k", "6",
                 "-o", str(tmp_path / "m.json")])
    assert code == 0
    assert "1/sqrt(F + 6) =" in capsys.readouterr().out
    model = rsm.ResponseModel.load(tmp_path / "m.json")
    assert model.transform == rsm.Transform("inverse-sqrt", k=6.0)
    assert [fa.unit for fa in model.factors] == ["Pa", "m/s"]


@pytest.mark.parametrize("extra,message", [
    (["--response", "Yeld"], "response column 'Yeld' is not in the data"),
    (["--response", "Yield", "--model", "Time,Tmp"], "'Tmp' is not a factor"),
    (["--response", "Yield", "--transform", "ln", "--k", "-100"], "choose a constant k"),
])
def test_bad_input_is_a_one_line_error(tmp_path, capsys, extra, message):
    code = main(["fit", CHEM, *FACTORS, *extra, "-o", str(tmp_path / "m.json")])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_non_numeric_cell_names_row(tmp_path, capsys):
    data = pd.read_csv(CHEM)
    data["Temp"] = data["Temp"].astype(object)
    data.loc[4, "Temp"] = "hot"
    data.to_csv(tmp_path / "bad.csv", index=False)
    code = main(["fit", str(tmp_path / "bad.csv"), "--response", "Yield", *FACTORS,
                 "-o", str(tmp_path / "m.json")])
    assert code == 2
    assert "factor column 'Temp': data row 5 is not a finite number ('hot')" in \
        capsys.readouterr().err


def test_without_output_prints_the_anova_and_writes_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block"]) == 0
    captured = capsys.readouterr()
    assert "ANOVA (Type III partial sum of squares)" in captured.out
    assert "written" not in captured.out and "--response-unit" not in captured.err
    assert list(tmp_path.iterdir()) == []


def test_r_style_model_string_is_the_same_fit_in_the_cli_and_the_api(capsys):
    # One term algebra: "A,B,A:B" (R), "A+B+A*B" and a list give the same model everywhere.
    factors = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]
    data = pd.read_csv(CHEM)
    api = rsm.fit(data, "Yield", factors, model="Time, Temp, Time:Temp", block="Block")
    listed = rsm.fit(data, "Yield", factors, model=["Time", "Temp", "Time*Temp"], block="Block")
    plus = rsm.fit(data, "Yield", factors, model="Time + Temp + Time*Temp", block="Block")
    assert api.terms == listed.terms == plus.terms == ["Intercept", "Time", "Temp", "Time*Temp"]
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block", "--json",
                 "--model", "Time,Temp,Time:Temp"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["terms"] == api.terms
    coded = {row["term"]: row["coef"] for row in doc["coefficients"]["coded"]}
    assert coded["Time*Temp"] == pytest.approx(0.125, abs=1e-12)  # R rsm ChemReact x1:x2


def test_box_cox_option_prints_the_analysis_of_the_fitted_model(capsys):
    data = pd.read_csv(CHEM)
    factors = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]
    expected = rsm.box_cox(data, "Yield", factors, model="quadratic", block="Block")
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block",
                 "--box-cox", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["box_cox"]["optimum"] == pytest.approx(expected.optimum, rel=1e-9)
    assert doc["box_cox"]["ci"] == pytest.approx(list(expected.ci), rel=1e-9)
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--box-cox"]) == 0
    assert "Box-Cox (k = 0): best lambda" in capsys.readouterr().out


def test_post_analyses_are_printed_and_reported(tmp_path, capsys):
    rep = tmp_path / "r.html"
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--block", "Block",
                 "--at", "Time=85,Temp=175", "--confirm-at", "Time=86.9,Temp=176.7",
                 "--observed", "82.4,81.9,82.6", "--goal", "Yield:maximize",
                 "--report", str(rep)]) == 0
    out = capsys.readouterr().out
    assert "Point prediction of Yield" in out and "Confirmation at Time = 86.9 min" in out
    assert "Data mean 82.3 is inside the 95% PI" in out and "Selected" in out
    # the centre, blocks averaged: R rsm Intercept 84.095427 + Block2 −4.457530 / 2 = 81.866662
    assert "81.8667" in out
    doc = rep.read_text()
    for head in ("Canonical analysis", "Point prediction", "Confirmation", "Optimization"):
        assert f"<h2>{head}</h2>" in doc
    assert main(["fit", CHEM, "--response", "Yield", *FACTORS, "--observed", "1,2"]) == 2
    assert "add --confirm-at" in capsys.readouterr().err
