"""Sweeps wired to the real simulator: Dask points equal direct runs, uncertainty of the
case-study damping fit through the drill-string model, and the ``drillrsm sweep`` command."""

import numpy as np
import pandas as pd
import pytest
from sweep_physics import eq6_refits

from drillstring import presets, simulate
from drillstring.config import apply_overrides
from drillstring.result import STARTUP_S
from drillstring.sweeps import sweep
from drillstring.sweeps.uncertainty import propagate
from rsm.cli.main import main

#: s: short runs (the checks compare runs with each other, not with a steady state) that
#: still reach past the 0.5 s start-up the sweep's metrics leave out
T_END = 0.6


def test_points_on_a_local_cluster_equal_direct_simulations(tmp_path):
    base = presets.corrected(t_end=T_END, fluid="constant")
    res = sweep(base, grid="rpm=30,60", store=tmp_path / "s", workers=2, progress=False)
    assert (res.summary.succeeded, res.summary.failed) == (2, 0)
    for row in res.frame.itertuples():
        direct = simulate(apply_overrides(base, {"rpm": row.rpm})).metrics(after=STARTUP_S)
        got = res.frame.loc[row.Index, list(direct)].to_numpy(dtype=float)
        # The same configuration on another process gives the same numbers.
        assert got == pytest.approx(np.array(list(direct.values())), rel=1e-12, abs=1e-9)
    assert res.frame["worker"].nunique() >= 1 and res.frame["elapsed_s"].gt(0).all()


@pytest.fixture(scope="module")
def zeta_fits():
    return eq6_refits((0.5, 0.05), seed=11)


def test_case_study_uncertainty_through_the_simulator_shrinks_with_the_noise(zeta_fits,
                                                                              tmp_path):
    widths = {}
    for sigma, fit in zeta_fits.items():
        base = presets.corrected(t_end=T_END, damping=fit.model, drag=None, fluid="constant")
        res = propagate(base, {"models.damping_model": fit}, 4, store=tmp_path / f"s{sigma}",
                        seed=3, scheduler="serial", progress=False)
        assert res.sweep.summary.succeeded == 4
        widths[sigma] = res.intervals().set_index("metric")["width"]
    metric = "bending_moment_j11_std"
    assert widths[0.5][metric] > 0
    # Ten times less noise in the fit, a far narrower interval of the simulated metric
    # (the coefficient covariance scales with σ²).
    assert widths[0.05][metric] < 0.5 * widths[0.5][metric]


def test_drillrsm_sweep_command_runs_resumes_and_reports(tmp_path, capsys):
    store = tmp_path / "store"
    argv = ["sweep", "--preset", "corrected", "--grid", "rpm=30,60", "--set", f"t_end={T_END}",
            "--set", "rho=1200", "-o", str(store), "--scheduler", "serial", "--no-progress"]
    assert main([*argv, "--report", str(tmp_path / "r.html")]) == 0
    out = capsys.readouterr().out
    assert "2 points: 2 succeeded, 0 failed, 0 skipped" in out
    assert (tmp_path / "r_figures" / "bending_moment_std_vs_rpm.png").exists()
    assert main(argv) == 0
    assert "2 points: 0 succeeded, 0 failed, 2 skipped" in capsys.readouterr().out
    frame = pd.read_parquet(store / "index.parquet")
    assert len(frame) == 2 and frame["point_id"].is_unique
    # A misspelt parameter is a one-line error naming it (exit 2).
    assert main(["sweep", "--grid", "rmp=30", "-o", str(tmp_path / "x"),
                 "--scheduler", "serial"]) == 2
    assert "'rmp'" in capsys.readouterr().err


def test_drillrsm_sweep_spec_file_with_uncertainty(zeta_fits, tmp_path, capsys):
    model = zeta_fits[0.5].save(tmp_path / "zeta_fit.json")
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'preset = "corrected"\nt_end = {T_END}\n'
        "[base]\nrho = 1200\n"
        "[grid]\nrpm = [60]\n"
        f"[uncertainty]\nn = 3\nseed = 4\ndamping = '{model.name}'\n"
        '[run]\nscheduler = "serial"\n', encoding="utf-8")
    assert main(["sweep", str(spec), "-o", str(tmp_path / "store"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "3 points: 3 succeeded, 0 failed, 0 skipped" in out
    assert "bending_moment_j11_std" in out and "width" in out
    frame = pd.read_parquet(tmp_path / "store" / "index.parquet")
    assert sorted(frame["params"]) == sorted(
        f'{{"rpm":60,"sample":{i}}}' for i in range(3))
    # Without a model to sample there is nothing to propagate: a one-line error.
    assert main(["sweep", "--draws", "3", "--grid", "rpm=60", "-o",
                 str(tmp_path / "other"), "--scheduler", "serial"]) == 2
    assert "--draws needs a fitted model" in capsys.readouterr().err
