"""``drillrsm codegen``: every target from a model file, atomic writes, --force, --audit."""

from __future__ import annotations

import json

import pytest

import rsm
from rsm.cli.main import main
from rsm.codegen.compile import load_module

DRAG = str(rsm.datasets.path("models/drag_eq7"))


@pytest.mark.parametrize("target", ["python", "c", "modelica", "sidops", "latex"])
def test_every_target_writes_a_file(tmp_path, target, capsys):
    out = tmp_path / f"drag_model.{target}"
    assert main(["codegen", DRAG, "--target", target, "-o", str(out)]) == 0
    text = out.read_text()
    assert "0.458515" in text  # the intercept of Eq. 7 (published-models.md)
    assert f"wrote {out}" in capsys.readouterr().err


def test_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = tmp_path / "model.h"
    out.write_text("mine")
    assert main(["codegen", DRAG, "--target", "c", "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err and out.read_text() == "mine"
    assert main(["codegen", DRAG, "--target", "c", "-o", str(out), "--force"]) == 0
    assert "double F_axial(" in out.read_text()


def test_audit_report_and_domain_in_the_module(tmp_path, capsys):
    out = tmp_path / "drag_sim.py"
    argv = ["codegen", DRAG, "-o", str(out), "--audit", "--box", "dmin=0.03646",
            "--bound", "1930", "--samples", "4096", "--json"]
    assert main(argv) == 0
    err = capsys.readouterr().err
    report = json.loads(err[: err.rindex("}") + 1])
    # Reference notes (published-models.md): P <= 0 on about 0.9 % of this box.
    assert 0.006 < report["fraction_outside_transform"] < 0.012 and report["maximum"] == "inf"
    module = load_module(out)
    assert module.DOMAIN["box"]["dmin"] == (0.03646, 0.03646) and module.DOMAIN["bound"] == 1930


def test_stdout_and_bad_input(tmp_path, capsys):
    assert main(["codegen", DRAG, "--target", "sidops"]) == 0
    assert "F_axial = 1.0/(eta*eta) - 6.0;" in capsys.readouterr().out
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["codegen", str(bad), "--target", "c"]) == 2
    assert "not valid JSON" in capsys.readouterr().err
    assert main(["codegen", DRAG, "--audit", "--box", "rho=lots"]) == 2
    assert "NAME=LOW:HIGH" in capsys.readouterr().err


@pytest.mark.parametrize("file, why, suggestion", [
    ("bad-name.py", "not an ASCII identifier", "bad_name.py"),
    ("class.py", "a Python keyword", "class_.py"),
    ("numpy.py", "imports a module of that name", "numpy_.py"),
])
def test_python_module_file_must_be_importable_by_its_name(tmp_path, capsys, file, why,
                                                           suggestion):
    out = tmp_path / file
    assert main(["codegen", DRAG, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert why in err and f"name the file {suggestion}" in err and not out.exists()
    with pytest.raises(rsm.RsmError, match=f"name the file {suggestion}"):
        rsm.codegen.write_module(rsm.ResponseModel.load(DRAG), out)
    assert not out.exists()
    # The suggested name imports (other targets keep any file name).
    assert main(["codegen", DRAG, "-o", str(tmp_path / suggestion)]) == 0
    assert load_module(tmp_path / suggestion).RESPONSE["name"] == "F_axial"
    assert main(["codegen", DRAG, "--target", "c", "-o", str(tmp_path / "bad-name.h")]) == 0


def test_name_must_match_the_module_file(tmp_path, capsys):
    out = tmp_path / "drag.py"
    assert main(["codegen", DRAG, "-o", str(out), "--name", "other"]) == 2
    assert "--name 'other' differs from 'drag'" in capsys.readouterr().err and not out.exists()
    assert main(["codegen", DRAG, "-o", str(out), "--name", "drag"]) == 0
    assert load_module(out).__doc__.startswith("drag: response-surface model of F_axial")


def test_audit_alone_prints_the_audit_once_with_units(capsys):
    # issue 23: the audit went to stderr and a 300-line module (carrying it again) to stdout
    assert main(["codegen", DRAG, "--audit", "--box", "dmin=0.03646", "--bound", "1930"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and out.count("Audit of F_axial [N]") == 1 and "def predict" not in out
    # the held value says its unit, beside the fitted range: 0.036 mm in a mm model
    assert "dmin         0.03646 mm (held)   (fitted 0 .. 36.46 mm)" in out
    assert "rho          0 .. 1500 kg/m^3" in out
    assert "at dmin = 0.03646 mm, tau = 0 Pa" in out


def test_target_20sim_is_the_sidops_text(capsys):
    assert main(["codegen", DRAG, "--target", "20sim"]) == 0
    twenty = capsys.readouterr().out
    assert main(["codegen", DRAG, "--target", "sidops"]) == 0
    assert twenty == capsys.readouterr().out and "output signal: F_axial" in twenty
