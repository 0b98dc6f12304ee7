"""Provenance of generated code: the Design-Expert fit statistics in readable lines only."""

import pandas as pd
import pytest

import rsm
from rsm.codegen.describe import fit_statistic_lines

TIME, TEMP = rsm.Factor("Time", 80, 90, "min"), rsm.Factor("Temp", 170, 180, "degF")


@pytest.fixture(scope="module")
def montgomery():
    data = pd.read_csv(rsm.datasets.path("montgomery_11_2"))
    return rsm.fit(data, "Yield", [TIME, TEMP], model="quadratic")


def test_fit_statistics_of_a_fitted_model(montgomery):
    lines = fit_statistic_lines(montgomery.model)
    assert [line.split(":")[0] for line in lines] == [
        "Std. Dev.", "Mean", "C.V. %", "R-Squared", "Adj R-Squared", "Pred R-Squared", "PRESS",
        "Adeq Precision"]
    # Montgomery, DAE 8th ed., Example 11.2 ANOVA (SS to 2 decimals): model 28.25, residual
    # 0.50 on 7 df, total 28.74 on 12 df -> R² = 28.25/28.74, adj R² = 1 - (0.50/7)/(28.74/12).
    assert float(lines[3].split(": ")[1]) == pytest.approx(28.25 / 28.74, abs=5e-4)
    assert float(lines[4].split(": ")[1]) == pytest.approx(1 - (0.50 / 7) / (28.74 / 12),
                                                          abs=5e-4)


@pytest.mark.parametrize("target", ["python", "c", "modelica", "sidops"])
def test_generated_code_holds_the_statistics_not_the_tables(montgomery, target):
    text = rsm.codegen.TARGETS[target](montgomery.model)
    header = text.split("MODEL = ")[0]  # the python module's full record follows MODEL =
    assert "  R-Squared: 0.982" in header and "  PRESS: " in header
    for bulky in ("coefficient_table", "anova", "Lack of Fit", "steps", "residual_df"):
        assert bulky not in header, bulky
    # Readable lines: the old one-line dump of the statistics dict ran to kilobytes.
    assert max(len(line) for line in header.splitlines()) <= 200


def test_published_statistics_use_the_papers_names():
    m = rsm.ResponseModel.load(rsm.datasets.path("models/zeta_eq6"))
    # Eq. 6 as published: R² 0.97, adjusted 0.94, predicted 0.80, adequate precision 20.5.
    assert fit_statistic_lines(m) == ["R-Squared: 0.97", "Adj R-Squared: 0.94",
                                      "Pred R-Squared: 0.8", "Adeq Precision: 20.5"]
