"""The term algebra: exponent tuples, labels, model spaces, hierarchy, model matrix.

Counts of model terms: a full polynomial of degree d in k factors has C(k + d, d)
coefficients (Myers, Montgomery & Anderson-Cook, RSM 3e, §6.1 / §7): quadratic in 5
factors 21, cubic in 5 factors 56. Label style: rsm-definitions.md "Term names".
"""

from math import comb

import numpy as np
import pytest

import rsm
from rsm.terms import (
    hierarchical_closure,
    model_matrix,
    model_terms,
    parents,
    parse_term,
    term_label,
)

NAMES = ("dmin", "tau", "kappa", "rho", "v")


@pytest.mark.parametrize("k", [1, 2, 3, 5, 7])
def test_model_space_sizes(k):
    names = tuple(f"x{i}" for i in range(k))
    assert len(model_terms("linear", names)) == k + 1
    assert len(model_terms("2fi", names)) == 1 + k + comb(k, 2)
    assert len(model_terms("quadratic", names)) == comb(k + 2, 2)
    assert len(model_terms("cubic", names)) == comb(k + 3, 3)


def test_cubic_in_five_factors_has_56_terms():
    # The headline augmentation model: C(8, 3) = 56 (intercept included).
    assert len(model_terms("cubic", NAMES)) == 56


def test_labels_follow_factor_order_and_powers():
    assert term_label(parse_term("tau^2*dmin", NAMES), NAMES) == "dmin*tau^2"
    assert parse_term("tau*tau", NAMES) == parse_term("tau^2", NAMES) == (0, 2, 0, 0, 0)
    assert term_label((0,) * 5, NAMES) == "Intercept"
    assert term_label((1, 0, 1, 0, 1), NAMES) == "dmin*kappa*v"
    # Design-Expert letter style skips I.
    assert term_label((0, 0, 0, 0, 1), NAMES, style="letter") == "E"
    assert term_label((1,) + (0,) * 8, tuple("abcdefghi"), style="letter") == "A"
    assert term_label((0,) * 8 + (1,), tuple("abcdefghi"), style="letter") == "J"


def test_explicit_term_list_gets_intercept_and_is_sorted():
    terms = model_terms(["dmin*tau^2", "tau", "dmin", "dmin*tau", "tau^2"], ("dmin", "tau"))
    assert [term_label(t, ("dmin", "tau")) for t in terms] == [
        "Intercept", "dmin", "tau", "dmin*tau", "tau^2", "dmin*tau^2",
    ]


@pytest.mark.parametrize(
    "label, message", [("phi", "not a factor"), ("tau^0", "positive"), ("", "empty")]
)
def test_bad_terms(label, message):
    with pytest.raises(rsm.RsmError, match=message):
        parse_term(label, NAMES)


def test_unknown_model_and_duplicates():
    with pytest.raises(rsm.RsmError, match="unknown model"):
        model_terms("quartic", NAMES)
    with pytest.raises(rsm.RsmError, match="twice"):
        model_terms(["tau", "tau^1"], NAMES)


def test_hierarchy():
    # Keeping dmin*tau^2 requires dmin, tau, dmin*tau and tau^2 (rsm-definitions.md).
    t = parse_term("dmin*tau^2", ("dmin", "tau"))
    assert [term_label(p, ("dmin", "tau")) for p in parents(t)] == [
        "dmin", "tau", "dmin*tau", "tau^2",
    ]
    closed = hierarchical_closure([t])
    assert len(closed) == 6 and closed[0] == (0, 0)


def test_model_matrix_columns_are_monomials():
    x = np.array([[2.0, 3.0], [-1.0, 0.5]])
    X = model_matrix(x, model_terms("quadratic", ("a", "b")))
    # Intercept, a, b, a*b, a^2, b^2.
    np.testing.assert_array_equal(X[0], [1, 2, 3, 6, 4, 9])
    np.testing.assert_array_equal(X[1], [1, -1, 0.5, -0.5, 1, 0.25])
