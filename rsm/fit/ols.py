"""QR-based least squares, with cheap column removal for backward elimination.

A fit keeps the triangular factor ``R`` of ``X = QR`` and ``Qᵀy``; every
quantity the ANOVA needs (coefficients, residual SS, the unscaled covariance
``(XᵀX)⁻¹ = R⁻¹R⁻ᵀ`` and therefore every single-term partial SS) follows from
these p×p pieces. Removing a column re-triangularises ``R`` without the
column (a p×(p−1) problem) instead of refitting the n×p matrix, which is what
makes elimination over a cubic in five factors fast.

Examples
--------
>>> import numpy as np
>>> x = np.array([-1.0, 0.0, 1.0, 2.0])
>>> X = np.column_stack([np.ones(4), x])
>>> ls = LeastSquares.fit(X, 1.0 + 2.0 * x)
>>> np.round(ls.beta, 12).tolist(), round(ls.sse, 12)
([1.0, 2.0], 0.0)
>>> ls.drop(1).beta.round(12).tolist()
[2.0]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from rsm.errors import RsmError


@dataclass(frozen=True)
class LeastSquares:
    """An ordinary least-squares fit held as ``R``, ``Qᵀy`` and the residual SS.

    ``columns`` are the indices of the original model-matrix columns that the
    fit contains, in order (they change as columns are dropped).
    """

    r: np.ndarray
    qty: np.ndarray
    sse: float
    n: int
    columns: tuple[int, ...]

    @classmethod
    def fit(
        cls, X: np.ndarray, y: np.ndarray, columns: Sequence[int] | None = None
    ) -> LeastSquares:
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float)
        n, p = X.shape
        if n < p:
            raise RsmError(f"{n} runs cannot estimate {p} coefficients; add runs or drop terms")
        q, r = np.linalg.qr(X, mode="reduced")
        qty = q.T @ y
        resid = y - q @ qty
        cols = tuple(range(p)) if columns is None else tuple(columns)
        return cls(r=r, qty=qty, sse=float(resid @ resid), n=n, columns=cols)

    @property
    def p(self) -> int:
        return self.r.shape[1]

    @property
    def df_resid(self) -> int:
        return self.n - self.p

    @property
    def beta(self) -> np.ndarray:
        return scipy.linalg.solve_triangular(self.r, self.qty)

    @property
    def r_inverse(self) -> np.ndarray:
        return scipy.linalg.solve_triangular(self.r, np.eye(self.p))

    def cov_unscaled(self) -> np.ndarray:
        """``(XᵀX)⁻¹``."""
        ri = self.r_inverse
        return ri @ ri.T

    def partial_ss(self) -> np.ndarray:
        """Type III SS of every single column: ``β_j² / [(XᵀX)⁻¹]_jj``."""
        ri = self.r_inverse
        return self.beta**2 / np.einsum("ij,ij->i", ri, ri)

    def group_ss(self, idx: Sequence[int]) -> float:
        """Type III SS of a group of columns (a multi-df effect such as blocks)."""
        idx = list(idx)
        if not idx:
            return 0.0
        v = self.cov_unscaled()[np.ix_(idx, idx)]
        b = self.beta[idx]
        return float(b @ np.linalg.solve(v, b))

    def drop(self, position: int) -> LeastSquares:
        """The fit without the column at ``position`` (an index into ``columns``)."""
        r_del = np.delete(self.r, position, axis=1)
        q2, r2 = np.linalg.qr(r_del, mode="complete")
        qty2 = q2.T @ self.qty
        p1 = self.p - 1
        cols = self.columns[:position] + self.columns[position + 1:]
        return LeastSquares(
            r=r2[:p1], qty=qty2[:p1], sse=self.sse + float(qty2[p1] ** 2), n=self.n, columns=cols
        )
