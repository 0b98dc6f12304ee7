"""Band Jacobian by coloured finite differences and band LU with partial pivoting.

The element-major state order (:mod:`drillstring.layout`) makes the
Jacobian banded with ``kl`` sub- and ``ku`` super-diagonals; columns
``kl + ku + 1`` apart never share a row, so one right-hand-side evaluation
differentiates all of them at once (about 70 evaluations for 402 states
instead of 402).

Storage: a band matrix ``J`` is ``jb[i, j - i + kl]`` for ``-kl <= j - i <= ku``;
the LU factors live in ``ab`` of width ``2·kl + ku + 1`` (room for the fill-in
of row interchanges, LAPACK ``gbtrf`` style, row-wise).

Pivoting: :func:`band_lu` first factors with the diagonal pivots (threshold
pivoting with threshold 0, as sparse direct solvers do when the matrix allows it)
and accepts the factors when their growth bounds the backward error well
(:func:`band_growth` at most :data:`GROWTH_LIMIT`), else refactors with partial
pivoting. The iteration matrix W = I − γh·J of the mechanical model pairs each
position with its momentum, [[1, −γh/m], [γh·k, 1]], whose elimination without
interchanges has the Schur complement 1 + γ²h²·k/m ≥ 1: no growth (the DM case
at h = 4 ms: growth 1.0). Partial pivoting swaps those rows (223 of 402 there)
and doubles the fill of U; without it, and with no permutation to apply, a
solve is about twice as fast with the same residual (~1e-16; figures in
``drillstring/docs/benchmarks.md``).

Examples
--------
>>> import numpy as np
>>> j = np.array([[0.0, 1.0, 0.0], [-4.0, -0.5, 0.0], [0.0, 0.0, -2.0]])
>>> kl = ku = 1
>>> jb = np.zeros((3, 3))
>>> for i in range(3):
...     for d in range(3):
...         if 0 <= i + d - kl < 3:
...             jb[i, d] = j[i, i + d - kl]
>>> lu = band_storage(3, kl, ku)
>>> band_lu(jb, 0.1, lu, np.zeros(3))
0
>>> b = np.array([1.0, 2.0, 3.0])
>>> band_solve(lu, b)
>>> bool(np.allclose((np.eye(3) - 0.1 * j) @ b, [1.0, 2.0, 3.0]))
True
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from drillstring.kernel.rhs import rhs

#: Largest growth ‖|L|·|U|‖∞/‖W‖∞ (:func:`band_growth`) accepted from the factors with
#: diagonal pivots before :func:`band_lu` falls back to partial pivoting: a backward error
#: below ~400·1.1e-16·1e4 ≈ 4e-10 for the 402 states.
GROWTH_LIMIT = 1.0e4


class BandLU(NamedTuple):
    """Band LU factors and their bookkeeping (:func:`band_factor`); ``info`` = (kl, ku,
    row interchanges)."""

    ab: np.ndarray
    piv: np.ndarray
    lm: np.ndarray
    uc: np.ndarray
    ext: np.ndarray
    dinv: np.ndarray
    info: np.ndarray


def band_storage(n: int, kl: int, ku: int) -> BandLU:
    """Zeroed :class:`BandLU` arrays for an n × n band matrix with kl/ku off-diagonals."""
    return BandLU(np.zeros((n, 2 * kl + ku + 1)), np.zeros(n, np.int64),
                  np.zeros((n, max(kl, 1))), np.zeros((n, max(kl + ku, 1))),
                  np.zeros((n, 3), np.int64), np.zeros(n), np.array([kl, ku, 0], np.int64))


@njit(cache=True, error_model="numpy")
def band_jacobian(t: float, y, f0, model, data, kl: int, ku: int, jb, ytmp, ftmp) -> int:
    """Fill ``jb`` with ∂f/∂y at (t, y) given f0 = f(t, y); returns the rhs evaluations used.

    The evaluations use ``data``'s scratch (and leave its signals alone only if
    ``data.sig`` is empty)."""
    n = y.shape[0]
    width = kl + ku + 1
    for i in range(n):
        ytmp[i] = y[i]
    for c in range(min(width, n)):
        for j in range(c, n, width):
            ytmp[j] = y[j] + 1.0e-8 * max(abs(y[j]), 1.0e-2)
        rhs(t, ytmp, ftmp, model, data)
        for j in range(c, n, width):
            dj = ytmp[j] - y[j]
            for i in range(max(0, j - ku), min(n, j + kl + 1)):
                jb[i, j - i + kl] = (ftmp[i] - f0[i]) / dj
            ytmp[j] = y[j]
    return min(width, n)


@njit(cache=True, error_model="numpy")
def band_factor(jb, scale: float, lu: BandLU, threshold: float = 1.0) -> bool:
    """LU-factor W = I − scale·J into ``lu`` (:func:`band_storage`); False if W is singular.

    Threshold pivoting: the diagonal pivot is kept when it is nonzero and at least
    ``threshold`` times the largest candidate in its column (1 = partial pivoting,
    0 = diagonal pivots wherever they are nonzero).

    For cache-friendly, vectorisable solves the multipliers of column k are also kept
    contiguously in ``lm[k]`` (n × kl) and the column k of U above the diagonal, upwards,
    in ``uc[k]`` (n × (kl + ku)). ``ext[k, 0]`` is the number of multipliers of column k
    up to its last nonzero, ``ext[k, 1]`` the last nonzero column of row k of U and
    ``ext[k, 2]`` the length of column k of U up to its topmost nonzero: the fill stays
    well inside the band (about half of it), and the elimination and the solves skip the
    structural zeros beyond these extents (exactly, not approximately). ``dinv`` holds
    the reciprocals of U's diagonal and ``info[2]`` the number of row interchanges (a
    solve without any skips the permutation).
    """
    ab, piv, lm, uc, ext, dinv, info = lu
    kl, ku = info[0], info[1]
    n = jb.shape[0]
    wide = 2 * kl + ku + 1
    info[2] = 0
    for i in range(n):
        for d in range(wide):
            ab[i, d] = 0.0
        end = i
        for d in range(kl + ku + 1):
            j = i + d - kl
            if 0 <= j < n:
                v = -scale * jb[i, d]
                ab[i, d] = v
                if v != 0.0 and j > end:
                    end = j
        ab[i, kl] += 1.0
        ext[i, 1] = end
    for k in range(n):
        last = min(n - 1, k + kl)
        p = k
        big = abs(ab[k, kl])
        for i in range(k + 1, last + 1):
            v = abs(ab[i, k - i + kl])
            if v > big:
                big, p = v, i
        diag = abs(ab[k, kl])
        if diag != 0.0 and diag >= threshold * big:
            p = k
        piv[k] = p
        if big == 0.0:
            return False
        if p != k:
            info[2] += 1
            hi = max(ext[k, 1], ext[p, 1])
            for col in range(k, hi + 1):
                a = ab[k, col - k + kl]
                ab[k, col - k + kl] = ab[p, col - p + kl]
                ab[p, col - p + kl] = a
            e = ext[k, 1]
            ext[k, 1] = ext[p, 1]
            ext[p, 1] = e
        hi = ext[k, 1]
        rk = ab[k, kl + 1:kl + 1 + hi - k]
        inv = 1.0 / ab[k, kl]
        dinv[k] = inv
        nl = 0
        for i in range(k + 1, last + 1):
            a = ab[i, k - i + kl]
            lm[k, i - k - 1] = 0.0
            if a != 0.0:
                m = a * inv
                ab[i, k - i + kl] = m
                lm[k, i - k - 1] = m
                nl = i - k
                # row i from column k + 1 on, against the pivot row's U part (contiguous)
                ri = ab[i, k + 1 - i + kl:k + 1 - i + kl + hi - k]
                for c in range(hi - k):
                    ri[c] -= m * rk[c]
                if hi > ext[i, 1]:
                    ext[i, 1] = hi
        ext[k, 0] = nl
    for k in range(n):
        ext[k, 2] = 0
        for m in range(uc.shape[1]):
            uc[k, m] = 0.0
    for i in range(n):
        for col in range(i + 1, ext[i, 1] + 1):
            u = ab[i, col - i + kl]
            if u != 0.0:
                uc[col, col - 1 - i] = u
                if col - i > ext[col, 2]:
                    ext[col, 2] = col - i
    return True


@njit(cache=True, error_model="numpy")
def band_lu(jb, scale: float, lu: BandLU, u) -> int:
    """Factor W = I − scale·J (module docstring): 0 with diagonal pivots, 1 with partial
    pivoting, −1 if W is singular. ``u`` is a work vector of length n.
    """
    if band_factor(jb, scale, lu, 0.0) and band_growth(jb, scale, lu, u) <= GROWTH_LIMIT:
        return 0
    if band_factor(jb, scale, lu, 1.0):
        return 1
    return -1


@njit(cache=True, error_model="numpy")
def band_growth(jb, scale: float, lu: BandLU, u) -> float:
    """‖|L|·|U|‖∞/‖W‖∞ of the factors in ``lu`` (inf if not finite; ``u``: work, length n).

    The computed factors are exact for W + ΔW with |ΔW| ≤ γ_n·|L|·|U| (Higham, Accuracy
    and Stability of Numerical Algorithms, 2nd ed., Thm. 9.3), so this ratio times about
    n·u bounds the normwise backward error; it is ~1 for a stable factorization.
    """
    ab, ext, info = lu.ab, lu.ext, lu.info
    kl, ku = info[0], info[1]
    n = jb.shape[0]
    for i in range(n):
        row = 0.0
        for col in range(i, ext[i, 1] + 1):
            row += abs(ab[i, col - i + kl])
        u[i] = row
    norm_w = norm_lu = 0.0
    for i in range(n):
        row = 0.0
        for d in range(kl + ku + 1):
            if 0 <= i + d - kl < n:
                row += abs((1.0 if d == kl else 0.0) - scale * jb[i, d])
        norm_w = max(norm_w, row)
        row = u[i]
        for d in range(max(0, kl - i), kl):
            row += abs(ab[i, d]) * u[i + d - kl]
        norm_lu = max(norm_lu, row)
    growth = norm_lu / norm_w
    return growth if math.isfinite(growth) else math.inf


@njit(cache=True, error_model="numpy")
def band_solve(lu: BandLU, b) -> None:
    """Solve W·x = b in place with the factors of :func:`band_factor` (column-oriented)."""
    piv, lm, uc, ext, dinv = lu.piv, lu.lm, lu.uc, lu.ext, lu.dinv
    n = b.shape[0]
    if lu.info[2] == 0:
        for k in range(n):
            bk = b[k]
            row = lm[k]
            for i in range(ext[k, 0]):
                b[k + 1 + i] -= row[i] * bk
    else:
        for k in range(n):
            p = piv[k]
            if p != k:
                tmp = b[k]
                b[k] = b[p]
                b[p] = tmp
            bk = b[k]
            row = lm[k]
            for i in range(ext[k, 0]):
                b[k + 1 + i] -= row[i] * bk
    for k in range(n - 1, -1, -1):
        xk = b[k] * dinv[k]
        b[k] = xk
        col = uc[k]
        for m in range(ext[k, 2]):
            b[k - 1 - m] -= col[m] * xk
