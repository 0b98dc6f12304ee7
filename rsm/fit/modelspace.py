"""Model spaces and the model matrix of a fit: intercept, block columns, terms.

Named spaces are those of :func:`rsm.terms.model_terms` plus ``reduced-cubic``:
the full cubic minus the terms these runs cannot estimate. Whatever the space,
aliased terms are found by :func:`rsm.estimability.alias_check` (rank by QR),
reported with their aliases and removed before fitting; only for
``reduced-cubic`` is that the expected outcome, otherwise a warning says so.

Examples
--------
>>> import numpy as np
>>> x = np.array([[-1.0, -1], [1, -1], [-1, 1], [1, 1], [0, 0]])
>>> space = build(x, np.zeros((5, 0)), ("A", "B"), "reduced-cubic")
>>> space.term_labels
['Intercept', 'A', 'B', 'A*B', 'A^2']
>>> sorted(space.aliased)[:3]
['A*B^2', 'A^2*B', 'A^3']
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from rsm.errors import RsmError
from rsm.estimability import RELATIVE_TOL, alias_check
from rsm.terms import Term, model_matrix, model_terms, term_label

NAMED = ("mean", "linear", "2fi", "quadratic", "cubic", "reduced-cubic")
#: Margin over alias_check's threshold within which :func:`clearly_full_rank` defers to it.
FULL_RANK_MARGIN = 1e3


@dataclass(frozen=True)
class ModelSpace:
    """The estimable columns: ``X = [Intercept | blocks | terms]``.

    ``terms`` are exponent tuples (intercept first); ``n_block`` block columns
    sit right after the intercept; ``aliased`` maps each removed term to its
    aliases.
    """

    X: np.ndarray
    terms: list[Term]
    names: tuple[str, ...]
    n_block: int
    aliased: dict[str, list[tuple[str, float]]] = field(default_factory=dict)

    @cached_property
    def term_labels(self) -> list[str]:
        """Labels of ``terms`` (``Intercept`` first)."""
        return [cached_label(t, self.names) for t in self.terms]

    @cached_property
    def labels(self) -> list[str]:
        """Labels of the columns of ``X``: the terms with ``Block[j]`` after the intercept."""
        labels = self.term_labels
        return labels[:1] + [f"Block[{j + 1}]" for j in range(self.n_block)] + labels[1:]

    def term_column(self, i: int) -> int:
        """Column of ``terms[i]`` in ``X``."""
        return 0 if i == 0 else i + self.n_block

    @property
    def block_columns(self) -> list[int]:
        """Columns of ``X`` holding the block effects."""
        return list(range(1, 1 + self.n_block))

    def subset(self, keep: Sequence[int]) -> ModelSpace:
        """The space with only ``terms[i]`` for ``i`` in ``keep`` (0, the intercept, first)."""
        keep = sorted(set(keep) | {0})
        cols = [self.term_column(i) for i in keep]
        cols = cols[:1] + self.block_columns + cols[1:]
        return ModelSpace(
            X=self.X[:, cols], terms=[self.terms[i] for i in keep], names=self.names,
            n_block=self.n_block, aliased=self.aliased,
        )


def candidate_terms(model: str | Sequence[str], names: Sequence[str]) -> list[Term]:
    """Terms of a model space before the estimability check."""
    key = model.strip().lower() if isinstance(model, str) else None
    if key not in NAMED:
        return model_terms(model, names)
    return list(_named_terms("cubic" if key == "reduced-cubic" else key, tuple(names)))


@functools.lru_cache(maxsize=64)
def _named_terms(key: str, names: tuple[str, ...]) -> tuple[Term, ...]:
    # enumerating and sorting every monomial is a noticeable part of a small fit
    return tuple(model_terms(key, names))


#: :func:`rsm.terms.term_label`, memoised (labels are rebuilt for every subset of a space).
cached_label = functools.lru_cache(maxsize=4096)(term_label)


def build(
    coded: np.ndarray, blocks: np.ndarray, names: Sequence[str], model: str | Sequence[str],
    warn: bool = True,
) -> ModelSpace:
    """Model matrix of the estimable part of ``model`` on these runs.

    ``warn`` (default) warns when terms of a model other than ``reduced-cubic`` are aliased.
    """
    names = tuple(names)
    terms = candidate_terms(model, names)
    n_block = blocks.shape[1]
    term_x = model_matrix(coded, terms)
    X = np.column_stack([term_x[:, :1], blocks, term_x[:, 1:]])
    space = ModelSpace(X=X, terms=terms, names=names, n_block=n_block)
    if clearly_full_rank(X):
        return space
    report = alias_check(X, space.labels)
    bad_blocks = [lbl for lbl in report.aliased if lbl.startswith("Block[") or lbl == "Intercept"]
    if bad_blocks:
        raise RsmError(
            f"the block columns are aliased with the intercept ({bad_blocks}); a block needs runs "
            "of its own and the blocks must not be confounded with each other"
        )
    if not report.aliased:
        return space
    keep = [i for i, t in enumerate(terms) if term_label(t, names) not in report.aliased]
    if warn and not (isinstance(model, str) and model.lower() == "reduced-cubic"):
        warnings.warn(
            f"{len(report.aliased)} term(s) of the {model if isinstance(model, str) else 'given'} "
            f"model are aliased on these runs and were removed: {list(report.aliased)}; "
            "see FitResult.aliased",
            UserWarning,
            stacklevel=3,
        )
    reduced = space.subset(keep)
    return ModelSpace(
        X=reduced.X, terms=reduced.terms, names=names, n_block=n_block,
        aliased=dict(report.aliased),
    )


def clearly_full_rank(X: np.ndarray) -> bool:
    """True when :func:`rsm.estimability.alias_check` would keep every column of ``X``.

    ``alias_check`` keeps column ``j`` when its component orthogonal to the
    kept columns before it is above ``RELATIVE_TOL`` times its norm. While
    nothing has been dropped that component's norm is ``|R_jj|`` of the
    unpivoted QR of ``X``, so one LAPACK QR settles the common full-rank case;
    a column within ``FULL_RANK_MARGIN`` of the threshold (or a zero column)
    leaves the decision to ``alias_check`` itself.

    >>> x = np.array([-1.0, 1.0, -1.0, 1.0])
    >>> clearly_full_rank(np.column_stack([np.ones(4), x])), clearly_full_rank(
    ...     np.column_stack([np.ones(4), x, x**2]))
    (True, False)
    """
    n, p = X.shape
    if n < p:
        return False
    r = np.linalg.qr(X, mode="r")
    norms = np.linalg.norm(X, axis=0)
    return bool(np.all(np.abs(np.diag(r)) > FULL_RANK_MARGIN * RELATIVE_TOL * norms))
