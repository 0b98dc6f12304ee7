"""``drillrsm design``: the README tour's command, every kind, --help, errors, no overwrite."""

import re
import shlex
from pathlib import Path

import pandas as pd
import pytest

import rsm
from rsm.cli.main import build_parser, main

ROOT = Path(__file__).resolve().parents[3]
FACTORS = ["--factor", "dmin:0:36.5:mm", "--factor", "tau:0:10:Pa", "--factor",
           "kappa:0:2:Pa.s^n", "--factor", "rho:800:1500:kg/m^3", "--factor", "v:0:1.5:m/s"]


def readme_tour_design_command(output: Path) -> list[str]:
    """The README tour's ``drillrsm design ccd`` command (continuation lines joined), with its
    ``-o`` pointed at ``output``."""
    text = (ROOT / "README.md").read_text(encoding="utf-8").replace("\\\n", " ")
    line = re.search(r"^drillrsm (design ccd .*)$", text, flags=re.MULTILINE).group(1)
    argv = shlex.split(line)
    argv[argv.index("-o") + 1] = str(output)
    return argv


def test_readme_tour_design_writes_the_48_run_face_centred_ccd(tmp_path, capsys):
    argv = readme_tour_design_command(tmp_path / "runs.csv")
    assert main(argv) == 0
    out = capsys.readouterr().out
    # 5 factors, face-centred: 2^5 cube + 2*5 axial runs (Montgomery, Design and Analysis of
    # Experiments, 8th ed., §11.4.2) + the 6 default centre points = 48, the paper's design.
    assert "kind: central-composite" in out and "runs: 48" in out and "alpha: 1" in out
    assert f"run sheet: {tmp_path / 'runs.csv'}" in out
    sheet = pd.read_csv(tmp_path / "runs.csv")
    assert len(sheet) == 48 and list(sheet.columns[3:]) == ["dmin", "tau", "kappa", "rho", "v"]
    d = rsm.Design.load(tmp_path / "runs.csv")
    assert d.seed == 2022 and d.factors[3].unit == "kg/m^3"
    # The tour command has no --force, so running it again refuses to overwrite.
    assert main(argv) == 2
    assert "exists" in capsys.readouterr().err


def test_refuses_to_overwrite_without_force(tmp_path, capsys):
    out = str(tmp_path / "runs.csv")
    assert main(["design", "bbd", *FACTORS[:6], "--seed", "1", "-o", out]) == 0
    assert main(["design", "bbd", *FACTORS[:6], "--seed", "2", "-o", out]) == 2
    assert "exists" in capsys.readouterr().err
    assert rsm.Design.load(out).seed == 1


def test_each_kind(tmp_path, capsys):
    o = str(tmp_path / "a.csv")
    assert main(["design", "ccd", *FACTORS, "--fraction", "V", "--center", "4", "-o", o]) == 0
    assert "alpha: 2 (rotatable)" in capsys.readouterr().out
    assert len(pd.read_csv(o)) == 16 + 10 + 4
    f = str(tmp_path / "f.csv")
    assert main(["design", "factorial", *FACTORS, "--fraction", "V", "--no-randomize",
                 "-o", f]) == 0
    out = capsys.readouterr().out
    assert "resolution 5" in out
    # 2^(5-1) with v = dmin*tau*kappa*rho (I = dmin*tau*kappa*rho*v): each main effect is aliased
    # with a four-factor interaction and each 2FI with a three-factor one (Montgomery, Design and
    # Analysis of Experiments, 8th ed., §8.2).
    assert "aliases (main effects and two-factor interactions):" in out
    assert "  dmin = tau*kappa*rho*v" in out and "  dmin*tau = kappa*rho*v" in out
    assert pd.read_csv(f)["run_order"].tolist() == list(range(1, 17))
    b = str(tmp_path / "b.csv")
    assert main(["design", "bbd", *FACTORS[:8], "--blocks", "-o", b]) == 0
    assert rsm.Design.load(b).n_blocks == 3


def test_optimal_augments_a_saved_design_and_evaluates(tmp_path, capsys):
    base = str(tmp_path / "fcd.csv")
    assert main(["design", "ccd", *FACTORS[:6], "--face", "faced", "--seed", "1", "-o",
                 base]) == 0
    aug = str(tmp_path / "aug.csv")
    assert main(["design", "optimal", "--augment", base, "--model", "cubic", "--runs", "30",
                 "--seed", "2", "--evaluate", "cubic", "-o", aug]) == 0
    out = capsys.readouterr().out
    assert "Aliased terms: none" in out and "runs: 30 in 2 block(s)" in out
    terms = str(tmp_path / "t.csv")
    assert main(["design", "optimal", *FACTORS[:4], "--model", "dmin,tau,dmin*tau,tau^2",
                 "--runs", "6", "--criterion", "I", "-o", terms]) == 0
    assert rsm.Design.load(terms).info["criterion"] == "I"


@pytest.mark.parametrize(
    "args, message",
    [
        (["bbd", "--factor", "a:0:1", "--factor", "b:0:1"], "3 to 7 factors"),
        (["ccd", "--factor", "a:1:0", "--factor", "b:0:1"], "must be below high"),
        (["ccd", "--factor", "a:0:1", "--factor", "a:0:1"], "duplicate factor names"),
        (["ccd", "--factor", "a:0:1", "--factor", "b:0:1", "--alpha", "big"], "unknown alpha"),
        (["optimal", "--factor", "a:0:1", "--model", "cubic", "--runs", "3"], "at least 4"),
        (["optimal", "--model", "linear", "--runs", "3"], "give the factors"),
    ],
)
def test_bad_input_is_a_one_line_error(tmp_path, capsys, args, message):
    assert main(["design", *args, "-o", str(tmp_path / "x.csv")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.startswith("drillrsm design: error:")
    assert not (tmp_path / "x.csv").exists()


def _subparser(parser, name):
    (choices,) = [a.choices for a in parser._actions if getattr(a, "choices", None)
                  and isinstance(a.choices, dict)]
    return choices[name]


@pytest.mark.parametrize("kind", ["bbd", "ccd", "factorial", "optimal"])
def test_help_documents_every_option(kind, capsys):
    parser = _subparser(_subparser(build_parser(), "design"), kind)
    undocumented = [a.option_strings for a in parser._actions if not a.help]
    assert undocumented == []
    with pytest.raises(SystemExit) as exc:
        main(["design", kind, "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    for option in ("--factor", "--output", "--force", "--seed", "--no-randomize"):
        assert option in text
    assert ("--augment" in text) == (kind == "optimal")
    defaults = {"factorial": ["levels per factor (full factorial; default 2)",
                              "centre points (default 0)"],
                "optimal": ["(default D)"]}
    for phrase in defaults.get(kind, []):
        assert phrase in " ".join(text.split())
