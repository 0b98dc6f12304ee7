"""rsm.codegen.audit against the numbers in the reference notes and exact answers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from codegen_models import published

import rsm.codegen as cg
from rsm.codegen.compile import compiled_module
from rsm.errors import RsmError
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.transform import Transform

#: The simulator's random input box (drillstring-reference-model.md §8.1/§8.3):
#: τ 0–10 Pa, κ 0–2, ρ 0–1500 kg/m³, v 0–1.5 m/s, and d_min as the reference
#: 20-sim file feeds it: metres, nominally 0.03646 m, taken as the number (the
#: model files declare mm). The audit samples the other four factors with
#: 2**16 scrambled Sobol points and holds d_min fixed at 0.03646.
SIM_BOX = {"dmin": 0.03646, "tau": (0, 10), "kappa": (0, 2), "rho": (0, 1500), "v": (0, 1.5)}


@pytest.fixture(autouse=True, scope="module")
def _private_compile_cache(tmp_path_factory):
    # compile() writes generated modules to a cache folder; keep tests out of ~/.cache.
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("DRILLRSM_CACHE_DIR", str(tmp_path_factory.mktemp("compiled")))
        yield


@pytest.fixture(scope="module")
def drag_report():
    return cg.audit(published("drag_eq7"), box=SIM_BOX, bound=1930.0)


def test_drag_pole_region_in_the_simulator_box(drag_report):
    # Reference notes (published-models.md, Eq. 7; drillstring-reference-model.md §8.4):
    # "P < 0 in about 0.9 % of the box" and "F_a exceeds the element weight (1,930 N)
    # in about 3.2 %". Sobol sampling error at 2**16 points is below 0.05 points.
    assert drag_report.transform_pole
    assert 0.008 <= drag_report.fraction_outside_transform <= 0.010
    assert 0.029 <= drag_report.fraction_above_bound <= 0.035
    assert drag_report.maximum == np.inf
    near = [w for w in drag_report.worst if w["what"].startswith("closest")][0]
    assert abs(near["value"]) < 1e-3 and near["at"]["dmin"] == 0.03646


def test_drag_minimum_near_the_published_value(drag_report):
    # Reference notes §8.4: "F_a ≈ −1.24 N at τ = K = ρ = v = 0 (slightly negative)";
    # the minimum over the box is at least that low, and the audit finds it by
    # local optimisation (the exact corner search below confirms it).
    m = published("drag_eq7")
    assert drag_report.minimum <= m.predict([[0.03646, 0, 0, 0, 0]])[0] == pytest.approx(
        -1.24, abs=0.01)
    corners = _extreme_by_enumeration(m)
    assert drag_report.minimum == pytest.approx(corners[0], abs=1e-6)


def _extreme_by_enumeration(m: ResponseModel) -> tuple[float, float]:
    # Both published polynomials are at most linear in κ and ρ and at most
    # quadratic in τ and v, so with d fixed each extreme lies on a vertex in κ, ρ
    # and on a fine grid in τ and v (steps 0.0025 and 0.001: the value error of
    # a grid point next to a stationary point is below 1e-6). Evaluated with the
    # compiled model, an implementation independent of the audit's.
    predict = compiled_module(m).predict
    tau, v = np.meshgrid(np.linspace(0, 10, 4001), np.linspace(0, 1.5, 1501), sparse=True)
    vals = [predict(0.03646, tau, kappa, rho, v)
            for kappa, rho in itertools.product((0.0, 2.0), (0.0, 1500.0))]
    return float(min(a.min() for a in vals)), float(max(a.max() for a in vals))


def test_zeta_range_and_sign_in_the_simulator_box():
    # Reference notes §8.3: over this box "ζ ≈ 6.3…28.3 %" (from the simulated
    # random inputs) and "ζ is never negative in this box when d is in metres".
    # The exact extremes (vertex/grid enumeration) bracket that range.
    m = published("zeta_eq6")
    report = cg.audit(m, box=SIM_BOX)
    lo, hi = _extreme_by_enumeration(m)
    assert report.fraction_negative == 0.0 and report.fraction_outside_transform == 0.0
    assert report.minimum == pytest.approx(lo, abs=1e-4) and lo <= 6.3
    assert report.maximum == pytest.approx(hi, abs=1e-4) and hi >= 28.3


def test_pole_fraction_exact_for_a_linear_predictor():
    # eta = x on [-1, 3] with 1/sqrt(y): eta <= 0 on exactly 1/4 of the interval.
    m = ResponseModel(factors=(Factor("x", -1, 3),), response="y", terms=("Intercept", "x"),
                      coefficients_actual={"Intercept": 0.0, "x": 1.0},
                      transform=Transform("inverse-sqrt"))
    r = cg.audit(m, samples=2**14)
    assert r.fraction_outside_transform == pytest.approx(0.25, abs=1e-3)
    assert r.maximum == np.inf
    # the minimum of 1/x² on (0, 3] is 1/9 at x = 3
    assert r.minimum == pytest.approx(1 / 9, rel=1e-7)
    text = str(r)
    assert "pole" in text and "25.0" in text


def test_bad_box_raises():
    m = published("zeta_eq6")
    with pytest.raises(RsmError, match="not a factor"):
        cg.audit(m, box={"viscosity": (0, 1)})
    with pytest.raises(RsmError, match="low <= high"):
        cg.audit(m, box={"tau": (5, 1)})


def test_drag_dmin_effect_stated_in_its_notes():
    # datasets/models/drag_eq7.json notes: at the box centre F_axial goes 37.1 -> 20.4 N over
    # dmin = 0 -> 36.46 mm through a minimum of 8.7 N near 20.5 mm; fed metres it is inert.
    m = published("drag_eq7")
    centre = {"tau": 5.0, "kappa": 1.0, "rho": 750.0, "v": 0.75}

    def drag(d):
        d = np.asarray(d, dtype=float)
        return m.predict({"dmin": d, **{k: np.full(d.shape, v) for k, v in centre.items()}})

    assert "37.1 N at dmin = 0 to 20.4 N at dmin = 36.46 mm" in m.notes
    assert drag([0.0, 36.46]) == pytest.approx([37.1, 20.4], abs=0.05)
    d = np.linspace(0.0, 36.46, 3647)
    assert drag(d).min() == pytest.approx(8.7, abs=0.05)
    assert d[np.argmin(drag(d))] == pytest.approx(20.5, abs=0.05)
    assert drag([0.0, 0.0365]) == pytest.approx([37.1, 36.9], abs=0.05)
