"""Which model terms a set of runs can estimate, and what the others are aliased with.

One implementation serves design evaluation (``rsm.evaluate``), model-space
construction (``reduced-cubic``) and fitting, so a rank-deficient matrix is
never fitted silently anywhere.

Columns are examined in model order (lower-order terms first) by a QR
factorisation: a column whose component orthogonal to the columns kept before
it is negligible is aliased with them and dropped, so it is always the
higher-order term that goes — what Design-Expert reports as "aliased".

Examples
--------
>>> import numpy as np
>>> x = np.array([-1.0, 1.0, -1.0, 1.0])
>>> X = np.column_stack([np.ones(4), x, x**2])   # x^2 == intercept on a 2-level design
>>> rep = alias_check(X, ["Intercept", "x", "x^2"])
>>> rep.kept, list(rep.aliased)
(['Intercept', 'x'], ['x^2'])
>>> rep.aliased["x^2"]
[('Intercept', 1.0)]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

#: A column is aliased when its residual norm, relative to its own norm, is below this.
RELATIVE_TOL = 1e-9


@dataclass
class AliasReport:
    """Result of :func:`alias_check`.

    ``kept`` are the estimable labels in the given order; ``aliased`` maps each
    dropped label to ``[(kept_label, coefficient), ...]`` — the linear
    combination of kept columns that equals it on these runs.
    """

    kept: list[str]
    aliased: dict[str, list[tuple[str, float]]] = field(default_factory=dict)
    kept_index: list[int] = field(default_factory=list)

    def describe(self) -> str:
        """Design-Expert-like alias list, one line per aliased term."""
        if not self.aliased:
            return "no aliased terms"
        lines = []
        for term, combo in self.aliased.items():
            rhs = " ".join(f"{c:+.4g} {t}" for t, c in combo) or "0 (column is zero)"
            lines.append(f"[{term}] = {rhs}")
        return "\n".join(lines)


def alias_check(X: np.ndarray, labels: Sequence[str], tol: float = RELATIVE_TOL) -> AliasReport:
    """Split the columns of a model matrix into estimable and aliased terms.

    Parameters
    ----------
    X:
        (n, p) model matrix, columns in model order (intercept first).
    labels:
        One label per column.
    tol:
        Relative residual-norm threshold below which a column counts as a
        linear combination of the columns kept before it.
    """
    X = np.asarray(X, dtype=float)
    labels = list(labels)
    kept_idx: list[int] = []
    q_cols: list[np.ndarray] = []
    for j in range(X.shape[1]):
        col = X[:, j]
        norm = np.linalg.norm(col)
        resid = col.copy()
        for _ in range(2):  # two Gram–Schmidt passes: numerically a QR step
            for q in q_cols:
                resid -= (q @ resid) * q
        r = np.linalg.norm(resid)
        if norm > 0 and r > tol * norm:
            kept_idx.append(j)
            q_cols.append(resid / r)
    report = AliasReport(kept=[labels[i] for i in kept_idx], kept_index=kept_idx)
    dropped = [j for j in range(X.shape[1]) if j not in set(kept_idx)]
    if dropped:
        Xk = X[:, kept_idx]
        coef = scipy.linalg.lstsq(Xk, X[:, dropped])[0] if kept_idx else np.zeros((0, len(dropped)))
        for m, j in enumerate(dropped):
            combo = [
                (labels[kept_idx[i]], float(np.round(c, 10)))
                for i, c in enumerate(coef[:, m]) if abs(c) > 1e-8
            ]
            report.aliased[labels[j]] = combo
    return report
