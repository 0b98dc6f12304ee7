"""The shortcuts that make rsm.fit fast give the answers of the general code they bypass."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rsm.estimability import alias_check
from rsm.fit.inputs import csv_text
from rsm.fit.modelspace import clearly_full_rank
from rsm.terms import model_matrix, model_terms

NAMES = ("a", "b", "c")


def _matrices():
    rng = np.random.default_rng(11)
    cube = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    yield model_matrix(rng.uniform(-1, 1, (30, 3)), model_terms("cubic", NAMES)), True
    yield model_matrix(cube, model_terms("2fi", NAMES)), True
    # a two-level factorial cannot estimate squares: x^2 equals the intercept
    yield model_matrix(cube, model_terms("quadratic", NAMES)), False
    X = model_matrix(rng.uniform(-1, 1, (12, 3)), model_terms("linear", NAMES))
    # a column 1e-11 (relative) off a combination of the others: aliased for alias_check
    near = X[:, 1] + X[:, 2] + 1e-11 * rng.normal(size=12)
    yield np.column_stack([X, near]), False
    yield np.column_stack([X, np.zeros(12)]), False
    yield model_matrix(rng.uniform(-1, 1, (8, 3)), model_terms("quadratic", NAMES)), False


@pytest.mark.parametrize("X,full", list(_matrices()))
def test_full_rank_shortcut_agrees_with_alias_check(X, full):
    labels = [f"c{j}" for j in range(X.shape[1])]
    report = alias_check(X, labels)
    assert (not report.aliased) == full
    # on these clear-cut cases the shortcut decides; near the threshold it defers (False)
    assert clearly_full_rank(X) == full


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.floats(allow_nan=False), st.integers(-2**63, 2**63 - 1),
                       st.floats(allow_nan=True, allow_infinity=True)),
             min_size=1, max_size=12),
    st.sampled_from([["x", "n"], ["n", "x", "z"], ["z"], ["x y", "z"]]),
)
def test_csv_text_is_pandas_to_csv(rows, columns):
    # the data hash in the model file (provenance.data_sha256) is taken of this text
    names = ["x y" if "x y" in columns else "x", "n", "z"]
    frame = pd.DataFrame(rows, columns=names).astype({"n": np.int64})
    assert csv_text(frame, columns) == frame.to_csv(index=False, columns=columns)


def test_csv_text_falls_back_for_other_columns():
    frame = pd.DataFrame({"a": [1.5, 2.0], "b": ["p,q", 'r"s'], "c": [True, False]})
    for cols in (["a", "b"], ["a", "c"], ["b"]):
        assert csv_text(frame, cols) == frame.to_csv(index=False, columns=cols)
