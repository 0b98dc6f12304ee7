"""Factors and coding: coded = (x - centre) / half-range, exact both ways.

Source of the convention: rsm-definitions.md "Coding" (Design-Expert, R rsm);
ChemReact coding x1 = (Time - 85)/5, x2 = (Temp - 175)/5 from Myers, Montgomery &
Anderson-Cook, RSM 3e, Table 7.6.
"""

import numpy as np
import pytest

import rsm
from rsm.factors import check_factors, to_actual, to_coded


def test_chemreact_coding():
    # Myers et al. RSM 3e Table 7.6: Time 80..90 -> x1 = (Time - 85)/5.
    time = rsm.Factor("Time", 80, 90, "min")
    assert time.center == 85 and time.half_range == 5
    assert time.to_coded([80, 85, 90, 92.07]).tolist() == [-1.0, 0.0, 1.0, pytest.approx(1.414)]
    assert time.to_actual(-1.0) == 80.0


def test_low_high_are_the_factorial_levels_and_round_trip_exactly():
    f = rsm.Factor("rho", 800, 1500, "kg/m^3")
    assert f.to_coded(800) == -1.0 and f.to_coded(1500) == 1.0
    # Power-of-two half-range and dyadic points: every step is exact in float64.
    coded = np.arange(-16, 17) / 8.0
    g = rsm.Factor("g", -2, 6)
    assert np.array_equal(g.to_coded(g.to_actual(coded)), coded)
    np.testing.assert_allclose(f.to_coded(f.to_actual(coded)), coded, rtol=0, atol=1e-15)


def test_matrix_coding_matches_per_factor_coding():
    fs = [rsm.Factor("a", 0, 2), rsm.Factor("b", -5, 5)]
    actual = np.array([[0.0, -5.0], [1.0, 0.0], [2.0, 5.0]])
    coded = to_coded(fs, actual)
    assert coded.tolist() == [[-1, -1], [0, 0], [1, 1]]
    assert np.array_equal(to_actual(fs, coded), actual)


def test_parse_cli_form_with_unit_containing_colon_free_text():
    f = rsm.Factor.parse("kappa:0:2:Pa.s^n")
    assert (f.name, f.low, f.high, f.unit) == ("kappa", 0.0, 2.0, "Pa.s^n")
    assert rsm.Factor.parse("v:0:1.5").unit == ""


@pytest.mark.parametrize(
    "args, message",
    [
        (("tau", 10, 0), "must be below high"),
        (("tau", 1, 1), "must be below high"),
        (("2x", 0, 1), "not an identifier"),
        (("Intercept", 0, 1), "reserved"),
        (("tau", "a", 1), "must be numbers"),
    ],
)
def test_bad_factor_raises_rsm_error_saying_what_to_change(args, message):
    with pytest.raises(rsm.RsmError, match=message):
        rsm.Factor(*args)


def test_duplicate_names_rejected():
    with pytest.raises(rsm.RsmError, match="duplicate factor names"):
        check_factors([rsm.Factor("a", 0, 1), rsm.Factor("a", 0, 2)])


def test_bad_cli_spec():
    with pytest.raises(rsm.RsmError, match="NAME:LOW:HIGH"):
        rsm.Factor.parse("tau:0")
