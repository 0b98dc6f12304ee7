"""The floor on the lateral damper R (``models.damping_floor``, ``corrected(nonnegative_damping)``).

Spec: drillstring-reference-model.md §8.3 (R from a fixed value, a fixed ζ or a model,
R = ζ/100·C_c), §13.2-8 (C_c = 57,632.62 N·s/m; Eq. 6 gives R ≥ 3.6k N·s/m inside its input
box, so the floor only acts where a model is extrapolated).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import drillstring
from drillstring import SimulationError, presets
from drillstring import layout as L
from drillstring.build import build_model
from drillstring.config import FluidModels, apply_overrides
from drillstring.sweeps import config_key
from rsm.factors import Factor
from rsm.model import ResponseModel

#: spec §13.2-8: C_c = 2·sqrt(m/C_S) = 57,632.62 N·s/m
CC = 2.0 * math.sqrt(196.8 / 2.37e-7)
#: ζ = −1 % whatever d_min: an extrapolated fit that makes R = −576 N·s/m, an energy source
NEGATIVE = ResponseModel(factors=(Factor("dmin", 0, 36.46, "mm"),), response="zeta",
                         response_unit="%", terms=("Intercept", "dmin"),
                         coefficients_actual={"Intercept": -1.0, "dmin": 0.0})


def _r(cfg, d: float = 0.03, fluid: tuple = (5.0, 1.0, 1000.0, 0.75)) -> float:
    """R (N·s/m) the kernel gives for ``cfg`` at gap ``d`` (m) and fluid (τ, κ, ρ, v)."""
    return build_model(cfg, 1.0).damping(d, *fluid)


def test_field_is_validated_and_canonical():
    # None = no floor (the file); a floor is a damper bound: finite, >= 0 N·s/m
    assert FluidModels().damping_floor is None
    assert FluidModels(damping_floor=0).damping_floor == 0.0
    assert isinstance(FluidModels(damping_floor=250).damping_floor, float)
    # the drag guard likewise: an integer override keys a sweep point like the float
    assert isinstance(FluidModels(drag_guard=500).drag_guard, float)
    as_int = apply_overrides(presets.reference_2022(), {"models.drag_guard": 500})
    as_float = apply_overrides(presets.reference_2022(), {"models.drag_guard": 500.0})
    assert as_int.to_dict() == as_float.to_dict()
    for bad in (-1.0, math.nan, math.inf, True, "0"):
        with pytest.raises(SimulationError, match=r"models\.damping_floor = .* allowed a finite "
                                                  r"number >= 0 N·s/m"):
            FluidModels(damping_floor=bad)
    with pytest.raises(SimulationError, match=r"override 'models\.damping_floor'.*>= 0 N·s/m"):
        apply_overrides(presets.reference_2022(), {"models.damping_floor": -5})


def test_presets_and_serialisation_round_trip():
    ref, cor = presets.reference_2022(), presets.corrected()
    # the reference file does not clamp R; the corrected preset floors it at 0
    assert ref.models.damping_floor is None and cor.models.damping_floor == 0.0
    assert presets.corrected(nonnegative_damping=False).models.damping_floor is None
    d_ref, d_cor = ref.to_dict(), cor.to_dict()
    assert d_ref["models"]["damping_floor"] is None and d_cor["models"]["damping_floor"] == 0.0
    # the models section comes back from its JSON form (models named by source, "eq6")
    for cfg, d in ((ref, d_ref), (cor, d_cor)):
        assert FluidModels(**json.loads(json.dumps(d))["models"]) == cfg.models
    # a sweep point keys on the field, and an override of 0 lands on the preset's key
    floored = apply_overrides(ref, {"models.damping_floor": 0})
    assert floored.models.damping_floor == 0.0
    assert config_key(floored) != config_key(ref)
    assert config_key(floored) == config_key(apply_overrides(ref, {"models.damping_floor": 0.0}))


def test_kernel_parameter_and_damping_at():
    ref = presets.reference_2022(damping=NEGATIVE, drag=None, buoyancy=False)
    cor = presets.corrected(damping=NEGATIVE, drag=None, buoyancy=False)
    assert build_model(ref, 1.0).par[L.P_DAMP_FLOOR] == -math.inf
    assert build_model(cor, 1.0).par[L.P_DAMP_FLOOR] == 0.0
    # §8.3: R = ζ/100·C_c = −576 N·s/m unfloored; the floor replaces it, for every mode
    assert _r(ref) == pytest.approx(-0.01 * CC, rel=1e-12)
    assert _r(cor) == 0.0
    assert _r(apply_overrides(ref, {"models.damping_floor": 1000.0})) == 1000.0
    # a lower bound only: fixed R = 1e4 and Eq. 6 at zero fluid (§13.2-8: 7,216 N·s/m) stay
    fixed = apply_overrides(presets.reference_2022(damping=1e4), {"models.damping_floor": 1e3})
    assert _r(fixed) == 1e4
    eq6 = apply_overrides(presets.reference_2022(), {"models.damping_floor": 0.0})
    assert _r(eq6, 0.03646, (0.0, 0.0, 0.0, 0.0)) == pytest.approx(7216, abs=1)
    # fixed ζ = 1 % is R = 576 N·s/m, below a 1000 N·s/m floor: raised to it
    zeta = apply_overrides(presets.reference_2022(damping="zeta:1"), {"models.damping_floor": 1e3})
    assert _r(zeta) == 1e3


def test_damping_signals_show_the_floored_value():
    # the diagnostic damping_e* / damping_e*_y signals carry R as the kernel applied it
    ref = presets.reference_2022(damping=NEGATIVE, drag=None, buoyancy=False, fluid="constant")
    runs = {floor: drillstring.simulate(apply_overrides(ref, {"models.damping_floor": floor}),
                                        t_end=0.2, output_rate=50)
            for floor in (None, 0.0)}
    names = [f"damping_e{e}{axis}" for e in range(1, 23) for axis in ("", "_y")]
    raw = runs[None].frame()[names].to_numpy()
    floored = runs[0.0].frame()[names].to_numpy()
    assert raw.shape == floored.shape and raw.shape[0] >= 10
    assert np.all(raw < 0) and raw == pytest.approx(-0.01 * CC, rel=1e-9)
    assert np.all(floored == 0.0)
