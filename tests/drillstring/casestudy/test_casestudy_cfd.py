"""The case study's CFD source and the CFD-model-vs-Eq. 6 comparison.

The comparison is checked on models whose difference from Eq. 6 is known exactly
(Eq. 6 itself, Eq. 6 shifted by a constant, Eq. 6 plus a term linear in κ).
"""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from drillstring.casestudy import cfd_comparison as cc
from drillstring.casestudy import cfd_source
from drillstring.casestudy.published import zeta_eq6_mm
from drillstring.cfd.cases import write_cases
from rsm import datasets

EQ6 = zeta_eq6_mm()


def shifted(**extra):
    coefs = dict(EQ6.coefficients_actual)
    for term, value in extra.items():
        coefs[term] = coefs.get(term, 0.0) + value
    return dataclasses.replace(EQ6, coefficients_actual=coefs, terms=tuple(coefs))


def design_responses():
    design = pd.read_csv(datasets.path("virtual_fsi") / "design.csv")
    names = cc.NAMES
    return design.rename(columns={"run_order": "run"}).assign(
        zeta_percent=EQ6.predict(design[names]))


def test_a_model_agrees_with_itself_everywhere():
    regions = cc.region_table(EQ6)
    assert regions["share_agree"].eq(1.0).all() and regions["max_abs_diff_pp"].eq(0.0).all()
    points = cc.point_table(design_responses(), EQ6)
    assert len(points) == 78 and points["agree"].all()
    np.testing.assert_allclose(points["cfd_over_eq6"], 1.0, rtol=1e-12)


def test_a_constant_shift_shows_as_disagreement_without_effect_differences():
    model = shifted(Intercept=2.0)  # ζ + 2 pp everywhere
    regions = cc.region_table(model)
    np.testing.assert_allclose(regions["mean_diff_pp"], 2.0, rtol=1e-9)
    assert regions["share_agree"].eq(0.0).all()  # |2 pp| > AGREE_PP = 1 pp
    effects = cc.effect_table(model)
    np.testing.assert_allclose(effects["difference_pp"], 0.0, atol=1e-9)
    text = " ".join(cc.findings(cc.point_table(design_responses(), model), regions, effects))
    assert "agree within 1 pp on 0 % of the volume" in text and "+2.00 pp in the median" in text
    # the measured runs (here Eq. 6's own values) come first, and they agree
    assert text.startswith("Measured: at the 78 done runs with a log decrement the unit's ζ lies "
                           "within 1 pp of Eq. 6 in 78")


def test_a_kappa_term_is_found_as_the_factor_that_differs():
    model = shifted(kappa=3.0)  # + 3 pp per Pa·sⁿ: over κ 0–2 the κ effect grows by 6 pp
    effects = cc.effect_table(model).set_index("factor")
    assert effects.loc["kappa", "difference_pp"] == pytest.approx(6.0, rel=1e-9)
    others = effects.drop(index="kappa")["difference_pp"]
    np.testing.assert_allclose(others, 0.0, atol=1e-9)
    regions = cc.region_table(model).set_index("part")
    low = regions[regions.index.str.startswith("low (0–0.666667")]
    # in the low third of κ the shift is 3κ ≤ 2 pp: agreement where 3κ ≤ 1, i.e. half the slab
    assert float(low["share_agree"].iloc[0]) == pytest.approx(0.5, abs=0.03)
    sentences = cc.findings(cc.point_table(design_responses(), model), cc.region_table(model),
                            cc.effect_table(model))
    kappa = next(x for x in sentences if x.startswith("κ [Pa·sⁿ]"))
    assert kappa.startswith("κ [Pa·sⁿ] over 0–2: Eq. 6 changes ζ by")
    assert "difference +6.00 pp" in kappa


def test_comparison_figure_is_written(tmp_path):
    model = shifted(kappa=3.0)
    fig = cc.comparison_figure(cc.point_table(design_responses(), model), model,
                               tmp_path / "cfd_vs_eq6.png")
    assert (tmp_path / "cfd_vs_eq6.png").stat().st_size > 10_000
    axes = fig.axes
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in axes)


def test_campaign_completion_and_copy(tmp_path):
    sheet = pd.DataFrame({"run": [1, 2], "dmin": [36.5, 18.25], "tau": [0.0, 5.0],
                          "kappa": [0.01, 1.0], "rho": [1000.0, 1150.0], "v": [0.0, 0.0]})
    folder = write_cases(sheet, tmp_path / "campaign", units={
        "dmin": "mm", "tau": "Pa", "kappa": "Pa*s^n", "rho": "kg/m^3", "v": "m/s"})
    assert cfd_source.completion(folder) == (0, 0, 2)
    runs = cfd_source.copy_campaign(tmp_path / "out" / "traces", source=folder)
    assert cfd_source.is_campaign(runs.parent) and runs.is_file()
    with pytest.raises(Exception, match="exists; pass --force"):
        cfd_source.copy_campaign(tmp_path / "out" / "traces", source=folder)
    assert "2 cases, none done" in cfd_source.describe(runs.parent)


@pytest.mark.slow
def test_casestudy_refits_from_the_shipped_openfoam_campaign(tmp_path):
    from rsm.cli.main import main

    shipped = cfd_source.shipped_campaign()
    done, failed, total = cfd_source.completion(shipped)
    assert cfd_source.default_source() == ("cfd" if done + failed == total else "virtual")
    out = tmp_path / "cfd"
    assert main(["casestudy", "--source", "cfd", "--quick", "-o", str(out)]) == 0
    responses = pd.read_csv(out / "responses.csv")
    table = pd.read_csv(shipped / "responses.csv")
    # the case study's ζ are the shipped campaign's, recomputed from its force histories
    np.testing.assert_allclose(responses["zeta_percent"], table["zeta_percent"], rtol=1e-9)
    assert 0 < np.isfinite(responses["zeta_percent"]).sum() <= done
    points = pd.read_csv(out / "cfd_vs_eq6.csv")
    # every finished run has its row (an overdamped one with NaN ζ beside Eq. 6's)
    assert len(points) == int(responses["state"].isin(("done", "suspect")).sum())
    np.testing.assert_allclose(points["zeta_eq6"], EQ6.predict(points[cc.NAMES]), rtol=1e-12)
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "REAL CFD" in report and f"{done} of {total} cases done" in report
    assert "5. CFD model vs published Eq. 6" in report and "figures/cfd_vs_eq6.png" in report
    assert (out / "figures" / "forced_fits.png").is_file()
