"""The CFD coefficient models in the simulator (issue 21): a model folder as kernel laws.

References: the exact Newtonian table (Chen, Wambsganss & Jendrzejczyk 1976; Chen 1987)
interpolated as ``scipy.interpolate.RegularGridInterpolator(method="cubic")`` does
(``drillstring.cfd.newtonian_table``), its tensor-product spline evaluated by Cox–de Boor
(de Boor 1978); C = C^N·r, m_a' = ρπa²·C_m, c' = ρπa²·ω·C_v (``drillstring.cfd.coefficients``).
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from drillstring import layout as L
from drillstring import presets, simulate
from drillstring.build import build_model
from drillstring.cfd.coefficient_laws import TableSpline, coefficient_laws
from drillstring.cfd.coefficients import CoefficientModel
from drillstring.cfd.newtonian_table import NewtonianTable
from drillstring.config import FluidInputs, apply_overrides
from drillstring.errors import ModelRangeWarning
from rsm import Transform, datasets
from rsm.factors import Factor
from rsm.model import ResponseModel

TABLE = datasets.path("coefficient_models/newtonian_table.csv")
FLUID = FluidInputs(kind="constant", tau=2.0, kappa=0.3, rho=1200.0, v=0.5, flow_index=0.7)
FACTORS = (Factor("log_gap", -1.5, 0.5, "1"), Factor("eccentricity", 0.0, 0.9, "1"),
           Factor("log_stokes", 0.5, 6.0, "1"), Factor("plastic", 0.0, 0.95, "1"))


def _ratio(name: str, coefficients: dict) -> ResponseModel:
    return ResponseModel(factors=FACTORS, response=f"ratio_{name}", response_unit="1",
                         transform=Transform("ln"), terms=tuple(coefficients),
                         coefficients_actual=coefficients)


@pytest.fixture
def folder(tmp_path):
    """A model folder as ``drillrsm cfd coefficients`` writes it: the shipped Newtonian table
    and two ratio models ln r = polynomial of the four groups."""
    shutil.copy(TABLE, tmp_path / "newtonian_table.csv")
    _ratio("c_m", {"Intercept": 0.02, "log_gap": -0.03, "plastic": 0.1}).save(
        tmp_path / "ratio_c_m.json")
    _ratio("c_v", {"Intercept": 0.05, "eccentricity": 0.2, "log_stokes": -0.04,
                   "plastic": 0.3, "log_gap*plastic": 0.05}).save(tmp_path / "ratio_c_v.json")
    return tmp_path


def test_the_compiled_spline_is_the_tables_cubic_interpolant():
    # the interpolating tensor-product spline solved exactly (RegularGridInterpolator's cubic
    # with a direct solver); its default iterative solver (gcrotmk) leaves ~1e-5 in C
    import scipy.sparse.linalg
    from scipy.interpolate import RegularGridInterpolator

    table = NewtonianTable.read(TABLE)
    spline = TableSpline(table)
    exact = {c: RegularGridInterpolator(table.axes, v, method="cubic",
                                        solver=scipy.sparse.linalg.spsolve)
             for c, v in table.values.items()}
    rng = np.random.default_rng(3)
    box = table.box()
    for _ in range(40):
        g, e, s = (rng.uniform(*box[k]) for k in ("log_gap", "eccentricity", "log_stokes"))
        point = [[g, -math.log1p(-e), s]]
        for name in ("c_m", "c_v"):
            assert spline(name, g, e, s) == pytest.approx(
                math.exp(float(exact[name](point)[0])), rel=1e-10)
            assert spline(name, g, e, s) == pytest.approx(float(table(g, e, s)[name == "c_v"]),
                                                          rel=1e-4)


def test_a_run_with_the_laws_applies_the_models_coefficients(folder):
    laws = coefficient_laws(folder)
    cfg = presets.corrected(damping=10000.0, drag=None, fluid=FLUID, t_end=0.05)
    cfg = apply_overrides(cfg, {"models.added_mass": laws["c_m"], "models.damping": "coefficient",
                                "models.damping_model": laws["c_v"],
                                "models.coefficient_frequency": 3.3})
    res = simulate(cfg)
    elem = build_model(cfg, 0.05).model.elem
    model = CoefficientModel.read(folder)
    for i in (0, 21):
        a, b = elem[i, L.EP_RADIUS], elem[i, L.EP_WELL]
        # at rest on the well's axis at t = 0: concentric
        c_m, c_v = model.section(a=a, b=b, e=0.0, amplitude=5e-4, frequency=3.3,
                                 rho=FLUID.rho, tau=FLUID.tau, kappa=FLUID.kappa,
                                 n=FLUID.flow_index, v=FLUID.v)
        ref = FLUID.rho * math.pi * a * a
        # (the model's table reader solves its spline iteratively: ~1e-5, see above)
        added = (ref * c_m + FLUID.rho * elem[i, L.EP_BORE]) * 9.32
        assert res[f"added_mass_e{i + 1}"][0] == pytest.approx(added, rel=1e-4)
        damper = ref * 2 * math.pi * 3.3 * c_v * 9.32
        assert res[f"damping_e{i + 1}"][0] == pytest.approx(damper, rel=1e-4)


def test_leaving_the_laws_data_is_warned_with_element_time_and_group(folder):
    laws = coefficient_laws(folder)
    # τ = 200 Pa: the yield stress carries ~97 % of the stress, beyond the ratios' 0.95
    plastic = FluidInputs(kind="constant", tau=200.0, kappa=0.3, rho=1200.0, v=0.5)
    cfg = presets.corrected(damping=10000.0, drag=None, fluid=plastic, t_end=0.02)
    cfg = apply_overrides(cfg, {"models.added_mass": laws["c_m"]})
    with pytest.warns(ModelRangeWarning, match=r"models\.added_mass \(C_m\) is fed plastic = "
                                               r"0\.9\d+ 1, outside its data's range "
                                               r"\[0, 0\.95\] 1, first at element 1, t = 0 s"):
        simulate(cfg)


def test_drillrsm_simulate_takes_a_model_folder(folder, tmp_path, capsys):
    from drillstring import load_result
    from rsm.cli.main import main

    out = tmp_path / "cfd.csv"
    assert main(["simulate", "--preset", "corrected", "--coefficients", str(folder),
                 "--fluid", "tau=2,kappa=0.3,rho=1200,v=0.5", "--t-end", "0.05",
                 "--no-progress", "-o", str(out)]) == 0, capsys.readouterr().err
    laws = coefficient_laws(folder)
    cfg = presets.corrected(damping="fixed:0", drag="eq7", fluid="constant")
    cfg = apply_overrides(cfg, {"tau": 2.0, "kappa": 0.3, "rho": 1200.0, "v": 0.5,
                                "models.added_mass": laws["c_m"],
                                "models.damping": "coefficient",
                                "models.damping_model": laws["c_v"]})
    ref = simulate(cfg, t_end=0.05)
    cli = load_result(out)
    for name in ("added_mass_e3", "damping_e3"):
        np.testing.assert_allclose(cli[name], ref[name], rtol=1e-12)
    assert main(["simulate", "--coefficients", str(folder), "--added-mass", "potential",
                 "-o", str(tmp_path / "x.csv")]) == 2
    assert "--coefficients gives both the added mass and the damping" in \
        capsys.readouterr().err
