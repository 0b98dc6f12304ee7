"""Alias detection by rank (rsm-definitions.md, "Model selection": never fit silently)."""

import itertools

import numpy as np

from rsm.estimability import alias_check
from rsm.terms import model_matrix, model_terms, term_label


def test_two_level_factorial_aliases_pure_quadratics_with_intercept():
    names = ["a", "b", "c"]
    pts = np.array(list(itertools.product([-1, 1], repeat=3)), dtype=float)
    terms = model_terms("quadratic", names)
    labels = [term_label(t, names) for t in terms]
    rep = alias_check(model_matrix(pts, terms), labels)
    # On a 2^3 factorial x_i^2 == 1: every square is aliased with the intercept
    # (Montgomery, DAE, ch. 6: a 2-level design cannot estimate curvature terms).
    assert set(rep.aliased) == {"a^2", "b^2", "c^2"}
    assert all(rep.aliased[s] == [("Intercept", 1.0)] for s in rep.aliased)
    assert rep.kept == [lbl for lbl in labels if "^" not in lbl]
    assert "[a^2] = +1 Intercept" in rep.describe()


def test_half_fraction_aliases_follow_the_defining_relation():
    # 2^(3-1) with C = AB: I = ABC, so A = BC, B = AC, C = AB (Montgomery, DAE, §8.2).
    names = ["a", "b", "c"]
    ab = np.array(list(itertools.product([-1, 1], repeat=2)), dtype=float)
    pts = np.column_stack([ab, ab[:, 0] * ab[:, 1]])
    terms = model_terms("2fi", names)
    labels = [term_label(t, names) for t in terms]
    rep = alias_check(model_matrix(pts, terms), labels)
    assert rep.aliased == {"a*b": [("c", 1.0)], "a*c": [("b", 1.0)], "b*c": [("a", 1.0)]}


def test_full_rank_matrix_keeps_everything():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(20, 6))
    rep = alias_check(X, list("abcdef"))
    assert rep.kept == list("abcdef") and not rep.aliased
