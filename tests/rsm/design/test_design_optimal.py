"""D- and I-optimal designs by coordinate exchange, and augmentation.

Reference results: for a first-order model on the square the 2^2 factorial is
D-optimal with D-efficiency 100 % (Atkinson, Donev & Tobias, Optimum Experimental
Designs, with SAS (2007) §11.2); for a polynomial of degree d in one factor on
[-1, 1] the D-optimal (d+1)-point design sits at the zeros of (1 - x^2) P'_d(x)
(P_d Legendre; Atkinson et al. §11.4): {-1, 0, 1} for the quadratic,
{-1, -1/sqrt(5), 1/sqrt(5), 1} for the cubic. D-efficiency = 100 det(X'X/n)^(1/p)
is cross-checked against pydoe.d_efficiency.
"""

import math

import numpy as np
import pandas as pd
import pydoe
import pytest

import rsm
from rsm.design.criteria import full_matrix
from rsm.terms import model_terms

FIVE = [rsm.Factor.parse(s) for s in (
    "dmin:0:36.5:mm", "tau:0:10:Pa", "kappa:0:2:Pa.s^n", "rho:800:1500:kg/m^3", "v:0:1.5:m/s")]


def test_first_order_optimum_is_the_factorial():
    fs = [rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)]
    d = rsm.optimal_design(fs, "linear", 4, seed=3)
    assert sorted(map(tuple, d.coded.tolist())) == [(-1, -1), (-1, 1), (1, -1), (1, 1)]
    assert d.info["d_efficiency"] == pytest.approx(100.0)
    assert d.kind == "optimal" and d.info["model"] == ["Intercept", "a", "b"]


@pytest.mark.parametrize("criterion", ["D", "I"])
def test_one_factor_quadratic_three_points(criterion):
    d = rsm.optimal_design([rsm.Factor("x", -1, 1)], "quadratic", 3, criterion=criterion, seed=0)
    assert sorted(d.coded[:, 0].tolist()) == [-1.0, 0.0, 1.0]


def test_one_factor_cubic_from_a_candidate_set():
    r = 1 / math.sqrt(5)
    cand = pd.DataFrame({"x": np.r_[np.linspace(-1, 1, 21), [-r, r]]})
    d = rsm.optimal_design([rsm.Factor("x", -1, 1)], "cubic", 4, candidates=cand, seed=0)
    np.testing.assert_allclose(sorted(d.coded[:, 0]), [-1, -r, r, 1], atol=1e-15)
    assert d.info["search"] == "23 candidates"


def test_d_efficiency_matches_pydoe():
    fs = [rsm.Factor(n, -1, 1) for n in "ABC"]
    d = rsm.optimal_design(fs, "quadratic", 14, seed=4)
    X = full_matrix(d.coded, model_terms("quadratic", d.names), d.block)
    assert d.info["d_efficiency"] == pytest.approx(pydoe.d_efficiency(X), rel=1e-12)
    assert rsm.evaluate(d, "quadratic").d_efficiency == pytest.approx(d.info["d_efficiency"])


def test_i_criterion_gives_lower_average_variance_and_d_higher_determinant():
    fs = [rsm.Factor(n, -1, 1) for n in "AB"]
    dd = rsm.optimal_design(fs, "quadratic", 9, criterion="D", seed=1)
    di = rsm.optimal_design(fs, "quadratic", 9, criterion="I", seed=1)
    ed, ei = rsm.evaluate(dd, "quadratic"), rsm.evaluate(di, "quadratic")
    assert ei.average_variance <= ed.average_variance
    assert ed.d_efficiency >= ei.d_efficiency


def test_term_list_model_and_seed_reproducibility():
    fs = FIVE[:2]
    model = ["dmin", "tau", "dmin*tau", "tau^2", "dmin*tau^2"]
    a = rsm.optimal_design(fs, model, 8, seed=9)
    assert a == rsm.optimal_design(fs, model, 8, seed=9)
    assert a.info["model_size"] == 6 and not rsm.evaluate(a, model).aliased


def test_augmenting_the_48_run_face_centred_ccd_makes_the_cubic_estimable():
    # The headline check of issue 2: 32-run cube + 10 axial + 6 centres, alpha 1.
    fcd = rsm.central_composite(FIVE, face="faced", center=6, seed=2022)
    assert fcd.n_runs == 48
    before = rsm.evaluate(fcd, "cubic")
    assert len(before.model) == 56
    # On the 3-level FCD x^3 == x (5 terms), and for each j the four x_i^2*x_j
    # (i != j) are equal on every run (x_j on the cube, 0 elsewhere): 3 of each
    # 4 are aliased, 15 more. 56 - 20 = 36 estimable = rank on 43 distinct points.
    cubes = {f"{n}^3" for n in fcd.names}
    assert cubes <= set(before.aliased) and len(before.aliased) == 20
    assert before.aliased["tau^3"] == [("tau", 1.0)]
    aug = rsm.optimal_design(FIVE, "cubic", 70, augment=fcd, seed=1)
    after = rsm.evaluate(aug, "cubic")
    assert aug.n_runs == 70 and after.aliased == {}
    assert len(after.estimable) == 56 + 1  # every cubic term plus the new block
    # Existing runs keep settings and run order; the 22 new runs form block 2, run last.
    assert np.array_equal(aug.coded[:48], fcd.coded)
    assert np.array_equal(aug.run_order[:48], fcd.run_order)
    assert aug.block[48:].tolist() == [2] * 22
    assert sorted(aug.run_order[48:].tolist()) == list(range(49, 71))
    assert np.abs(aug.coded).max() <= 1.0
    assert aug.info["augmented_from"] == "central-composite"
    # 36 estimable columns on the FCD, 57 needed: at least 21 new runs, 69 in all.
    floor = "estimate 36 of the 57 .* at least 21 new runs .* n_runs >= 69"
    with pytest.raises(rsm.RsmError, match=floor):
        rsm.optimal_design(FIVE, "cubic", 60, augment=fcd, seed=1)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"model": "cubic", "n_runs": 10}, "needs 20 parameters"),
        ({"model": "quadratic", "n_runs": 10, "criterion": "A"}, "criterion must be one of"),
        ({"model": "quartic", "n_runs": 30}, "unknown model"),
        ({"model": "cubic", "n_runs": 20, "grid": 3}, "cannot estimate"),
    ],
)
def test_bad_input(kwargs, message):
    fs = [rsm.Factor(n, -1, 1) for n in "ABC"]
    with pytest.raises(rsm.RsmError, match=message):
        rsm.optimal_design(fs, seed=0, **kwargs)


def test_augment_errors():
    fs = [rsm.Factor(n, -1, 1) for n in "ABC"]
    base = rsm.box_behnken(fs, seed=0)
    with pytest.raises(rsm.RsmError, match="must exceed"):
        rsm.optimal_design(fs, "cubic", 15, augment=base)
    with pytest.raises(rsm.RsmError, match="factors differ"):
        rsm.optimal_design(fs[:2] + [rsm.Factor("Z", 0, 1)], "cubic", 25, augment=base)
    with pytest.raises(rsm.RsmError, match="lacks the factor columns"):
        rsm.optimal_design(fs, "linear", 6, candidates=pd.DataFrame({"A": [0.0]}))
