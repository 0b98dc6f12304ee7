"""ResponseModel: exact coded -> actual conversion, prediction, and the JSON round trip."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rsm import Factor, ResponseModel, RsmError, Transform
from rsm.factors import to_coded
from rsm.terms import model_matrix, model_terms, term_label

CHEM = (Factor("Time", 80, 90, "min"), Factor("Temp", 170, 180, "degC"))
# ChemReact quadratic model with blocks, coded coefficients as published by R rsm
# (Myers, Montgomery & Anderson-Cook, RSM 3e, Table 7.6; rsm-definitions.md); block term omitted.
CHEM_CODED = {
    "Intercept": 84.095427, "Time": 0.932541, "Temp": 0.577712,
    "Time*Temp": 0.125, "Time^2": -1.308555, "Temp^2": -0.933442,
}


def chem_model() -> ResponseModel:
    return ResponseModel(factors=CHEM, response="Yield", response_unit="%",
                         terms=tuple(CHEM_CODED), coefficients_coded=CHEM_CODED)


def test_actual_coefficients_are_the_exact_expansion():
    m = chem_model()
    a = m.coefficients_actual
    # Expanding b11*((T-85)/5)^2 etc. by hand: the Time^2 coefficient is b11/25.
    assert a["Time^2"] == pytest.approx(-1.308555 / 25, rel=1e-15)
    assert a["Time*Temp"] == pytest.approx(0.125 / 25, rel=1e-15)
    assert a["Time"] == pytest.approx(0.932541 / 5 - 2 * 85 * (-1.308555) / 25 - 175 * 0.125 / 25,
                                      rel=1e-14)


def test_coded_and_actual_predictions_agree():
    m = chem_model()
    actual_only = ResponseModel(factors=CHEM, response="Yield", terms=(),
                                coefficients_actual=m.coefficients_actual)
    rng = np.random.default_rng(1)
    x = np.column_stack([rng.uniform(80, 90, 500), rng.uniform(170, 180, 500)])
    np.testing.assert_allclose(actual_only.predict(x), m.predict(x), rtol=1e-12)
    # At the published stationary point x_s (R rsm canonical analysis) the response is
    # b0 + x_s·b/2 (Myers, Montgomery & Anderson-Cook, RSM 3e, §6.3).
    xs = np.array([0.3722954, 0.3343802])
    y_s = 84.095427 + 0.5 * xs @ np.array([0.932541, 0.577712])
    assert m.predict({"Time": [86.86148], "Temp": [176.67190]})[0] == pytest.approx(y_s, abs=1e-5)


def test_json_round_trip_is_bit_identical(tmp_path):
    m = chem_model()
    p = m.save(tmp_path / "m.json")
    back = ResponseModel.load(p)
    x = np.array([[81.3, 171.1], [89.9, 179.2]])
    assert np.array_equal(back.predict(x), m.predict(x))
    assert back.to_dict() == m.to_dict()
    with pytest.raises(RsmError, match="exists"):
        m.save(p)
    m.save(p, force=True)


def test_transformed_model_back_transforms():
    f = (Factor("x", 0, 1),)
    m = ResponseModel(factors=f, response="F", terms=("Intercept", "x"),
                      coefficients_actual={"Intercept": 0.5, "x": -0.1},
                      transform=Transform("inverse-sqrt", k=6))
    # 1/sqrt(F + 6) = P  =>  F = 1/P^2 - 6 (published-models.md, Eq. 7)
    assert m.predict({"x": [1.0]})[0] == pytest.approx(1 / 0.4**2 - 6)


GOOD = {"schema": "drillrsm.model/1", "response": {"name": "Yield", "unit": "%"},
        "factors": [{"name": "x", "low": 0, "high": 1}],
        "coefficients": {"actual": {"Intercept": 1.0, "x": 2.0}}}


@pytest.mark.parametrize("bad, match", [
    ({"schema": "other"}, "schema"),
    ({"schema": "drillrsm.model/1"}, "missing key"),
    ({**GOOD, "response": "Yield"}, "'response' must be a JSON object"),
    ({**GOOD, "factors": {"x": 1}}, "'factors' must be a JSON list"),
    ({**GOOD, "factors": [3]}, r"'factors\[0\]' must be a JSON object"),
    ({**GOOD, "coefficients": [1, 2]}, "'coefficients' must be a JSON object"),
    ({**GOOD, "coefficients": {"actual": {"Intercept": "one"}}}, "not a number"),
    ({**GOOD, "response": {"name": "Yield", "transform": {"kind": "ln", "k": "six"}}},
     "response.transform"),
    ({**GOOD, "covariance_coded": [["a"]]}, "covariance_coded"),
    ({**GOOD, "factors": [{"name": "x", "low": "a", "high": 1}]}, "must be numbers"),
])
def test_bad_model_files_name_the_problem(tmp_path, bad, match):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(bad))
    with pytest.raises(RsmError, match=match) as exc:
        ResponseModel.load(p)
    assert str(exc.value).startswith(str(p))
    assert ResponseModel.from_dict(GOOD).predict({"x": [1.0]})[0] == 3.0


def test_coefficients_must_match_terms():
    with pytest.raises(RsmError, match="missing"):
        ResponseModel(factors=CHEM, response="y", terms=("Intercept", "Time"),
                      coefficients_coded={"Intercept": 1.0})


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 4), st.integers(0, 10_000))
def test_random_cubic_conversion_matches_coded_evaluation(k, seed):
    rng = np.random.default_rng(seed)
    names = [f"x{i}" for i in range(k)]
    lows = rng.uniform(-100, 100, k)
    factors = tuple(Factor(n, lo, lo + rng.uniform(0.1, 200)) for n, lo in zip(names, lows))
    terms = model_terms("cubic", names)
    beta = rng.normal(size=len(terms))
    coded = {term_label(t, names): b for t, b in zip(terms, beta)}
    m = ResponseModel(factors=factors, response="y", terms=tuple(coded), coefficients_coded=coded)
    x = np.column_stack([rng.uniform(f.low, f.high, 50) for f in factors])
    expected = model_matrix(to_coded(factors, x), terms) @ beta
    actual_only = ResponseModel(factors=factors, response="y", terms=(),
                                coefficients_actual=m.coefficients_actual)
    # Evaluating in actual units can only be as accurate as the sum of the magnitudes of
    # its terms allows (floating-point error bound of a dot product).
    a_terms = actual_only.actual_term_tuples
    a_beta = np.array(list(actual_only.coefficients_actual.values()))
    scale = np.abs(model_matrix(x, a_terms) * a_beta).sum(axis=1)
    assert np.all(np.abs(actual_only.predict(x) - expected) <= 1e-12 * scale)


def test_unreadable_model_files_are_clear_errors(tmp_path):
    binary = tmp_path / "bin.json"
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(RsmError, match="not a text file"):
        ResponseModel.load(binary)
    with pytest.raises(RsmError, match="cannot read"):
        ResponseModel.load(tmp_path)  # a directory
