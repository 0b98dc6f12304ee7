"""Bad input raises rsm.RsmError naming the column/row and the fix; PRESS is undefined
(not a number) when a run has leverage 1."""

import numpy as np
import pandas as pd
import pytest

import rsm

F = [rsm.Factor("A", 0, 10, "Pa"), rsm.Factor("B", -1, 1)]


def frame(n=12, seed=0):
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(0, 10, n), rng.uniform(-1, 1, n)
    return pd.DataFrame({"A": a, "B": b, "y": 3 + 0.2 * a + b + rng.normal(0, 0.1, n)})


@pytest.mark.parametrize("mutate,match", [
    (lambda d: d.drop(columns="B"), r"factor column 'B' is not in the data"),
    (lambda d: d.drop(columns="y"), r"response column 'y' is not in the data"),
    (lambda d: d.assign(A=d["A"].astype(object).where(d.index != 3, "n/a")),
     r"factor column 'A': data row 4 is not a finite number \('n/a'\)"),
    (lambda d: d.assign(y=d["y"].where(d.index != 5)),
     r"response column 'y': data row 6 is missing"),
    (lambda d: d.assign(A=d["A"].where(d.index != 2, 25.0)),
     r"factor column 'A': data row 3 has 25.*allowed: 2"),
])
def test_bad_data_names_column_and_row(mutate, match):
    with pytest.raises(rsm.RsmError, match=match):
        rsm.fit(mutate(frame()), "y", F, model="linear")


def test_fewer_runs_than_terms():
    with pytest.raises(rsm.RsmError, match=r"5 runs for 6 model coefficients.*add at least "
                       r"2 run\(s\)"):
        rsm.fit(frame(5), "y", F, model="quadratic")


def test_transform_undefined_for_the_data():
    d = frame().assign(y=lambda x: x["y"] - 3.5)
    with pytest.raises(rsm.RsmError, match=r"response column 'y'.*choose a constant k"):
        rsm.fit(d, "y", F, model="linear", transform=rsm.Transform("ln"))
    assert rsm.fit(d, "y", F, model="linear", transform=rsm.Transform("ln", k=10)).terms


def test_bad_options():
    with pytest.raises(rsm.RsmError, match="unknown model"):
        rsm.fit(frame(), "y", F, model="quartic")
    with pytest.raises(rsm.RsmError, match="unknown select"):
        rsm.fit(frame(), "y", F, select="sideways")
    with pytest.raises(rsm.RsmError, match="unknown hierarchy"):
        rsm.fit(frame(), "y", F, select="backward", hierarchy="sometimes")
    with pytest.raises(rsm.RsmError, match="block column 'blk' is not in the data"):
        rsm.fit(frame(), "y", F, block="blk")
    with pytest.raises(rsm.RsmError, match="single level"):
        rsm.fit(frame().assign(blk=1), "y", F, block="blk")


def test_design_alpha_sets_the_range_check():
    class CCD:  # anything with .factors and a numeric .alpha, as rsm.Design has
        factors = tuple(F)
        alpha = 1.2

    d = frame().assign(B=lambda x: x["B"].where(x.index != 0, 1.5))
    with pytest.raises(rsm.RsmError, match="allowed: 1.2"):
        rsm.fit(d, "y", CCD(), model="linear")
    assert rsm.fit(d, "y", F, model="linear").terms == ["Intercept", "A", "B"]


def test_press_undefined_when_a_leverage_is_one():
    # A run alone at its level of A, fitted by the A^2 column exactly: h = 1 there.
    d = pd.DataFrame({"A": [0.0, 0, 0, 10, 10, 10, 5], "B": [-1, 0, 1, -1, 0, 1, 0.0],
                      "y": [1.0, 1.2, 0.9, 2.0, 2.1, 1.8, 3.0]})
    res = rsm.fit(d, "y", F, model=["A", "B", "A^2"])
    assert res.diagnostics["leverage"].iloc[6] == pytest.approx(1.0)
    assert res.stats["press"] is None and res.stats["pred_r2"] is None
    text = str(res)
    assert "Predicted R²         undefined" in text and "leverage 1 at run(s) [7]" in text


def test_too_few_runs_names_what_to_do_for_the_model_at_hand():
    # issue 23: a 2-run linear fit suggested "a smaller model (e.g. quadratic)"
    data = pd.DataFrame({"a": [0.0, 1.0], "b": [0.0, 1.0], "y": [1.0, 2.0]})
    with pytest.raises(rsm.RsmError, match=r"2 runs for 3 model coefficients .* add at least "
                       r"2 run\(s\), or choose a model with at most 1 coefficient"):
        rsm.fit(data, "y", [rsm.Factor("a", 0, 1), rsm.Factor("b", 0, 1)], model="linear")
