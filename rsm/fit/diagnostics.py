"""Per-run influence diagnostics of a least-squares fit (Design-Expert's "Diagnostics").

Leverage ``h_ii``, internally and externally studentized residuals, Cook's
distance, DFFITS and DFBETAS, on the transformed scale the model is fitted on.
``p`` counts every fitted column (intercept and blocks included). A run with
leverage 1 gets NaN where a quantity divides by ``1 − h_ii``.

Examples
--------
>>> import numpy as np
>>> X = np.column_stack([np.ones(4), [-1.0, -1, 1, 1]])
>>> d = run_diagnostics(X, np.array([1.0, 2.0, 3.0, 5.0]), ["Intercept", "A"])
>>> d["leverage"].round(12).tolist()
[0.5, 0.5, 0.5, 0.5]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import scipy.linalg
import scipy.linalg.lapack


def fitted_and_leverage(X: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fitted values and leverages ``h_ii`` (what the fit statistics need), by QR.

    >>> X = np.column_stack([np.ones(4), [-1.0, -1, 1, 1]])
    >>> [a.round(12).tolist() for a in fitted_and_leverage(X, np.array([1.0, 2.0, 3.0, 5.0]))]
    [[1.5, 1.5, 4.0, 4.0], [0.5, 0.5, 0.5, 0.5]]
    """
    return _qr_fit(X, z)[1:]


def _qr_fit(X: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``R``, fitted values and leverages of the least-squares fit of ``z`` on ``X``."""
    q, r = np.linalg.qr(X, mode="reduced")
    beta = scipy.linalg.solve_triangular(r, q.T @ z)
    return r, X @ beta, np.einsum("ij,ij->i", q, q)


def run_diagnostics(X: np.ndarray, z: np.ndarray, labels: Sequence[str]) -> pd.DataFrame:
    """Diagnostics table, one row per run (index 1..n in data order)."""
    n, p = X.shape
    r, fitted, h = _qr_fit(X, z)
    e = z - fitted
    df = n - p
    s2 = float(e @ e) / df if df > 0 else np.nan
    r_inv = scipy.linalg.lapack.dtrtri(r, lower=0)[0]
    v = r_inv @ r_inv.T
    with np.errstate(divide="ignore", invalid="ignore"):
        one_minus_h = np.where(h < 1 - 1e-10, 1 - h, np.nan)
        internal = e / np.sqrt(s2 * one_minus_h)
        s2_i = (df * s2 - e**2 / one_minus_h) / (df - 1) if df > 1 else np.full(n, np.nan)
        external = e / np.sqrt(s2_i * one_minus_h)
        cooks = internal**2 * h / (p * one_minus_h)
        dffits = external * np.sqrt(h / one_minus_h)
        dfbetas = (X @ v) * (e / one_minus_h)[:, None] / np.sqrt(np.outer(s2_i, np.diag(v)))
    columns = {
        "actual": z, "predicted": fitted, "residual": e, "leverage": h,
        "int_studentized": internal, "ext_studentized": external, "cooks_d": cooks,
        "dffits": dffits,
    }
    columns.update({f"dfbetas[{label}]": dfbetas[:, j] for j, label in enumerate(labels)})
    return pd.DataFrame(columns, index=pd.RangeIndex(1, n + 1, name="run"))
