"""rsm.optimize reproduces a published two-response desirability optimisation.

Source: Myers & Montgomery, Response Surface Methodology (1995), the conversion / thermal
activity example (three factors, CCD with alpha 1.682), as worked in Kuhn's R package
`desirability` (vignette "The desirability package", §5, 2016): conversion maximised with
A = 80, B = 97; activity on target 57.5 within 55–60; default weights. Kuhn's fitted equations
(coded units) are copied below. His Nelder–Mead search from a 5³ grid reports, in the cube
|x| <= 1.682: time −0.5117132, temperature 1.682, catalyst −0.5863863, D = 0.9425094
(conversion 95.1, activity 57.5); in the sphere of radius 1.682: −0.5094851, 1.5034146,
−0.5561415, D = 0.8581525 (conversion 92.52, activity 57.5).
"""

import numpy as np
import pandas as pd
import pytest

import rsm
from rsm.cli.main import main
from rsm.optimization import Goal
from rsm.optimization.goals import overall
from rsm.optimization.plots import desirability_contour, overlay

NAMES = ("time", "temperature", "catalyst")
TERMS = ("Intercept", "time", "temperature", "catalyst", "time*temperature", "time*catalyst",
         "temperature*catalyst", "time^2", "temperature^2", "catalyst^2")
CONVERSION = [81.09, 1.0284, 4.043, 6.2037, 2.2150, 11.375, -3.875, -1.8366, 2.9382, -5.1915]
ACTIVITY = [59.85, 3.583, 0.2546, 2.2298, -0.3875, -0.375, 0.3125, 0.83479, 0.07484, 0.05716]
GOALS = ["conversion:maximize:80:97", "activity:target:55:60:target=57.5"]


def model(response, coefs, unit=""):
    factors = tuple(rsm.Factor(n, -1, 1) for n in NAMES)
    return rsm.ResponseModel(factors=factors, response=response, terms=TERMS,
                             coefficients_coded=dict(zip(TERMS, coefs, strict=True)),
                             response_unit=unit)


@pytest.fixture(scope="module")
def models():
    return [model("conversion", CONVERSION, "%"), model("activity", ACTIVITY)]


def test_cube_optimum_matches_published(models):
    res = rsm.optimize(models, GOALS, region={n: (-1.682, 1.682) for n in NAMES}, starts=8,
                       seed=3)
    best = res.best
    # Kuhn (2016) / Myers & Montgomery: settings and D within 1e-3
    np.testing.assert_allclose(best[list(NAMES)], [-0.5117132, 1.682, -0.5863863], atol=1e-3)
    assert res.desirability == pytest.approx(0.9425094, abs=1e-3)
    assert best["conversion"] == pytest.approx(95.1, abs=0.05)
    assert best["activity"] == pytest.approx(57.5, abs=0.05)
    # D is the geometric mean of the two individual desirabilities (equal importance)
    assert res.desirability == pytest.approx(np.sqrt(best["d_conversion"] * best["d_activity"]),
                                             rel=1e-12)
    assert "Selected" in str(res) and "Desirability" in str(res)


def test_sphere_optimum_matches_published(models):
    res = rsm.optimize(models, GOALS, region="sphere", radius=1.682, starts=8, seed=3)
    np.testing.assert_allclose(res.best[list(NAMES)], [-0.5094851, 1.5034146, -0.5561415],
                               atol=1e-3)
    assert res.desirability == pytest.approx(0.8581525, abs=1e-3)
    assert np.linalg.norm(res.coded[0]) <= 1.682 + 1e-9
    assert res.best["conversion"] == pytest.approx(92.52, abs=0.005)


def test_same_seed_same_solutions(models):
    a = rsm.optimize(models, GOALS, starts=4, seed=11)
    b = rsm.optimize(models, GOALS, starts=4, seed=11)
    pd.testing.assert_frame_equal(a.solutions, b.solutions)
    assert list(a.solutions["desirability"]) == sorted(a.solutions["desirability"],
                                                       reverse=True)


def test_desirability_functions_follow_derringer_suich():
    # Derringer & Suich (1980), eqs. for one-sided and two-sided transformations
    assert Goal("y", "maximize", 0, 10, weight=2).desirability(np.array([5.0]))[0] == 0.25
    assert Goal("y", "minimize", 0, 10, weight=0.5).desirability(np.array([6.0]))[0] == (
        pytest.approx(0.4**0.5))
    t = Goal("y", "target", 0, 10, target=4, weight=2, weight_high=0.5)
    np.testing.assert_allclose(t.desirability(np.array([2.0, 4.0, 7.0, 11.0, -1.0])),
                               [0.25, 1.0, 0.5**0.5, 0.0, 0.0])
    r = Goal("y", "in_range", 1, 2)
    assert r.desirability(np.array([0.5, 1.5])).tolist() == [0.0, 1.0]
    # importance: D = (d1^r1 d2^r2)^(1/(r1+r2)); an in-range goal only constrains
    goals = [Goal("a", "maximize", 0, 1, importance=5), Goal("b", "maximize", 0, 1,
                                                             importance=2), r]
    d = np.array([[0.6, 0.3, 1.0], [0.6, 0.3, 0.0]])
    np.testing.assert_allclose(overall(goals, d), [(0.6**5 * 0.3**2) ** (1 / 7), 0.0])


def test_optimum_of_one_response_is_the_canonical_maximum():
    # independent check: maximising ChemReact's yield in the cube finds the stationary point
    # of the canonical analysis (a maximum inside the region); limits default to the data's range
    data = rsm.datasets.load("chemreact")
    fit = rsm.fit(data, "Yield", [rsm.Factor("Time", 80, 90, "min"),
                                  rsm.Factor("Temp", 170, 180, "degF")], block="Block")
    res = rsm.optimize(fit, ["Yield:maximize"], starts=4, seed=0)
    np.testing.assert_allclose(res.best[["Time", "Temp"]], fit.canonical().stationary(),
                               atol=1e-4)
    assert res.goals[0].lower == 75.6 and res.goals[0].upper == 84.3  # observed range
    assert res.desirability == pytest.approx((fit.canonical().predicted - 75.6) / 8.7, abs=1e-9)


def test_factor_goals_hold_and_restrict(models):
    res = rsm.optimize(models, [*GOALS, "temperature:equal:value=0.5", "time:in_range:-0.2:1"],
                       starts=4, seed=2)
    assert np.allclose(res.solutions["temperature"], 0.5)
    assert res.solutions["time"].between(-0.2 - 1e-12, 1 + 1e-12).all()
    low = rsm.optimize(models, [*GOALS, "catalyst:minimize:importance=5"], starts=4, seed=2)
    free = rsm.optimize(models, GOALS, starts=4, seed=2)
    assert low.best["catalyst"] < free.best["catalyst"]


def test_errors_name_the_problem(models):
    with pytest.raises(rsm.RsmError, match="neither a response"):
        rsm.optimize(models, ["yield:maximize:1:2"])
    with pytest.raises(rsm.RsmError, match="LOW:HIGH"):
        rsm.optimize(models, ["conversion:maximize"])
    with pytest.raises(rsm.RsmError, match="importance"):
        Goal.parse("conversion:maximize:80:97:importance=7")
    with pytest.raises(rsm.RsmError, match="target"):
        Goal.parse("activity:target:55:60")
    with pytest.raises(rsm.RsmError, match="region"):
        rsm.optimize(models, GOALS, region="ball")


def test_plots_have_units_and_mark_the_optimum(models):
    res = rsm.optimize(models, GOALS, starts=2, seed=1)
    fig = desirability_contour(res, "time", "catalyst", points=20)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "time" and "desirability" in fig.axes[1].get_ylabel()
    assert any(line.get_marker() == "*" for line in ax.lines)
    fig2 = overlay(res, "time", "catalyst", points=20)
    assert "temperature" in fig2.axes[0].get_title()
    with pytest.raises(rsm.RsmError, match="not a factor"):
        overlay(res, "time", "pressure")


def test_cli_optimize_writes_tables_and_plots(tmp_path, capsys):
    data = rsm.datasets.load("chemreact").assign(Purity=lambda d: 100 - (d["Time"] - 84) ** 2 / 9)
    factors = ["--factor", "Time:80:90:min", "--factor", "Temp:170:180:degF"]
    for resp, unit in (("Yield", "%"), ("Purity", "%")):
        data.to_csv(tmp_path / "runs.csv", index=False)
        assert main(["fit", str(tmp_path / "runs.csv"), "--response", resp, *factors,
                     "--response-unit", unit, "-o", str(tmp_path / f"{resp}.json")]) == 0
    out = [str(tmp_path / n) for n in ("s.csv", "d.png", "o.png")]
    args = ["optimize", str(tmp_path / "Yield.json"), str(tmp_path / "Purity.json"),
            "--goal", "Yield:maximize:78:84", "--goal", "Purity:minimize:95:100:importance=2",
            "--starts", "3", "--csv", out[0], "--contour", out[1], "--overlay", out[2]]
    capsys.readouterr()
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "Solutions" in text and "Selected" in text and "Yield [%]" in text
    assert pd.read_csv(out[0])["desirability"].iloc[0] > 0
    assert all(open(p, "rb").read(4) == b"\x89PNG" for p in out[1:])
    assert main(args) == 2  # refuses to overwrite without --force


def test_search_predictor_agrees_with_the_model():
    from rsm.optimization.search import Predictor

    rng = np.random.default_rng(4)
    for path in ("models/zeta_eq6", "models/drag_eq7"):  # actual-unit and transformed models
        m = rsm.datasets.load(path)
        x = np.column_stack([rng.uniform(f.low, f.high, 50) for f in m.factors])
        np.testing.assert_allclose(Predictor(m, m.factor_names)(x), m.predict(x), rtol=1e-12)
    m = model("conversion", CONVERSION)  # coded coefficients
    x = rng.uniform(-1.7, 1.7, (50, 3))
    np.testing.assert_allclose(Predictor(m, NAMES)(x), m.predict(x), rtol=1e-12)


def test_cli_optimize_help_has_examples(capsys):
    with pytest.raises(SystemExit):
        main(["optimize", "--help"])
    text = capsys.readouterr().out
    assert "examples:" in text and "--goal conversion:maximize:80:97" in text
    assert "importance=R" in text


def test_sphere_keeps_held_factors_fixed(models):
    res = rsm.optimize(models, [*GOALS, "temperature:equal:value=1.2"], region="sphere",
                       radius=1.682, starts=3, seed=5)
    assert np.allclose(res.solutions["temperature"], 1.2, rtol=0, atol=1e-12)
    assert np.all(np.linalg.norm(res.coded, axis=1) <= 1.682 + 1e-9)


def test_a_drawn_seed_is_recorded_and_repeats_the_solutions():
    fs = (rsm.Factor("x", -1, 1),)
    m = rsm.ResponseModel(factors=fs, response="y", terms=("Intercept", "x", "x^2"),
                          coefficients_coded={"Intercept": 1.0, "x": 1.0, "x^2": -1.0})
    first = rsm.optimize([m], ["y:maximize:0:1.25"], seed=None)
    assert isinstance(first.seed, int) and f"seed {first.seed})" in str(first)
    again = rsm.optimize([m], ["y:maximize:0:1.25"], seed=first.seed)
    assert again.solutions.equals(first.solutions)
