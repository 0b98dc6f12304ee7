"""Issue 15, fit inputs and model files: wrong data is refused or warned about, never fitted.

Each test is named after the guarantee it checks (docs/guarantees.md lists them).
"""

import json

import numpy as np
import pandas as pd
import pytest

import rsm
from rsm import RsmError
from rsm.cli.main import main
from rsm.factors import Factor
from rsm.limits import raised
from rsm.model import ResponseModel

X = np.linspace(0.0, 10.0, 12)
F = [Factor("x", 0, 10, "s")]


def _model(**extra):
    base = {"schema": "drillrsm.model/1", "response": {"name": "y", "unit": "N"},
            "factors": [{"name": "Time", "low": 0, "high": 10, "unit": "s"}],
            "terms": ["Intercept", "Time"],
            "coefficients": {"coded": {"Intercept": 1.0, "Time": 2.0}}}
    base.update(extra)
    return base


def test_a_constant_response_is_refused_not_given_a_negative_model_ss():
    data = pd.DataFrame({"x": X, "y": 3.0})
    with pytest.raises(RsmError, match="'y' has no variation .*every run is 3"):
        rsm.fit(data, "y", F, model="linear")


def test_a_response_whose_squares_overflow_is_a_clean_error():
    data = pd.DataFrame({"x": X, "y": np.r_[X[:-1], 1e308]})
    with pytest.raises(RsmError, match="data row 12 is 1e\\+308"):
        rsm.fit(data, "y", F, model="linear")


def test_a_factor_cannot_also_be_the_response():
    # fitted, x ~ x would give R² = 1 exactly
    with pytest.raises(RsmError, match="'x' is both a factor and the response"):
        rsm.fit(pd.DataFrame({"x": X}), "x", F, model="linear")


def test_a_repeated_column_in_a_fit_table_is_refused(tmp_path, capsys):
    frame = pd.DataFrame(np.column_stack([X, X, 2 * X]), columns=["x", "y", "y"])
    with pytest.raises(RsmError, match="'y' appears 2 times"):
        rsm.fit(frame, "y", F, model="linear")
    path = tmp_path / "dup.csv"
    frame.to_csv(path, index=False)  # pandas would read the second copy as 'y.1'
    assert main(["fit", str(path), "--response", "y", "--factor", "x:0:10:s",
                 "-o", str(tmp_path / "m.json")]) == 2
    assert "'y' appears 2 times" in capsys.readouterr().err


def test_data_crowded_into_a_sliver_of_the_factor_box_warn_of_a_unit_slip():
    rng = np.random.default_rng(1)
    dmin_m = rng.uniform(0.0, 0.0365, 20)  # metres, against a box declared in mm
    data = pd.DataFrame({"dmin": dmin_m, "y": 1e3 * dmin_m + rng.normal(size=20)})
    with pytest.warns(UserWarning, match="'dmin': the data span .* are they in another unit"):
        rsm.fit(data, "y", [Factor("dmin", 0, 36.5, "mm")], model="linear")


def test_an_empty_csv_is_a_clean_error(tmp_path, capsys):
    (tmp_path / "empty.csv").write_text("")
    assert main(["fit", str(tmp_path / "empty.csv"), "--response", "y", "--factor", "x:0:1",
                 "-o", str(tmp_path / "m.json")]) == 2
    assert "the file is empty" in capsys.readouterr().err


def test_a_term_above_the_degree_limit_is_refused_with_its_degree_and_the_limit():
    data = pd.DataFrame({"x": X, "y": X**2})
    with pytest.raises(RsmError, match="'x\\^400' has degree 400, above the term_degree limit "
                       "of 12.*DRILLRSM_MAX_DEGREE=400"):
        rsm.fit(data, "y", F, model=["x^400"])


def test_codegen_of_time_to_the_100000_is_refused_before_expanding(tmp_path, capsys):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(_model(terms=None, coefficients={
        "actual": {"Intercept": 1.0, "Time^100000": 2.0}})))
    assert main(["codegen", str(path), "--target", "python"]) == 2
    assert "has degree 1e+05, above the term_degree limit" in capsys.readouterr().err


def test_a_raised_degree_limit_gives_an_overflow_as_a_clean_error():
    # coded ((t - 9e6)/1e6)^350 has the actual constant 9^350 = 1e334: beyond a float
    with raised(term_degree=350), pytest.raises(RsmError, match="overflow a float"):
        ResponseModel(factors=(Factor("t", 8e6, 1e7),), response="y",
                      terms=("Intercept", "t^350"),
                      coefficients_coded={"Intercept": 1.0, "t^350": 1.0})


def test_a_boolean_coefficient_is_refused_as_the_schema_says():
    d = _model(coefficients={"actual": {"Intercept": True, "Time": 2.0}}, terms=None)
    with pytest.raises(RsmError, match="coefficient of 'Intercept' is not a number: True"):
        ResponseModel.from_dict(d)


def test_a_model_without_coefficients_is_a_clean_error():
    with pytest.raises(RsmError, match="has no terms"):
        ResponseModel.from_dict(_model(terms=None, coefficients={"actual": {}}))


def test_a_deeply_nested_model_file_is_a_clean_error(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text('{"schema": "drillrsm.model/1", "notes": ' + "[" * 100_000
                    + "]" * 100_000 + "}")
    with pytest.raises(RsmError, match="nested too deeply"):
        ResponseModel.load(path)


@pytest.mark.parametrize("cov, why", [
    ([[float("nan"), 0.0], [0.0, 1.0]], "NaN or infinite"),
    ([[1.0, 0.0], [0.0]], "must be a 2×2 matrix"),
    ([[1.0, 0.5], [0.0, 1.0]], "not symmetric"),
    ([[-1.0, 0.0], [0.0, 1.0]], "not positive semi-definite"),
    ([[1.0, 2.0], [2.0, 1.0]], "not positive semi-definite"),  # eigenvalues 3 and -1
    ([[1e300, 0.0], [0.0, 1.0]], "beyond 1e\\+100"),
])
def test_a_covariance_is_finite_symmetric_and_positive_semi_definite(cov, why):
    with pytest.raises(RsmError, match=why):
        ResponseModel.from_dict(_model(covariance_coded=cov))


def test_a_fitted_covariance_passes_its_own_check():
    data = pd.DataFrame({"x": X, "y": 1 + 2 * X + np.sin(X)})
    model = rsm.fit(data, "y", F, model="quadratic").model
    cov = np.array(model.covariance_coded)
    assert np.all(np.linalg.eigvalsh(cov) >= 0)  # σ²(XᵀX)⁻¹ is positive definite
    assert ResponseModel.from_dict(model.to_dict()).covariance_coded == model.covariance_coded


@pytest.mark.parametrize("name", ["a\n", "dmin\n", "x y", "2x", ""])
def test_names_are_matched_in_full(name):
    with pytest.raises(RsmError, match="is not an identifier"):
        Factor(name, 0, 1)


def test_a_boolean_factor_limit_is_refused():
    with pytest.raises(RsmError, match="low/high must be numbers"):
        Factor("x", False, 1)


def test_a_sqrt_model_predicting_a_negative_eta_warns_instead_of_squaring_silently():
    from rsm.errors import BackTransformWarning

    m = ResponseModel(factors=(Factor("x", 0, 1),), response="y", terms=("Intercept", "x"),
                      transform=rsm.Transform("sqrt"),
                      coefficients_actual={"Intercept": 1.0, "x": -3.0})
    with pytest.warns(BackTransformWarning, match="η = -2, outside the range of sqrt"):
        y = m.predict({"x": [0.0, 1.0]})
    assert y.tolist() == [1.0, 4.0]  # (1 - 3·1)² = 4: what the warning is about
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", BackTransformWarning)
        m.predict({"x": [0.0, 0.3]})  # η = 1 and 0.1: inside the range, no warning
