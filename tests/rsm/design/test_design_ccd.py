"""Central composite designs: run counts and axial distances against published values.

Sources: NIST/SEMATECH e-Handbook §5.3.3.6.1, Table 3 ("Determining alpha for
rotatability": 2^2 1.414, 2^3 1.682, 2^4 2.000, 2^(5-1) 2.000, 2^5 2.378,
2^(6-1) 2.378, 2^6 2.828); Myers, Montgomery & Anderson-Cook, RSM 3e §8.2
(rotatable alpha = F^(1/4); orthogonal CCD alpha with one centre point 1.000,
1.215, 1.414, 1.596 for k = 2..5) and §8.3 / Table 7.6 (ChemReact: orthogonally
blocked CCD, alpha = sqrt(2)); Montgomery, Design and Analysis of Experiments,
Example 11.2 (13 runs, alpha = sqrt(2) exactly).
"""

import math
from collections import Counter

import numpy as np
import pydoe
import pytest

import rsm


def factors(k):
    return [rsm.Factor(f"x{i}", -1, 1) for i in range(k)]


def points(design):
    return Counter(tuple(np.round(r, 12)) for r in design.coded.tolist())


def test_two_factor_rotatable_alpha_is_exactly_sqrt2_montgomery_11_2():
    d = rsm.central_composite(factors(2), seed=1)
    assert d.alpha == math.sqrt(2)  # Montgomery DAE Example 11.2: exactly sqrt(2)
    assert d.n_runs == 13 and d.center_points == (5,)
    r = math.sqrt(2)
    expected = Counter({(-1.0, -1.0): 1, (1.0, -1.0): 1, (-1.0, 1.0): 1, (1.0, 1.0): 1,
                        (0.0, 0.0): 5, (-r, 0.0): 1, (r, 0.0): 1, (0.0, -r): 1, (0.0, r): 1})
    assert Counter(map(tuple, d.coded.tolist())) == expected


@pytest.mark.parametrize(
    "k, fraction, cube, alpha",
    [
        (2, None, 4, 1.414), (3, None, 8, 1.682), (4, None, 16, 2.000),
        (5, "V", 16, 2.000), (5, None, 32, 2.378), (6, "V", 32, 2.378), (6, None, 64, 2.828),
    ],
)
def test_rotatable_alpha_and_run_counts_nist_table(k, fraction, cube, alpha):
    d = rsm.central_composite(factors(k), fraction=fraction, center=6, randomize=False)
    assert d.alpha == pytest.approx(alpha, abs=5e-4)  # NIST 5.3.3.6.1 Table 3
    assert d.alpha == pytest.approx(cube**0.25, rel=1e-15)  # Myers et al. 8.2: F^(1/4)
    assert d.n_runs == cube + 2 * k + 6
    assert d.info["cube_points"] == cube


def test_five_factor_resolution_v_ccd_is_16_plus_10_plus_centres_alpha_2():
    d = rsm.central_composite(factors(5), fraction="V", center=6, randomize=False)
    assert d.alpha == 2.0 and d.n_runs == 16 + 10 + 6
    assert d.resolution == 5 and d.generators == "x4=x0*x1*x2*x3"
    # The quadratic model is fully estimable on a resolution-V CCD.
    assert not rsm.evaluate(d, "quadratic").aliased


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6])
def test_face_spherical_practical(k):
    assert rsm.central_composite(factors(k), face="faced").alpha == 1.0
    assert rsm.central_composite(factors(k), alpha="face").alpha == 1.0
    assert rsm.central_composite(factors(k), alpha="spherical").alpha == math.sqrt(k)
    assert rsm.central_composite(factors(k), alpha="practical").alpha == pytest.approx(
        k**0.25, rel=1e-15
    )


@pytest.mark.parametrize("k, alpha", [(2, 1.000), (3, 1.215), (4, 1.414), (5, 1.596)])
def test_orthogonal_alpha_one_centre_point(k, alpha):
    # Myers et al. RSM 3e 8.2: orthogonal CCD, full cube, n0 = 1.
    d = rsm.central_composite(factors(k), alpha="orthogonal", center=1)
    assert d.alpha == pytest.approx(alpha, abs=5e-4)


def test_orthogonal_alpha_makes_quadratic_columns_orthogonal():
    # The defining property: centred pure-quadratic columns are mutually orthogonal.
    d = rsm.central_composite(factors(3), alpha="orthogonal", center=4)
    sq = d.coded**2
    sq -= sq.mean(axis=0)
    assert abs(sq[:, 0] @ sq[:, 1]) < 1e-10


def test_chemreact_is_an_orthogonally_blocked_ccd():
    # Myers et al. Table 7.6 (ChemReact): block 1 = 2^2 cube + 3 centres, block 2 =
    # 4 axial points at Time 85 +- 7.07, Temp 175 +- 7.07 + 3 centres.
    fs = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]
    d = rsm.central_composite(fs, alpha="orthogonal-blocks", blocks=True, seed=5)
    assert d.alpha == pytest.approx(math.sqrt(2), rel=1e-15)
    assert d.center_points == (3, 3) and d.n_blocks == 2
    frame = d.to_frame()
    b2 = frame[frame.block == 2]
    axial = sorted(map(tuple, np.round(b2[["Time", "Temp"]].to_numpy(), 2).tolist()))
    assert axial == [(77.93, 175.0), (85.0, 167.93), (85.0, 175.0), (85.0, 175.0),
                     (85.0, 175.0), (85.0, 182.07), (92.07, 175.0)]
    # Orthogonal blocking: block means of every quadratic-model column are equal
    # after centring, so the block indicator is orthogonal to the model.
    x = d.coded
    X = np.column_stack([x[:, 0], x[:, 1], x[:, 0] * x[:, 1], x[:, 0] ** 2, x[:, 1] ** 2])
    Xc = X - X.mean(axis=0)
    assert np.allclose(Xc[d.block == 1].sum(axis=0), 0, atol=1e-12)


def test_same_points_as_pydoe():
    # Independent implementation: pydoe.ccdesign (rotatable, centres split cube/axial).
    ours = rsm.central_composite(factors(3), center=(2, 3), randomize=False)
    theirs = pydoe.ccdesign(3, center=(2, 3), alpha="rotatable")
    assert points(ours) == Counter(tuple(np.round(r, 12)) for r in theirs.tolist())
    frac = rsm.central_composite(factors(5), fraction="x4=x0*x1*x2*x3", center=(1, 1),
                                 randomize=False)
    theirs = pydoe.ccdesign(5, center=(1, 1), alpha="rotatable", generators="a b c d abcd")
    assert points(frac) == Counter(tuple(np.round(r, 12)) for r in theirs.tolist())


def test_inscribed_puts_axial_points_at_the_limits():
    d = rsm.central_composite(factors(3), face="inscribed", randomize=False)
    assert np.abs(d.coded).max() == 1.0
    assert np.abs(d.coded[:8]).max() == pytest.approx(1 / d.alpha)


def test_standard_order_cube_yates_then_axial_then_centres():
    d = rsm.central_composite(factors(2), face="faced", randomize=False)
    assert d.coded[:4].tolist() == [[-1, -1], [1, -1], [-1, 1], [1, 1]]
    assert d.coded[4:8].tolist() == [[-1, 0], [1, 0], [0, -1], [0, 1]]
    assert not d.coded[8:].any()
    assert d.to_frame()["std_order"].tolist() == list(range(1, 14))


def test_replicates_and_blocks():
    d = rsm.central_composite(factors(2), blocks=True, replicates=2, randomize=False)
    assert d.n_runs == 2 * (4 + 3 + 4 + 3) and d.n_blocks == 4


def test_readme_design_is_the_48_run_face_centred_ccd():
    fs = [rsm.Factor.parse(s) for s in (
        "dmin:0:36.5:mm", "tau:0:10:Pa", "kappa:0:2:Pa.s^n", "rho:800:1500:kg/m^3",
        "v:0:1.5:m/s")]
    d = rsm.central_composite(fs, face="faced", seed=2022)
    assert (d.n_runs, d.alpha, d.center_points) == (48, 1.0, (6,))
    assert d.to_frame()["rho"].isin([800.0, 1150.0, 1500.0]).all()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"alpha": "golden"}, "unknown alpha"),
        ({"alpha": -1.0}, "positive"),
        ({"alpha": 2.0, "face": "faced"}, "fixes alpha at 1"),
        ({"face": "cube"}, "face must be one of"),
        ({"alpha": "orthogonal-blocks"}, "blocks=True"),
        ({"center": (1, 2, 3)}, "pair"),
        ({"fraction": "x9=x0*x1"}, "not a factor"),
    ],
)
def test_bad_input(kwargs, message):
    with pytest.raises(rsm.RsmError, match=message):
        rsm.central_composite(factors(3), **kwargs)


def test_one_factor_is_rejected():
    with pytest.raises(rsm.RsmError, match="at least 2 factors"):
        rsm.central_composite(factors(1))


@pytest.mark.parametrize("k, cube", [(2, 4), (3, 8), (4, 16)])
def test_resolution_v_for_four_or_fewer_factors_is_the_full_cube(k, cube):
    # No 2^(k-p) fraction of resolution V exists for k <= 4 (NIST 5.3.3.4.7 table).
    d = rsm.central_composite(factors(k), fraction="V", randomize=False)
    assert d.generators is None and d.info["cube_points"] == cube


@pytest.mark.parametrize("k, fraction", [(2, None), (3, None), (4, None), (5, "V"), (6, "V")])
def test_rotatable_ccd_has_constant_prediction_variance_on_spheres(k, fraction):
    # Box & Hunter (1957): rotatable means Var(y_hat(x)) depends only on |x|.
    from rsm.design.criteria import full_matrix
    from rsm.terms import model_terms

    d = rsm.central_composite(factors(k), fraction=fraction, randomize=False)
    terms = model_terms("quadratic", d.names)
    X = full_matrix(d.coded, terms, d.block)
    inv = np.linalg.inv(X.T @ X)
    rng = np.random.default_rng(0)
    for radius in (0.5, 1.0, 1.7):
        u = rng.normal(size=(20, k))
        x = radius * u / np.linalg.norm(u, axis=1, keepdims=True)
        F = full_matrix(x, terms, np.ones(20, dtype=int))
        v = np.einsum("ij,jk,ik->i", F, inv, F)
        assert np.ptp(v) < 1e-10 * v.mean()
    # A face-centred design is not rotatable (NIST 5.3.3.6.1: "CCF ... not rotatable").
    f = rsm.central_composite(factors(k), face="faced", fraction=fraction, randomize=False)
    Xf = full_matrix(f.coded, terms, f.block)
    Ff = full_matrix(np.vstack([np.eye(k)[0], np.ones(k) / np.sqrt(k)]), terms,
                     np.ones(2, dtype=int))
    vf = np.einsum("ij,jk,ik->i", Ff, np.linalg.inv(Xf.T @ Xf), Ff)
    assert abs(vf[0] - vf[1]) > 1e-6
