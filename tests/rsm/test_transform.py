"""Box–Cox family transforms (rsm-definitions.md, "Transforms")."""

import numpy as np
import pytest

from rsm import RsmError, Transform


@pytest.mark.parametrize("kind", ["none", "sqrt", "ln", "log10", "inverse-sqrt", "inverse"])
def test_inverse_undoes_forward(kind):
    y = np.linspace(0.5, 40, 17)
    t = Transform(kind, k=2.5)
    np.testing.assert_allclose(t.inverse(t.forward(y)), y, rtol=1e-13)


def test_power_family_lambda_values():
    # Standard λ: 1 none, 0.5 sqrt, 0 ln, −0.5 inverse sqrt, −1 inverse (rsm-definitions.md).
    assert Transform.from_lambda(0.5).kind == "sqrt"
    assert Transform.from_lambda(0).kind == "ln"
    assert Transform.from_lambda(-0.5).kind == "inverse-sqrt"
    assert Transform.from_lambda(-1).kind == "inverse"
    t = Transform.from_lambda(0.33)
    assert t.kind == "power" and t.forward(8.0) == pytest.approx(8.0**0.33)


def test_labels_match_design_expert_equations():
    assert Transform("inverse-sqrt", k=6).label("F") == "1/sqrt(F + 6)"
    assert Transform("ln").label("y") == "ln(y)"
    assert Transform("inverse").label("y") == "1/y"
    assert Transform("none", k=-1).label("y") == "(y - 1)"


def test_domain_errors_name_the_row_and_fix():
    with pytest.raises(RsmError, match=r"data row 3 has .*k >"):
        Transform("ln").check_domain([1.0, 2.0, -0.5])
    Transform("ln", k=1).check_domain([1.0, 2.0, -0.5])
    with pytest.raises(RsmError, match="unknown transform"):
        Transform("cube-root")
    with pytest.raises(RsmError, match="lam"):
        Transform("power")


def test_dict_round_trip():
    for t in (Transform(), Transform("inverse-sqrt", k=6), Transform("power", lam=0.25, k=1)):
        assert Transform.from_dict(t.to_dict()) == t
