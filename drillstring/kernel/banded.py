"""Band Jacobian by coloured finite differences and band LU with partial pivoting.

The element-major state order (:mod:`drillstring.kernel.layout`) makes the
Jacobian banded with ``kl`` sub- and ``ku`` super-diagonals; columns
``kl + ku + 1`` apart never share a row, so one right-hand-side evaluation
differentiates all of them at once (about 70 evaluations for 402 states
instead of 402).

Storage: a band matrix ``J`` is ``jb[i, j - i + kl]`` for ``-kl <= j - i <= ku``;
the LU factors live in ``ab`` of width ``2·kl + ku + 1`` (room for the fill-in
of row interchanges, LAPACK ``gbtrf`` style, row-wise).
"""

from __future__ import annotations

from numba import njit

from drillstring.kernel.rhs import rhs


@njit(cache=True)
def band_jacobian(t: float, y, f0, model, kl: int, ku: int, jb, ytmp, ftmp, empty) -> int:
    """Fill ``jb`` with ∂f/∂y at (t, y) given f0 = f(t, y); returns the rhs evaluations used."""
    n = y.shape[0]
    width = kl + ku + 1
    for i in range(n):
        ytmp[i] = y[i]
    for c in range(min(width, n)):
        for j in range(c, n, width):
            ytmp[j] = y[j] + 1.0e-8 * max(abs(y[j]), 1.0e-2)
        rhs(t, ytmp, ftmp, model, empty)
        for j in range(c, n, width):
            dj = ytmp[j] - y[j]
            for i in range(max(0, j - ku), min(n, j + kl + 1)):
                jb[i, j - i + kl] = (ftmp[i] - f0[i]) / dj
            ytmp[j] = y[j]
    return min(width, n)


@njit(cache=True)
def band_factor(jb, scale: float, kl: int, ku: int, ab, piv, lm) -> bool:
    """LU-factor W = I − scale·J into ``ab``/``piv``; False if W is singular.

    The multipliers of column k are also kept contiguously in ``lm[k]`` (n × kl) for a
    cache-friendly forward substitution.
    """
    n = jb.shape[0]
    wide = 2 * kl + ku + 1
    for i in range(n):
        for d in range(wide):
            ab[i, d] = 0.0
        for d in range(kl + ku + 1):
            j = i + d - kl
            if 0 <= j < n:
                ab[i, d] = -scale * jb[i, d]
        ab[i, kl] += 1.0
    for k in range(n):
        last = min(n - 1, k + kl)
        p = k
        big = abs(ab[k, kl])
        for i in range(k + 1, last + 1):
            v = abs(ab[i, k - i + kl])
            if v > big:
                big, p = v, i
        piv[k] = p
        if big == 0.0:
            return False
        hi = min(n - 1, k + kl + ku)
        if p != k:
            for col in range(k, hi + 1):
                a = ab[k, col - k + kl]
                ab[k, col - k + kl] = ab[p, col - p + kl]
                ab[p, col - p + kl] = a
        pivot = ab[k, kl]
        for i in range(k + 1, last + 1):
            m = ab[i, k - i + kl] / pivot
            ab[i, k - i + kl] = m
            lm[k, i - k - 1] = m
            if m != 0.0:
                for col in range(k + 1, hi + 1):
                    ab[i, col - i + kl] -= m * ab[k, col - k + kl]
    return True


@njit(cache=True)
def band_solve(ab, piv, lm, kl: int, ku: int, b) -> None:
    """Solve W·x = b in place with the factors of :func:`band_factor`."""
    n = b.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        bk = b[k]
        if bk != 0.0:
            for i in range(k + 1, min(n, k + kl + 1)):
                b[i] -= lm[k, i - k - 1] * bk
    for k in range(n - 1, -1, -1):
        s = b[k]
        for col in range(k + 1, min(n, k + kl + ku + 1)):
            s -= ab[k, col - k + kl] * b[col]
        b[k] = s / ab[k, kl]
