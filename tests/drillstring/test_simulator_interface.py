"""The simulator's user interface: CLI argument checks, result files, plots and summaries.

Sources: issue 6 (CLI contract, saved columns in SI units) and
drillstring-reference-model.md ("spec") §10.3 (the file's plots), §13.2-2.
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from drillstring import SimulationError, SimulationResult, load_result
from drillstring.cli.simulate import parse_fluid


def test_fluid_option_names_the_bad_value():
    assert parse_fluid("rho=1200, v=1") == {"rho": 1200.0, "v": 1.0}
    with pytest.raises(argparse.ArgumentTypeError, match="'abc' is not a number; give rho in "
                                                         "kg/m\\^3, e.g. rho=1000"):
        parse_fluid("rho=abc")
    with pytest.raises(argparse.ArgumentTypeError, match="NAME one of"):
        parse_fluid("density=1000")


@pytest.fixture(scope="module")
def short_run():
    """0.05 s of the reference FixedDamping case (spec §13.1: R = 1e4 N·s/m, no fluid forces)."""
    from drillstring import presets, simulate

    return simulate(presets.reference_2022(damping=10000.0, drag=None, buoyancy=False),
                    t_end=0.05, output_rate=200)


def test_plot_writes_png_atomically_without_touching_the_backend(short_run, tmp_path):
    import matplotlib
    from matplotlib.figure import Figure

    backend = matplotlib.get_backend()
    fig = short_run.plot(["hook_load", "top_speed"], path=tmp_path / "run.png")
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    assert fig.axes[0].get_ylabel() == "hook_load [N]"
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"
    assert matplotlib.get_backend() == backend
    before = (tmp_path / "run.png").stat().st_mtime_ns
    with pytest.raises(SimulationError, match="exists; pass force=True"):
        short_run.plot(["hook_load"], path=tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_mtime_ns == before
    short_run.plot(["hook_load"], path=tmp_path / "run.png", force=True)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_output_path_is_checked_before_the_run(tmp_path, capsys):
    from rsm.cli.main import main

    # a .txt output or an existing file without --force stops before any simulation
    # (a 1000 s run would otherwise be computed and then lost)
    assert main(["simulate", "--t-end", "1000", "-o", str(tmp_path / "a.txt")]) == 2
    assert "unknown result format '.txt'" in capsys.readouterr().err
    kept = tmp_path / "run.csv"
    kept.write_text("mine\n")
    assert main(["simulate", "--t-end", "1000", "-o", str(kept)]) == 2
    assert "exists; pass force=True (CLI: --force)" in capsys.readouterr().err
    png = tmp_path / "figs" / "new.png"
    png.parent.mkdir()
    png.write_bytes(b"mine")
    assert main(["simulate", "--t-end", "1000", "-o", str(tmp_path / "new.csv"),
                 "--plot", str(png.parent)]) == 2
    assert "new.png exists" in capsys.readouterr().err
    assert kept.read_text() == "mine\n" and png.read_bytes() == b"mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figs", "run.csv"]


def test_blow_up_saves_the_partial_result(tmp_path, capsys):
    from rsm.cli.main import main
    from rsm.factors import Factor
    from rsm.model import ResponseModel

    # ζ = −300 % is an energy source (negative damping): the lateral motion grows until
    # the runaway check stops the run (issue 6: blow-ups keep the result so far)
    source = ResponseModel(factors=(Factor("dmin", 0, 40, "mm"),), response="zeta",
                           response_unit="%", terms=("Intercept", "dmin"),
                           coefficients_actual={"Intercept": -300.0, "dmin": 0.0})
    model = source.save(tmp_path / "negative.json")
    out = tmp_path / "run.parquet"
    code = main(["simulate", "--damping", str(model), "--drag", "none", "--no-buoyancy",
                 "--fluid", "rho=1000", "--t-end", "1", "--output-rate", "1000",
                 "--no-progress", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and not out.exists()
    assert "runaway" in err and "run.partial.parquet" in err
    partial = load_result(tmp_path / "run.partial.parquet")
    assert 0 < partial.t[-1] < 1.0 and partial.t.size > 2


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_units_travel_with_the_saved_table(short_run, tmp_path, suffix):
    from drillstring.result import units_path

    # issue 6: saved tables have a t column (s) and SI units per signal (outputs.py table)
    expected = {"t": "s", "hook_load": "N", "top_speed": "rad/s", "bending_moment_j13": "N·m",
                "damping_e13": "N·s/m", "dmin_e13": "m", "rho": "kg/m³", "kappa": "Pa·s^n"}
    path = short_run.save(tmp_path / f"run{suffix}")
    if suffix == ".parquet":
        schema = pq.read_schema(path)
        stored = {f.name: f.metadata[b"unit"].decode() for f in schema}
    else:
        stored = json.loads(units_path(path).read_text(encoding="utf-8"))["units"]
    assert {k: stored[k] for k in expected} == expected
    back = load_result(path)
    assert back.units == short_run.units and back.frame().attrs["units"]["wob"] == "N"
    np.testing.assert_allclose(back["hook_load"], short_run["hook_load"], rtol=1e-12)
    # the units come from the file, not from the documented table: a non-SI column survives
    odd = SimulationResult(np.array([0.0, 1.0]), pd.DataFrame({"hook_load": [1.0, 2.0]}),
                           units={"hook_load": "kN"})
    assert load_result(odd.save(tmp_path / f"odd{suffix}")).units == {"t": "s",
                                                                       "hook_load": "kN"}
    if suffix == ".csv":
        # the sidecar is a file the user has too: it is not replaced without force
        (tmp_path / "odd.csv").unlink()
        with pytest.raises(SimulationError, match="odd.units.json exists"):
            odd.save(tmp_path / "odd.csv")


def test_print_shows_a_summary(short_run, tmp_path):
    text = str(short_run)
    m = short_run.metrics()
    lines = {line.split(":")[0].split("  ")[0]: line for line in text.splitlines()}
    assert "reference-2022" in lines["Preset"] and "rosw" in lines["Preset"]
    assert "fixed R = 10000 N·s/m" in lines["Damping"]
    assert "0 to 0.05 s" in lines["Simulated"] and "11 x" in lines["Simulated"]
    steps = short_run.stats["steps"]
    assert f"{steps} ({short_run.stats['rejected']} rejected)" in lines["Steps"]
    assert "Real-time factor" in text and "x" in lines["Real-time factor"]
    # the table repeats metrics(): hook-load and WOB mean (N), contact onsets
    assert f"{m['hook_load_mean']:.6g}" in lines["Hook load"]
    assert f"{m['wob_mean']:.6g}" in lines["Weight on bit"]
    assert lines["Contact onsets"].split()[2] == f"{m['contact_count']:.0f}"
    joints = [c for c in short_run.signals if c.startswith("bending_moment_j") and
              c.count("_") == 2]
    peak = short_run.signals[joints].abs().max().max()
    assert f"{peak:.6g}" in lines["Max |bending moment|"]
    # the statistics travel in Parquet, so a loaded result prints the same block
    assert str(load_result(short_run.save(tmp_path / "run.parquet"))) == text
    # a bare result (no stats, one sample) still prints, with '?' for what is unknown
    bare = str(SimulationResult(np.zeros(1), pd.DataFrame({"hook_load": [3.0]})))
    assert "Steps:" in bare and "Steps:            ?" in bare and "Hook load" not in bare
    assert repr(short_run).startswith("SimulationResult(0–0.05 s, 11 samples")


def test_progress_shows_the_bar_and_leaves_the_same_result(short_run, capsys):
    # the bar (with its clock kept moving by a thread while a first run compiles the kernel)
    # and the status lines change nothing in the result, and leave no thread behind
    import threading

    from drillstring import presets, simulate

    res = simulate(presets.reference_2022(damping=10000.0, drag=None, buoyancy=False),
                   t_end=0.05, output_rate=200, progress=True)
    assert "simulate" in capsys.readouterr().err
    np.testing.assert_array_equal(res.signals.to_numpy(), short_run.signals.to_numpy())
    assert not [t for t in threading.enumerate() if t.name in ("status-line", "progress-tick")]
