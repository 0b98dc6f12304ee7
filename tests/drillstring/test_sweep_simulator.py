"""Sweeps wired to the real simulator: Dask points equal direct runs, uncertainty of the
case-study damping fit through the drill-string model, and the ``drillrsm sweep`` command."""

import numpy as np
import pandas as pd
import pytest

import rsm
from drillstring import presets, simulate
from drillstring.casestudy.design import CASE_FACTORS, case_study_design
from drillstring.casestudy.published import zeta_eq6_mm
from drillstring.config import apply_overrides
from drillstring.sweep import sweep
from drillstring.sweep.uncertainty import propagate
from rsm.cli.main import main

T_END = 0.4  # s: short runs; the checks compare runs with each other, not with a steady state


def test_points_on_a_local_cluster_equal_direct_simulations(tmp_path):
    base = presets.corrected(t_end=T_END, fluid="constant")
    res = sweep(base, grid="rpm=30,60", store=tmp_path / "s", workers=2, progress=False)
    assert (res.summary.succeeded, res.summary.failed) == (2, 0)
    for row in res.frame.itertuples():
        direct = simulate(apply_overrides(base, {"rpm": row.rpm})).metrics()
        got = res.frame.loc[row.Index, list(direct)].to_numpy(dtype=float)
        # The same configuration on another process gives the same numbers.
        assert got == pytest.approx(np.array(list(direct.values())), rel=1e-12, abs=1e-9)
    assert res.frame["worker"].nunique() >= 1 and res.frame["elapsed_s"].gt(0).all()


@pytest.fixture(scope="module")
def zeta_fits():
    runs = case_study_design().to_frame()
    truth = zeta_eq6_mm()
    rng = np.random.default_rng(11)
    return {
        sigma: rsm.fit(runs.assign(zeta=truth.predict(runs) + rng.normal(0.0, sigma, len(runs))),
                       "zeta", CASE_FACTORS, model=list(truth.terms), response_unit="%")
        for sigma in (0.5, 0.05)
    }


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
    assert (tmp_path / "r_bending_moment_j11_std_vs_rpm.png").exists()
    assert main(argv) == 0
    assert "2 points: 0 succeeded, 0 failed, 2 skipped" in capsys.readouterr().out
    frame = pd.read_parquet(store / "index.parquet")
    assert len(frame) == 2 and frame["point_id"].is_unique
    # A misspelt parameter is a one-line error naming it (exit 2).
    assert main(["sweep", "--grid", "rmp=30", "-o", str(tmp_path / "x"),
                 "--scheduler", "serial"]) == 2
    assert "'rmp'" in capsys.readouterr().err
