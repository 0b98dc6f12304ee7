"""Blocks are removed first: the Block row is sequential, the terms stay Type III, and the SS
column adds up to the corrected total even when the blocks are not orthogonal to the model.

A rotatable CCD in two blocks with 4 centre points in the cube block and only 1 in the axial
block is not orthogonally blocked (orthogonal blocking needs the block moments to balance), so
the partial and sequential Block SS differ. The reference is statsmodels' sequential anova_lm
(typ=1) with the blocks entered first, and its Type III table for the terms.
"""

import numpy as np
import pandas as pd
import pytest
import statsmodels.api as sm
import statsmodels.formula.api as smf

import rsm

FACTORS = [rsm.Factor("a", -1, 1), rsm.Factor("b", -1, 1), rsm.Factor("c", -1, 1)]
TERMS = {"a": "a", "b": "b", "c": "c", "a*b": "a:b", "a*c": "a:c", "b*c": "b:c",
         "a^2": "I(a ** 2)", "b^2": "I(b ** 2)", "c^2": "I(c ** 2)"}


@pytest.fixture(scope="module")
def runs() -> pd.DataFrame:
    design = rsm.central_composite(FACTORS, center=(4, 1), blocks=True, seed=3)
    d = design.to_frame()
    rng = np.random.default_rng(13)
    x = d[["a", "b", "c"]].to_numpy()
    d["y"] = (50 + x @ [2.0, -1.0, 0.5] + 1.5 * x[:, 0] * x[:, 1] - 2.0 * x[:, 0] ** 2
              - 1.0 * x[:, 2] ** 2 + 3.0 * (d["block"] == 2) + rng.normal(0, 0.4, len(d)))
    return d


def test_block_ss_is_sequential_and_the_column_adds_up(runs):
    ours = rsm.fit(runs, "y", FACTORS, block="block")
    ref = smf.ols("y ~ C(block, Sum) + " + " + ".join(TERMS.values()), runs).fit()
    typ1 = sm.stats.anova_lm(ref, typ=1)
    typ3 = sm.stats.anova_lm(ref, typ=3)
    a = ours.anova
    # statsmodels, blocks first: the Block row is the sequential SS ...
    assert a.loc["Block", "SS"] == pytest.approx(typ1.loc["C(block, Sum)", "sum_sq"], abs=1e-9)
    # ... which here is not the partial SS (the design is not orthogonally blocked)
    assert abs(a.loc["Block", "SS"] - typ3.loc["C(block, Sum)", "sum_sq"]) > 0.1
    # the model SS is everything after the blocks: the sum of the sequential term rows
    model_ss = typ1.drop(index=["C(block, Sum)", "Residual"])["sum_sq"].sum()
    assert a.loc["Model", "SS"] == pytest.approx(model_ss, abs=1e-9)
    for ours_label, sm_label in TERMS.items():  # terms stay Type III
        assert a.loc[ours_label, "SS"] == pytest.approx(typ3.loc[sm_label, "sum_sq"], abs=1e-9)
    total = a.loc["Block", "SS"] + a.loc["Model", "SS"] + a.loc["Residual", "SS"]
    assert total == pytest.approx(a.loc["Cor Total", "SS"], rel=1e-12)
    assert a.loc["Block", "df"] + a.loc["Model", "df"] + a.loc["Residual", "df"] == (
        a.loc["Cor Total", "df"])
