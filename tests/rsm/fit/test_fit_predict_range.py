"""FitResult.predict warns when a point lies outside the region the model was fitted over."""

import warnings

import pytest

import rsm

FACTORS = [rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")]


@pytest.fixture(scope="module")
def fit():
    return rsm.fit(rsm.datasets.load("montgomery_11_2"), "Yield", FACTORS)


def test_points_inside_the_runs_do_not_warn(fit):
    # Montgomery Ex. 11.2 axial points at ±√2 coded: Time 85 ± 5√2 = 77.93..92.07 min
    assert fit.fitted_box()["Time"] == pytest.approx((85 - 5 * 2**0.5, 85 + 5 * 2**0.5))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit.predict({"Time": [92.0, 78.0], "Temp": [175.0, 175.0]})


def test_extrapolation_warns_naming_the_factor(fit):
    with pytest.warns(UserWarning, match=r"1 of 2 .*outside the fitted range.*Temp = 190"):
        fit.predict({"Time": [85.0, 85.0], "Temp": [175.0, 190.0]})
    with pytest.warns(UserWarning, match="Time = 70"):
        fit.predict({"Time": [70.0], "Temp": [175.0]}, interval="prediction")


def test_a_loaded_model_keeps_the_region_of_its_runs(fit, tmp_path):
    loaded = rsm.load_model(fit.save(tmp_path / "m.json"))
    assert loaded.fitted_box() == fit.fitted_box()  # floats round-trip exactly through JSON
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded.predict({"Time": [92.0], "Temp": [175.0]})  # an axial run's setting
    with pytest.warns(UserWarning, match="Time = 93"):
        loaded.predict({"Time": [93.0], "Temp": [175.0]})


def test_a_hand_written_model_checks_its_coded_box():
    m = rsm.ResponseModel(factors=tuple(FACTORS), response="Yield", terms=("Intercept", "Time"),
                          coefficients_coded={"Intercept": 80.0, "Time": 1.0})
    res = rsm.FitResult.from_model(m)
    assert res.fitted_box() == {"Time": (80.0, 90.0), "Temp": (170.0, 180.0)}
    with pytest.warns(UserWarning, match="Time = 92"):
        res.predict({"Time": [92.0], "Temp": [175.0]})
