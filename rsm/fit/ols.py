"""QR-based least squares, with cheap column removal for backward elimination.

A fit keeps the triangular factor ``R`` of ``X = QR`` and ``Qᵀy``; every
quantity the ANOVA needs (coefficients, residual SS, the unscaled covariance
``(XᵀX)⁻¹ = R⁻¹R⁻ᵀ`` and therefore every single-term partial SS) follows from
these p×p pieces. Removing a column re-triangularises ``R`` without the
column (a p×(p−1) problem) instead of refitting the n×p matrix, which is what
makes elimination over a cubic in five factors fast (:class:`Elimination`).

Examples
--------
>>> import numpy as np
>>> x = np.array([-1.0, 0.0, 1.0, 2.0])
>>> X = np.column_stack([np.ones(4), x])
>>> ls = LeastSquares.fit(X, 1.0 + 2.0 * x)
>>> np.round(ls.beta, 12).tolist(), round(ls.sse, 12)
([1.0, 2.0], 0.0)
>>> el = Elimination(ls)
>>> el.drop(1)
>>> el.beta.round(12).tolist(), float(round(el.sse, 12))
([2.0], 20.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg
import scipy.linalg.lapack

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
        """QR fit of ``y`` on ``X``; ``columns`` names X's columns (default ``0..p-1``)."""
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
        """Number of coefficients."""
        return self.r.shape[1]

    @property
    def df_resid(self) -> int:
        """Residual degrees of freedom, ``n - p``."""
        return self.n - self.p

    @cached_property
    def r_inverse(self) -> np.ndarray:
        """``R⁻¹`` of the QR factorisation (raises RsmError if R is singular)."""
        inv, info = scipy.linalg.lapack.dtrtri(self.r, lower=0)
        if info != 0:
            raise RsmError("the model matrix is singular; remove aliased terms (rsm.estimability)")
        return inv

    @cached_property
    def beta(self) -> np.ndarray:
        """Least-squares coefficients, in column order."""
        return self.r_inverse @ self.qty

    def cov_unscaled(self) -> np.ndarray:
        """``(XᵀX)⁻¹``."""
        ri = self.r_inverse
        return ri @ ri.T

    def partial_ss(self) -> np.ndarray:
        """Type III SS of every single column: ``β_j² / [(XᵀX)⁻¹]_jj``."""
        ri = self.r_inverse
        return self.beta**2 / np.einsum("ij,ij->i", ri, ri)


class Elimination:
    """β, ``(XᵀX)⁻¹`` and the residual SS of a fit, downdated in O(p²) as columns leave.

    Removing column ``k`` is a Schur-complement step on the QR-derived inverse:
    ``SSE += β_k²/V_kk``, ``β -= V[:, k] β_k/V_kk``, ``V -= V[:, k] V[k, :]/V_kk`` — so a
    backward elimination costs one QR plus O(p²) per step. Removing columns only
    improves the conditioning; the final model is refitted from scratch by QR.
    Columns keep their positions in the starting fit: a removed one is zeroed
    in place (``active`` marks the rest), which spares reallocating V each step.
    """

    def __init__(self, ls: LeastSquares):
        self.v = ls.cov_unscaled()
        self._beta = ls.beta.copy()
        self.sse = ls.sse
        self.n = ls.n
        self.start_columns = ls.columns
        self.active = np.ones(ls.p, bool)
        self._p = ls.p

    @property
    def p(self) -> int:
        """Number of coefficients still in the fit."""
        return self._p

    @property
    def df_resid(self) -> int:
        """Residual degrees of freedom of the current fit."""
        return self.n - self._p

    @property
    def columns(self) -> list[int]:
        """Model-matrix columns still in the fit, in order."""
        return [c for c, a in zip(self.start_columns, self.active, strict=True) if a]

    @property
    def beta(self) -> np.ndarray:
        """Coefficients of the columns still in the fit, in order."""
        return self._beta[self.active]

    def partial_ss(self, positions: np.ndarray) -> np.ndarray:
        """Type III SS (the SSE increase on removal) of the columns at these starting positions."""
        return self._beta[positions] ** 2 / self.v[positions, positions]

    def drop(self, k: int) -> None:
        """Remove the column at position ``k`` of the starting fit."""
        vk = self.v[:, k].copy()
        bk, d = self._beta[k], vk[k]
        self.sse += bk * bk / d
        self._beta -= vk * (bk / d)
        self.v -= vk[:, None] * (vk / d)
        self._beta[k] = 0.0
        self.v[k, :] = 0.0
        self.v[:, k] = 0.0
        self.active[k] = False
        self._p -= 1
