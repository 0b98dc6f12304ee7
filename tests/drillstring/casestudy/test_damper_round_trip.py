"""The round trip CFD → damper model → simulator (issue 20): the damper the case study's
simulations apply is the damper the CFD measured, in N·s/m, not a ζ turned into a damper
by the reference file's rule R = ζ/100 · C_c (C_c = 57,632.62 N·s/m).

Data: the shipped OpenFOAM campaign, fitted as the case study fits it
(:func:`drillstring.casestudy.refit.fit_damper`). A unit campaign gives each run's element
damper (:mod:`drillstring.cfd.units`: the unit's modal damping over its mode weight × the
unit length; that chain is tested in tests/drillstring/cfd/test_resonance.py); the section
campaign gives the damping per length of the section it forced, whose element damper is that
× the unit length (:func:`drillstring.zeta_convention.element_damper`).
"""

from __future__ import annotations

import numpy as np
import pytest

from drillstring.build import build_model, critical_damping
from drillstring.casestudy import cfd_source, refit, simulations
from drillstring.casestudy.design import CASE_FACTORS
from drillstring.geometry import UNIT_LENGTH_M
from drillstring.zeta_convention import element_damper

NAMES = [f.name for f in CASE_FACTORS]


@pytest.fixture(scope="module")
def measured():
    folder = cfd_source.shipped_campaign()
    if folder is None:
        pytest.skip("no OpenFOAM campaign is shipped with this installation")
    responses = cfd_source.responses_table(folder)
    if refit.DAMPER not in responses:   # a section campaign: its damping per length
        responses[refit.DAMPER] = [element_damper(c, UNIT_LENGTH_M) if c > 0 else np.nan
                                   for c in responses["damping"].fillna(-1.0)]
    used = refit.usable(responses, refit.DAMPER)
    assert len(used) >= 60      # 74 of 78 section runs are done (datasets/openfoam_campaign)
    return used, refit.fit_damper(responses)


def test_the_model_is_fitted_on_the_ln_scale_of_the_measured_dampers(measured):
    used, fit = measured
    assert fit.model.response_unit == "N·s/m" and fit.model.transform.kind == "ln"
    ratio = fit.predict(used[NAMES]) / used[refit.DAMPER].to_numpy()
    # least squares in ln with an intercept: the residuals' mean is zero, so the model's
    # dampers are the measured ones in the geometric mean
    assert float(np.exp(np.mean(np.log(ratio)))) == pytest.approx(1.0, abs=1e-9)


def test_the_simulator_applies_the_models_damper_at_every_run(measured, tmp_path):
    used, fit = measured
    path = fit.save(tmp_path / "damper_model.json")
    config = simulations.case_config("model", path, rpm=50.0, t_end=1.0)  # the model case
    kernel = build_model(config, 1.0)
    applied = np.array([kernel.damping(1e-3 * r.dmin, r.tau, r.kappa, r.rho, r.v)
                        for r in used.itertuples(index=False)])   # d_min in m at the kernel
    predicted = fit.predict(used[NAMES])
    np.testing.assert_allclose(applied, predicted, rtol=1e-9)
    # the file's rule would have scaled the same numbers by C_c/100 = 576 (N·s/m per %)
    assert critical_damping(config) == pytest.approx(57_632.62, rel=1e-6)
    assert not np.allclose(applied, predicted / 100.0 * critical_damping(config), rtol=0.5)
