"""Band LU of the iteration matrix W = I − s·J: diagonal pivots with a backward-error check,
partial pivoting as the fallback, checked against LAPACK (numpy.linalg.solve)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from drillstring.kernel.banded import (
    GROWTH_LIMIT,
    band_factor,
    band_growth,
    band_lu,
    band_solve,
    band_storage,
)


def _band(j: np.ndarray, kl: int, ku: int) -> np.ndarray:
    n = j.shape[0]
    jb = np.zeros((n, kl + ku + 1))
    for i in range(n):
        for d in range(kl + ku + 1):
            if 0 <= i + d - kl < n:
                jb[i, d] = j[i, i + d - kl]
    return jb


def _solve(j, kl, ku, scale, b):
    n = j.shape[0]
    lu = band_storage(n, kl, ku)
    how = band_lu(_band(j, kl, ku), scale, lu, np.zeros(n))
    x = b.copy()
    band_solve(lu, x)
    return how, x


@settings(max_examples=60, deadline=None)
@given(n=st.integers(3, 40), kl=st.integers(0, 5), ku=st.integers(0, 5),
       seed=st.integers(0, 2**31 - 1), log_scale=st.floats(-4.0, 1.0))
def test_band_lu_solves_like_lapack(n, kl, ku, seed, log_scale):
    rng = np.random.default_rng(seed)
    j = rng.normal(size=(n, n)) * 10.0 ** rng.uniform(-2, 4, size=(n, n))
    j = np.triu(np.tril(j, ku), -kl)
    scale = 10.0 ** log_scale
    w = np.eye(n) - scale * j
    if np.linalg.cond(w) > 1e10:
        return
    b = rng.normal(size=n)
    how, x = _solve(j, kl, ku, scale, b)
    assert how in (0, 1)
    expect = np.linalg.solve(w, b)
    assert np.linalg.norm(w @ x - b, np.inf) <= 1e-9 * (
        np.linalg.norm(w, np.inf) * np.linalg.norm(x, np.inf) + np.linalg.norm(b, np.inf))
    assert np.allclose(x, expect, rtol=1e-6, atol=1e-9 * np.abs(expect).max())


def test_mechanical_pairs_keep_their_diagonal_pivots():
    # W of a spring-mass chain, states (x_i, p_i): [[1, -s/m], [s·k, 1]] blocks coupled by the
    # springs. Eliminating without interchanges leaves Schur complements 1 + s²k/m >= 1.
    n, m, k, s = 20, 196.8, 4.2e8, 1.7e-3
    j = np.zeros((n, n))
    for i in range(0, n, 2):
        j[i, i + 1] = 1.0 / m
        j[i + 1, i] = -2.0 * k
        if i + 2 < n:
            j[i + 1, i + 2] = k
            j[i + 3, i] = k
    how, x = _solve(j, 3, 3, s, np.ones(n))
    assert how == 0
    assert np.allclose((np.eye(n) - s * j) @ x, 1.0, rtol=0, atol=1e-9)


def test_zero_diagonal_pivot_is_interchanged():
    # W = [[0, 1], [1, 1]] (scale 1, J = I - W): threshold 0 still swaps a zero pivot
    j = np.eye(2) - np.array([[0.0, 1.0], [1.0, 1.0]])
    n, kl, ku = 2, 1, 1
    lu = band_storage(n, kl, ku)
    assert band_lu(_band(j, kl, ku), 1.0, lu, np.zeros(n)) == 0
    assert lu.piv.tolist() == [1, 1] and lu.info[2] == 1
    x = np.array([1.0, 2.0])
    band_solve(lu, x)
    assert np.allclose(x, [1.0, 1.0])


def test_growth_without_interchanges_falls_back_to_partial_pivoting():
    # W = [[1e-14, 1], [1, 1]]: the diagonal pivot 1e-14 is nonzero but the factors
    # L = [[1, 0], [1e14, 1]], U = [[1e-14, 1], [0, 1 - 1e14]] lose everything
    w = np.array([[1e-14, 1.0], [1.0, 1.0]])
    j = np.eye(2) - w
    n, kl, ku = 2, 1, 1
    lu = band_storage(n, kl, ku)
    jb = _band(j, kl, ku)
    assert band_factor(jb, 1.0, lu, 0.0)
    assert lu.info[2] == 0
    assert band_growth(jb, 1.0, lu, np.zeros(n)) > GROWTH_LIMIT
    how, x = _solve(j, kl, ku, 1.0, np.array([1.0, 2.0]))
    assert how == 1
    assert np.allclose(x, np.linalg.solve(w, [1.0, 2.0]), rtol=1e-12)


def test_singular_matrix_is_reported():
    j = np.eye(3) - np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]])
    n, kl, ku = 3, 1, 1
    assert band_lu(_band(j, kl, ku), 1.0, band_storage(n, kl, ku), np.zeros(n)) == -1
