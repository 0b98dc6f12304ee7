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
def band_factor(jb, scale: float, kl: int, ku: int, ab, piv, lm, uc, ext) -> bool:
    """LU-factor W = I − scale·J into ``ab``/``piv``; False if W is singular.

    For cache-friendly, vectorisable solves the multipliers of column k are also kept
    contiguously in ``lm[k]`` (n × kl) and the column k of U above the diagonal, upwards,
    in ``uc[k]`` (n × (kl + ku)). ``ext[k, 0]`` is the number of multipliers of column k
    up to its last nonzero, ``ext[k, 1]`` the last nonzero column of row k of U and
    ``ext[k, 2]`` the length of column k of U up to its topmost nonzero: the fill stays
    well inside the band (about half of it), and the elimination and the solves skip the
    structural zeros beyond these extents (exactly, not approximately).
    """
    n = jb.shape[0]
    wide = 2 * kl + ku + 1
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
        piv[k] = p
        if big == 0.0:
            return False
        if p != k:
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


@njit(cache=True)
def band_solve(ab, piv, lm, uc, ext, kl: int, b) -> None:
    """Solve W·x = b in place with the factors of :func:`band_factor` (column-oriented)."""
    n = b.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        bk = b[k]
        if bk != 0.0:
            row = lm[k]
            for i in range(ext[k, 0]):
                b[k + 1 + i] -= row[i] * bk
    for k in range(n - 1, -1, -1):
        xk = b[k] / ab[k, kl]
        b[k] = xk
        col = uc[k]
        for m in range(ext[k, 2]):
            b[k - 1 - m] -= col[m] * xk
