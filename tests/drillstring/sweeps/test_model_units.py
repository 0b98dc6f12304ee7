"""A model's declared factor units are honoured at every entry point (issue 19, reproducer 2).

`drillrsm simulate --damping zeta_model.json --rpm 50` and the tour's uncertainty sweep fed a
model fitted with d_min in mm with d_min in metres (the reference preset's
``model_units = "metres"``, the 20-sim file's slip, applied to every model). Now the slip
belongs to the published Eq. 6/7 alone: the same physics fitted in mm and in m gives the same
runs, through simulate (Python and CLI), sweep and the uncertainty sweep, under both presets.
"""

import numpy as np
import pandas as pd
import pytest
from sweep_physics import eq6_refits

from drillstring import presets, simulate
from drillstring.build import build_model
from drillstring.fluid import resolve_model
from drillstring.layout import M_SCALE, MODEL_SLOTS
from drillstring.sweeps import sweep
from drillstring.sweeps.points import simulate_point
from drillstring.sweeps.uncertainty import propagate
from rsm.cli.main import main

T_END = 0.3  # s: the runs are compared with each other, not with a steady state
RTOL = 1e-12


@pytest.fixture(scope="module")
def fits():
    """Eq. 6 refitted in mm (the case study's units) and the same fit with d_min in m."""
    fit = eq6_refits((0.5,), seed=19)[0.5]
    return fit.model, fit.model.with_unit("dmin", "m")


def _metrics(cfg):
    return pd.Series(simulate(cfg, t_end=T_END).metrics())


def test_the_reference_preset_feeds_a_users_model_its_declared_units(fits):
    mm, m = fits
    kernel = {unit: build_model(presets.reference_2022(damping=model, drag=None), 1.0).model
              for unit, model in (("mm", mm), ("m", m))}
    # The polynomial reaches the kernel in SI inputs: each mm-model term c·d^p becomes
    # c·1000^p·d^p with d in m, the m model's own coefficients; the input scales stay 1.
    dmin = kernel["mm"].damping_exps[:, 0]
    expected = np.array(list(mm.coefficients_actual.values())) * 1000.0 ** dmin
    assert np.array_equal(kernel["mm"].damping_coefs, expected)
    assert np.array_equal(kernel["m"].damping_coefs, kernel["mm"].damping_coefs)
    assert (kernel["mm"].damping_mpar[M_SCALE:M_SCALE + MODEL_SLOTS] == 1.0).all()
    # The file's slip (metres into the published mm polynomial) is kept for Eq. 6 itself,
    # reference model §Units: its coefficients reach the kernel unscaled.
    eq6 = resolve_model("eq6")
    assert eq6.factors[0].unit == "mm"
    assert np.array_equal(build_model(presets.reference_2022(), 1.0).model.damping_coefs,
                          np.array(list(eq6.coefficients_actual.values())))


@pytest.mark.parametrize("preset", [presets.reference_2022, presets.corrected])
def test_simulate_gives_the_same_run_for_the_model_in_mm_and_in_m(fits, preset):
    mm, m = fits
    a = _metrics(preset(damping=mm, drag=None, fluid="constant"))
    b = _metrics(preset(damping=m, drag=None, fluid="constant"))
    np.testing.assert_allclose(b.to_numpy(), a.to_numpy(), rtol=RTOL, atol=1e-9)


def test_the_simulate_command_gives_the_same_run_for_mm_and_m_model_files(fits, tmp_path):
    paths = {}
    for unit, model in zip(("mm", "m"), fits, strict=True):
        model_file = model.save(tmp_path / f"zeta_{unit}.json")
        out = tmp_path / f"run_{unit}.csv"
        assert main(["simulate", "--damping", str(model_file), "--drag", "none", "--rpm", "50",
                     "--t-end", str(T_END), "--fluid", "tau=5,kappa=1,rho=1000,v=0.75",
                     "-o", str(out), "--no-progress"]) == 0
        paths[unit] = out
    a, b = (pd.read_csv(paths[u]) for u in ("mm", "m"))
    np.testing.assert_allclose(b.to_numpy(), a.to_numpy(), rtol=RTOL, atol=1e-9)


def test_sweep_gives_the_same_points_for_mm_and_m(fits, tmp_path):
    frames = {}
    for unit, model in zip(("mm", "m"), fits, strict=True):
        base = presets.reference_2022(t_end=T_END, damping=model, drag=None, fluid="constant")
        res = sweep(base, grid="rpm=30,50", store=tmp_path / unit, scheduler="serial",
                    point=simulate_point, progress=False)  # the whole (short) run
        assert res.summary.succeeded == 2
        frames[unit] = res.frame.sort_values("rpm")
    metrics = _metric_columns(frames["mm"])
    np.testing.assert_allclose(frames["m"][metrics].to_numpy(float),
                               frames["mm"][metrics].to_numpy(float), rtol=RTOL, atol=1e-9)


def test_the_uncertainty_sweep_feeds_each_sample_its_declared_units(fits, tmp_path):
    # with_unit keeps the coded coefficients and their covariance, so one seed draws the
    # same samples; each sample's actual coefficients are expanded from its coded ones over
    # its own factor range (mm or m), which agree to rounding, not bit for bit.
    from drillstring.sweeps.uncertainty import coefficient_samples

    draws = {unit: coefficient_samples(model, 3, seed=7) for unit, model in
             zip(("mm", "m"), fits, strict=True)}
    for a, b in zip(draws["mm"], draws["m"], strict=True):
        arrays = [build_model(presets.reference_2022(damping=x, drag=None), 1.0).model
                  for x in (a, b)]
        np.testing.assert_allclose(arrays[1].damping_coefs, arrays[0].damping_coefs,
                                   rtol=RTOL, atol=0)
        assert (arrays[0].damping_mpar == arrays[1].damping_mpar).all()
    frames = {}
    for unit, model in zip(("mm", "m"), fits, strict=True):
        base = presets.reference_2022(t_end=T_END, damping=model, drag=None, fluid="constant")
        unc = propagate(base, {"models.damping_model": model}, 3, store=tmp_path / unit,
                        point=simulate_point,
                        seed=7, scheduler="serial", progress=False)
        assert unc.sweep.summary.succeeded == 3
        frames[unit] = unc.frame.sort_values("sample")
    metrics = _metric_columns(frames["mm"])
    # the same runs up to the adaptive integrator's tolerance (rtol 1e-5): a 1000× slip of
    # d_min changes these metrics by far more (the damper is a 24-term polynomial of d_min)
    np.testing.assert_allclose(frames["m"][metrics].to_numpy(float),
                               frames["mm"][metrics].to_numpy(float), rtol=1e-4, atol=1e-6)


def _metric_columns(frame):
    columns = [c for c in frame.columns if c.endswith(("_mean", "_std", "_max"))]
    assert columns
    return columns
