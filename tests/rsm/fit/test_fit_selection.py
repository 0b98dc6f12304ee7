"""Term selection: backward elimination under each hierarchy mode, forward, stepwise,
AICc/BIC, and the reduced cubic (cubic minus what the runs cannot estimate)."""

import warnings

import numpy as np
import pandas as pd
import pytest

import rsm

AB = [rsm.Factor("A", -1, 1), rsm.Factor("B", -1, 1)]
# Ten irregular runs on which the three hierarchy modes end in three different models
# (found by search; A is nearly collinear with A*B, so the elimination path matters).
HIER_DATA = pd.DataFrame({
    "A": [0.89, 0.95, 0.21, 0.6, 0.74, 0.8, -0.14, 0.97, 0.94, -0.64],
    "B": [0.02, -0.84, -0.25, -0.65, 0.09, -0.05, 0.58, -0.26, 0.86, 0.22],
    "y": [9.86, 8.51, 9.89, 9.13, 10.8, 9.27, 10.52, 9.33, 11.75, 9.22],
})


def backward(hierarchy):
    return rsm.fit(HIER_DATA, "y", AB, model="2fi", select="backward", hierarchy=hierarchy)


def test_hierarchy_modes_differ_and_follow_their_rules():
    enforce, restore, none = backward("enforce"), backward("restore"), backward("none")
    # enforce: A and B cannot leave while A*B stays, so A*B goes first, then A.
    assert enforce.terms == ["Intercept", "B"]
    assert list(enforce.steps["term"]) == ["A*B", "A"]
    # none: A (largest p) goes first; then B; A*B alone is significant.
    assert none.terms == ["Intercept", "A*B"]
    assert list(none.steps["term"]) == ["A", "B"]
    # restore: the free path, then A and B added back for A*B and marked as such.
    assert restore.terms == ["Intercept", "A", "B", "A*B"]
    assert list(restore.steps["action"]) == ["remove", "remove", "restore", "restore"]
    assert restore.hierarchy_terms == ["A", "B"]
    assert list(restore.anova.loc[["A", "B"], "note"]) == ["hierarchy", "hierarchy"]


def test_backward_steps_record_p_above_alpha_out():
    res = backward("enforce")
    assert (res.steps["p"] > 0.1).all()
    final_p = res.anova.loc[res.terms[1:], "p"]
    assert (final_p <= 0.1).all()


def test_enforce_marks_terms_kept_only_for_hierarchy():
    rng = np.random.default_rng(3)
    x = rng.uniform(-1, 1, (30, 2))
    # y depends on A^2 and B only: A stays for hierarchy with a large p.
    y = 2 + 1.5 * x[:, 0] ** 2 + x[:, 1] + rng.normal(0, 0.05, 30)
    d = pd.DataFrame({"A": x[:, 0], "B": x[:, 1], "y": y})
    res = rsm.fit(d, "y", AB, model="quadratic", select="backward", hierarchy="enforce")
    assert res.terms == ["Intercept", "A", "B", "A^2"]
    assert res.anova.loc["A", "p"] > 0.1
    assert res.hierarchy_terms == ["A"]
    assert res.anova.loc["A", "note"] == "hierarchy"
    assert "Terms kept for hierarchy: A" in str(res)


def test_forward_and_stepwise_find_the_true_terms():
    rng = np.random.default_rng(11)
    x = rng.uniform(-1, 1, (40, 2))
    y = 1 + 2 * x[:, 0] - 1.5 * x[:, 0] * x[:, 1] + rng.normal(0, 0.1, 40)
    d = pd.DataFrame({"A": x[:, 0], "B": x[:, 1], "y": y})
    for method in ("forward", "stepwise"):
        res = rsm.fit(d, "y", AB, model="quadratic", select=method, hierarchy="enforce")
        assert res.terms == ["Intercept", "A", "B", "A*B"], method
        assert set(res.steps["action"]) <= {"add", "remove"}
    free = rsm.fit(d, "y", AB, model="quadratic", select="forward", hierarchy="none")
    assert free.terms == ["Intercept", "A", "A*B"]


def test_information_criteria_select_a_submodel():
    rng = np.random.default_rng(5)
    x = rng.uniform(-1, 1, (40, 2))
    y = 1 + 2 * x[:, 0] + x[:, 1] ** 2 + rng.normal(0, 0.1, 40)
    d = pd.DataFrame({"A": x[:, 0], "B": x[:, 1], "y": y})
    for method in ("aicc", "bic"):
        res = rsm.fit(d, "y", AB, model="cubic", select=method, hierarchy="enforce")
        assert {"A", "B^2"} <= set(res.terms)
        assert len(res.terms) < 10
        # the criterion decreases along the path
        assert res.steps["criterion"].is_monotonic_decreasing


def test_reduced_cubic_drops_aliased_terms_and_plain_cubic_warns():
    data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    f = [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        reduced = rsm.fit(data, "Yield", f, model="reduced-cubic")
    # on a CCD x^3 is aliased with x (axial and cube points have x^3 = x·alpha^2 or x)
    assert set(reduced.aliased) >= {"Time^3", "Temp^3"}
    assert not set(reduced.aliased) & set(reduced.terms)
    with pytest.warns(UserWarning, match="aliased"):
        rsm.fit(data, "Yield", f, model="cubic")
    assert "Aliased terms removed" in str(reduced)


def test_explicit_term_list():
    data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    f = [rsm.Factor("Time", 80, 90), rsm.Factor("Temp", 170, 180)]
    res = rsm.fit(data, "Yield", f, model=["Time", "Temp", "Time^2"])
    assert res.terms == ["Intercept", "Time", "Temp", "Time^2"]


@pytest.mark.parametrize("hierarchy", ["enforce", "none"])
def test_backward_elimination_matches_a_statsmodels_refit_loop(hierarchy):
    # Independent check of the O(p²) downdating: refit statsmodels OLS after every removal.
    import statsmodels.api as sm

    from rsm.terms import divides, model_matrix, model_terms, term_label

    names = ("A", "B", "C")
    rng = np.random.default_rng(21)
    x = rng.uniform(-1, 1, (45, 3))
    y = 1 + x[:, 0] - 0.7 * x[:, 1] * x[:, 2] + 0.5 * x[:, 2] ** 3 + rng.normal(0, 0.2, 45)
    terms = model_terms("cubic", names)
    X = model_matrix(x, terms)
    active = list(range(len(terms)))
    while True:
        pv = sm.OLS(y, X[:, active]).fit().pvalues
        cand = [(pv[k], i) for k, i in enumerate(active) if i and not (
            hierarchy == "enforce" and any(j != i and divides(terms[i], terms[j]) for j in active))]
        worst = max(cand)
        if worst[0] <= 0.1:
            break
        active.remove(worst[1])
    expected = [term_label(terms[i], names) for i in active]
    d = pd.DataFrame(x, columns=list(names)).assign(y=y)
    f = [rsm.Factor(n, -1, 1) for n in names]
    res = rsm.fit(d, "y", f, model="cubic", select="backward", hierarchy=hierarchy)
    assert res.terms == expected
    assert len(res.steps) == len(terms) - len(expected)
