"""Every transform with a pole is guarded in the kernel, by the one transform table's rule.

A drag model fitted on 1/sqrt(F + k), 1/(F + k) or any Box–Cox power λ < 0 has a pole
where its polynomial P reaches 0 (F → ∞) and no meaning beyond it (P < 0). With a drag
guard the kernel returns the guard there (reference model §Axial drag: the guard caps
|F_a|), for every such transform — the power kind included, which the kernel used to
back-transform past its pole (λ = −1: F = 1/P − k < 0, clipped to −guard; fractional λ:
NaN).
"""

from __future__ import annotations

import pytest

from drillstring import presets
from drillstring.build import build_model
from drillstring.config import apply_overrides
from rsm.factors import Factor
from rsm.model import ResponseModel
from rsm.transform import KINDS, Transform

GUARD = 500.0
FLUID = (5.0, 1.0, 1000.0, 0.75)  # τ (Pa), κ (Pa·s^n), ρ (kg/m³), v (m/s)


def _drag(transform: Transform, p: float) -> float:
    """The kernel's F_a (N) for a model whose polynomial is the constant ``p``."""
    model = ResponseModel(factors=(Factor("dmin", 0, 40, "mm"),), response="F_axial",
                          response_unit="N", terms=("Intercept", "dmin"),
                          coefficients_actual={"Intercept": p, "dmin": 0.0},
                          transform=transform)
    cfg = presets.reference_2022(damping=1.0e4, drag=model, buoyancy=False, fluid="constant")
    return build_model(apply_overrides(cfg, {"models.drag_guard": GUARD}), 1.0).drag(0.03,
                                                                                  *FLUID)


POLES = [Transform("inverse-sqrt", k=6.0), Transform("inverse", k=6.0),
         Transform("power", k=6.0, lam=-1.0), Transform("power", k=6.0, lam=-0.5),
         Transform("power", k=6.0, lam=-1.0 / 3.0)]


@pytest.mark.parametrize("t", POLES, ids=repr)
def test_every_negative_power_is_guarded_at_and_past_its_pole(t):
    assert t.has_pole
    for p in (0.0, -0.1, -3.0):
        assert _drag(t, p) == GUARD
    # inside the domain the guard only caps |F_a|: P = 0.5 gives F = 0.5^(1/λ) − 6
    assert _drag(t, 0.5) == pytest.approx(min(0.5 ** (1.0 / t.lam) - 6.0, GUARD), rel=1e-12)


def test_the_pole_rule_is_the_transform_tables():
    # λ < 0 exactly for the kinds with a pole; ln/log10 (λ = 0) and positive powers have none
    for kind in KINDS:
        t = Transform(kind, lam=0.5 if kind == "power" else None)
        assert t.has_pole == (t.lam < 0)
    assert [k for k in KINDS if k != "power" and Transform(k).has_pole] == \
        ["inverse-sqrt", "inverse"]
    # no pole, no guard value: a square root past P = 0 is back-transformed (P² − k)
    assert _drag(Transform("sqrt", k=6.0), -3.0) == pytest.approx(9.0 - 6.0)
