"""Rheology → OpenFOAM v1912 transportProperties: laws, kinematic units, floors, caps."""

import math
import re

import pytest

from drillstring.cfd.rheology import KAPPA_FLOOR_PA_SN, MU_FLOOR_PA_S, Rheology
from drillstring.errors import SimulationError


def _entry(text: str, key: str) -> float:
    return float(re.search(rf"^\s*{key}\s+\[[-0-9 ]+\]\s+(\S+);", text, re.M).group(1))


def test_herschel_bulkley_is_written_kinematically():
    mud = Rheology(tau0_pa=5.0, kappa_pa_sn=1.0, rho_kg_m3=1150.0)
    text = mud.transport_properties()
    assert "transportModel  HerschelBulkley;" in text
    # OpenFOAM's incompressible models take stresses / ρ: k = κ/ρ, τ₀/ρ (m²/s^(2−n), m²/s²)
    assert _entry(text, "k") == pytest.approx(1.0 / 1150.0, rel=1e-7)
    assert _entry(text, "tau0") == pytest.approx(5.0 / 1150.0, rel=1e-7)
    assert _entry(text, "n") == 0.7
    # bi-viscosity cap: ν₀ = (τ₀ + κ γ̇_c^n)/(ρ γ̇_c) at γ̇_c = 1 1/s
    assert _entry(text, "nu0") == pytest.approx(6.0 / 1150.0, rel=1e-7)
    # above the cap shear rate the model is the plain HB law τ/γ̇ (Bird, Armstrong & Hassager)
    assert mud.nu_at(50.0) == pytest.approx((5.0 + 50.0**0.7) / 50.0 / 1150.0, rel=1e-12)
    assert mud.nu_at(0.01) == pytest.approx(mud.nu0)


def test_power_law_and_newtonian():
    pl = Rheology(tau0_pa=0.0, kappa_pa_sn=2.0, rho_kg_m3=800.0)
    text = pl.transport_properties()
    assert "transportModel  powerLaw;" in text
    assert _entry(text, "k") == pytest.approx(2.0 / 800.0)
    assert _entry(text, "nuMin") == pytest.approx(MU_FLOOR_PA_S / 800.0)
    assert _entry(text, "nuMax") == pytest.approx(2.0 / 800.0)       # κ·1^(n−1)/ρ at γ̇_c = 1
    water = Rheology.newtonian(mu_pa_s=1.0e-3, rho_kg_m3=998.2)
    assert water.law == "Newtonian"
    assert _entry(water.transport_properties(), "nu") == pytest.approx(1.0e-3 / 998.2)


def test_kappa_floor_and_viscosity_floor():
    # κ = 0 would make the κ = 0, τ = 0 corner inviscid: it is run at the floor
    ideal = Rheology(tau0_pa=0.0, kappa_pa_sn=0.0, rho_kg_m3=1000.0)
    assert ideal.kappa_used == KAPPA_FLOOR_PA_SN and ideal.law == "powerLaw"
    assert ideal.as_dict()["kappa_pa_sn"] == 0.0 and ideal.as_dict()["kappa_used_pa_sn"] == 1e-3
    # shear thinning never goes below water's viscosity
    assert ideal.nu_at(1.0e4) == pytest.approx(MU_FLOOR_PA_S / 1000.0)


def test_papanastasiou_table_tends_to_herschel_bulkley():
    reg = Rheology(tau0_pa=10.0, kappa_pa_sn=0.5, rho_kg_m3=1000.0, regularisation="papanastasiou",
                   cap_shear_rate_s=0.1)
    text = reg.transport_properties()
    assert "transportModel  strainRateFunction;" in text and "function table" in text
    rows = [tuple(map(float, m)) for m in re.findall(r"^\s+\((\S+) (\S+)\)$", text, re.M)]
    assert rows[0] == (0.0, pytest.approx(reg.nu0, rel=1e-7))
    assert all(b[0] > a[0] for a, b in zip(rows, rows[1:]))
    # Papanastasiou (1987): τ = τ₀(1 − e^{−mγ̇}) + κγ̇ⁿ; far above 1/m it is the HB law
    g = 100.0
    hb = (10.0 + 0.5 * g**0.7) / g / 1000.0
    assert reg.nu_at(g) == pytest.approx(hb, rel=1e-12)
    g = 0.5   # m·γ̇ = 5: the exponential still matters
    pap = (10.0 * (1 - math.exp(-g / 0.1)) + 0.5 * g**0.7) / g / 1000.0
    assert reg.nu_at(g) == pytest.approx(pap, rel=1e-12)


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"tau0_pa": -1.0}, "tau0_pa=-1.0"),
    ({"kappa_pa_sn": float("inf")}, "kappa_pa_sn=inf"),
    ({"rho_kg_m3": 0.0}, "rho_kg_m3=0.0"),
    ({"regularisation": "magic"}, "regularisation='magic'"),
])
def test_bad_rheology_names_the_parameter(kwargs, name):
    with pytest.raises(SimulationError, match=re.escape(name)):
        Rheology(**{"tau0_pa": 1.0, "kappa_pa_sn": 1.0, "rho_kg_m3": 1000.0, **kwargs})
