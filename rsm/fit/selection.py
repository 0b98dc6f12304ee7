"""Term selection: backward, forward and stepwise by p-value; backward by AICc or BIC.

Hierarchy modes (Design-Expert's dialog):

* ``"enforce"`` — a term may leave only when no remaining term contains it
  (``tau`` stays while ``dmin*tau^2`` stays); such terms are marked
  "hierarchy" when they would otherwise have gone;
* ``"restore"`` — eliminate freely, then add back what hierarchy needs
  (those terms are marked "hierarchy");
* ``"none"`` — no hierarchy at all.

Blocks and the intercept are never candidates. Backward steps downdate one QR fit
(:class:`rsm.fit.ols.Elimination`) instead of refitting.

Examples
--------
>>> import numpy as np
>>> from rsm.fit.modelspace import build
>>> rng = np.random.default_rng(1)
>>> x = rng.uniform(-1, 1, (30, 2))
>>> z = 1 + 2 * x[:, 0] + rng.normal(0, 0.1, 30)
>>> space = build(x, np.zeros((30, 0)), ("A", "B"), "quadratic")
>>> sel = select_terms(space, z, "backward")
>>> [space.term_labels[i] for i in sel.keep]
['Intercept', 'A']
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.special

from rsm.errors import RsmError
from rsm.fit.modelspace import ModelSpace
from rsm.fit.ols import Elimination, LeastSquares
from rsm.terms import Term, parents

METHODS = (None, "backward", "forward", "stepwise", "aicc", "bic")
HIERARCHY = ("enforce", "restore", "none")


@dataclass
class Selection:
    """Kept term indices (into ``space.terms``), the step history and hierarchy-only terms."""

    keep: list[int]
    steps: list[dict] = field(default_factory=list)
    hierarchy: list[int] = field(default_factory=list)


def information_criterion(sse: float, n: int, p: int, kind: str) -> float:
    """AICc or BIC of a Gaussian linear model with ``p`` coefficients (σ² counted too).

    >>> bic = [information_criterion(2.0, 20, p, "bic") for p in (2, 3)]
    >>> round(bic[1] - bic[0], 6)
    2.995732
    """
    k = p + 1
    m2ll = n * (math.log(2 * math.pi * sse / n) + 1)
    if kind == "bic":
        return m2ll + k * math.log(n)
    return m2ll + 2 * k + (2 * k * (k + 1) / (n - k - 1) if n - k - 1 > 0 else math.inf)


@functools.lru_cache(maxsize=32)
def _containment(terms: tuple[Term, ...]) -> np.ndarray:
    """``contains[i, j]``: term j contains term i (i divides j: a parent of j). Read-only."""
    exps = np.array(terms, dtype=int)
    contains = (exps[:, None, :] <= exps[None, :, :]).all(axis=2)
    np.fill_diagonal(contains, False)
    contains.flags.writeable = False
    return contains


class _Selector:
    def __init__(self, space: ModelSpace, z: np.ndarray, hierarchy: str):
        self.space, self.z, self.hierarchy = space, z, hierarchy
        self.contains = _containment(tuple(space.terms))
        self.steps: list[dict] = []

    def record(self, action: str, i: int, p: float | None, criterion: float | None = None) -> None:
        self.steps.append({
            "step": len(self.steps) + 1, "action": action, "term": self.space.term_labels[i],
            "p": p, "criterion": criterion,
        })

    def eligible_for_removal(self, active: np.ndarray) -> np.ndarray:
        ok = active.copy()
        ok[0] = False
        if self.hierarchy == "enforce":
            ok &= ~(self.contains @ active)  # boolean product: contains an active term
        return ok

    def eligible_for_entry(self, active: np.ndarray) -> np.ndarray:
        ok = ~active
        if self.hierarchy == "enforce":
            ok &= ~self._missing_parent(active)
        return ok

    def _missing_parent(self, active: np.ndarray) -> np.ndarray:
        # A candidate may enter only when every parent present in the space is in the model.
        return (self.contains & ~active[:, None]).any(axis=0)

    def columns(self, active: np.ndarray) -> list[int]:
        cols = [self.space.term_column(i) for i in np.flatnonzero(active)]
        return sorted(cols[:1] + self.space.block_columns + cols[1:])

    def fit(self, active: np.ndarray) -> LeastSquares:
        cols = self.columns(active)
        return LeastSquares.fit(self.space.X[:, cols], self.z, columns=cols)

    def term_f(self, ls: LeastSquares) -> dict[int, float]:
        """Partial F of each term in the fit, keyed by term index."""
        partial = ls.partial_ss()
        ms = ls.sse / ls.df_resid
        col_to_term = {self.space.term_column(i): i for i in range(len(self.space.terms))}
        return {col_to_term[c]: partial[k] / ms for k, c in enumerate(ls.columns)
                if c in col_to_term and c != 0}

    def backward_p(self, active: np.ndarray, alpha_out: float) -> np.ndarray:
        el, pos = self.elimination(active)
        while el.df_resid > 0:
            # this loop runs once per removal: ndarray methods spare numpy's wrapper overhead
            ok = self.eligible_for_removal(active).nonzero()[0]
            if not ok.size:
                break
            f = el.partial_ss(pos[ok]) / (el.sse / el.df_resid)
            worst = int(f.argmin())
            p = float(scipy.special.fdtrc(1, el.df_resid, f[worst]))
            if p <= alpha_out:
                break
            self.remove(el, pos, active, int(ok[worst]))
            self.record("remove", int(ok[worst]), p)
        return active

    def backward_ic(self, active: np.ndarray, kind: str) -> np.ndarray:
        el, pos = self.elimination(active)
        current = information_criterion(el.sse, el.n, el.p, kind)
        while True:
            ok = np.flatnonzero(self.eligible_for_removal(active))
            if not ok.size:
                return active
            sse_after = el.sse + el.partial_ss(pos[ok])
            values = [information_criterion(s, el.n, el.p - 1, kind) for s in sse_after]
            best = int(np.argmin(values))
            if values[best] >= current:
                return active
            current = values[best]
            self.remove(el, pos, active, int(ok[best]))
            self.record("remove", int(ok[best]), None, current)

    def elimination(self, active: np.ndarray) -> tuple[Elimination, np.ndarray]:
        """A downdatable fit of the active terms and each term's position in it (−1: out)."""
        el = Elimination(self.fit(active))
        where = {c: k for k, c in enumerate(el.start_columns)}
        cols = [self.space.term_column(i) for i in range(len(self.space.terms))]
        return el, np.array([where.get(c, -1) for c in cols])

    @staticmethod
    def remove(el: Elimination, pos: np.ndarray, active: np.ndarray, i: int) -> None:
        el.drop(int(pos[i]))
        active[i] = False

    def forward_step(self, active: np.ndarray, alpha_in: float) -> bool:
        best = None
        for i in np.flatnonzero(self.eligible_for_entry(active)):
            trial = active.copy()
            trial[i] = True
            ls = self.fit(trial)
            if ls.df_resid <= 0:
                continue
            f = self.term_f(ls)[int(i)]
            p = float(scipy.special.fdtrc(1, ls.df_resid, f))
            if best is None or p < best[0]:
                best = (p, int(i))
        if best is None or best[0] >= alpha_in:
            return False
        active[best[1]] = True
        self.record("add", best[1], best[0])
        return True

    def removal_step(self, active: np.ndarray, alpha_out: float) -> bool:
        ls = self.fit(active)
        f = self.term_f(ls)
        ok = [int(i) for i in np.flatnonzero(self.eligible_for_removal(active))]
        if not ok or ls.df_resid <= 0:
            return False
        i = min(ok, key=lambda j: f[j])
        p = float(scipy.special.fdtrc(1, ls.df_resid, f[i]))
        if p <= alpha_out:
            return False
        active[i] = False
        self.record("remove", i, p)
        return True

    def restore(self, active: np.ndarray) -> list[int]:
        index = {t: i for i, t in enumerate(self.space.terms)}
        need = {index[q] for i in np.flatnonzero(active) for q in parents(self.space.terms[i])
                if q in index}
        added = sorted(i for i in need if not active[i])
        for i in added:
            active[i] = True
            self.record("restore", i, None)
        return added


def select_terms(
    space: ModelSpace, z: np.ndarray, method: str | None, alpha_in: float = 0.1,
    alpha_out: float = 0.1, hierarchy: str = "enforce",
) -> Selection:
    """Choose the terms of ``space`` to keep (see the module docstring)."""
    if method not in METHODS:
        raise RsmError(f"unknown select={method!r}; use one of {list(METHODS)}")
    if hierarchy not in HIERARCHY:
        raise RsmError(f"unknown hierarchy={hierarchy!r}; use one of {list(HIERARCHY)}")
    for name, a in (("alpha_in", alpha_in), ("alpha_out", alpha_out)):
        if not 0 < a < 1:
            raise RsmError(f"{name} must be between 0 and 1, got {a}")
    t = len(space.terms)
    if method is None:
        return Selection(keep=list(range(t)))
    sel = _Selector(space, z, "none" if hierarchy == "restore" else hierarchy)
    if method in ("forward", "stepwise"):
        if method == "stepwise" and alpha_in > alpha_out:
            raise RsmError(
                f"stepwise needs alpha_in ({alpha_in}) <= alpha_out ({alpha_out}) or it can cycle"
            )
        active = np.zeros(t, bool)
        active[0] = True
        for _ in range(4 * t):
            if not sel.forward_step(active, alpha_in):
                break
            while method == "stepwise" and sel.removal_step(active, alpha_out):
                pass
    else:
        active = np.ones(t, bool)
        if method == "backward":
            sel.backward_p(active, alpha_out)
        else:
            sel.backward_ic(active, method)
    hier: list[int] = []
    if hierarchy == "restore":
        hier = sel.restore(active)
    elif hierarchy == "enforce" and method in ("backward", "forward", "stepwise"):
        ls = sel.fit(active)
        f = sel.term_f(ls)
        needed = sel.contains @ active  # contained in a kept term
        for i, fi in f.items():
            if needed[i] and scipy.special.fdtrc(1, ls.df_resid, fi) > alpha_out:
                hier.append(i)
    return Selection(keep=[int(i) for i in np.flatnonzero(active)], steps=sel.steps,
                     hierarchy=sorted(hier))
