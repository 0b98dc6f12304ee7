"""Drilling-fluid rheology in SI dynamic units → OpenFOAM v1912 ``transportProperties``.

The case study's fluid is Herschel–Bulkley, τ = τ₀ + κ·γ̇ⁿ with n = 0.7
(τ₀ in Pa, κ in Pa·sⁿ). OpenFOAM's incompressible solvers want *kinematic*
viscosities, so every stress is divided by ρ: ν(γ̇) = τ(γ̇)/(ρ·γ̇).

Three laws are written, chosen from the factors:

* ``Newtonian`` when n = 1 and τ₀ = 0 (κ is then the dynamic viscosity μ);
* ``powerLaw`` (k = κ/ρ, n, nuMin, nuMax) when τ₀ = 0;
* Herschel–Bulkley otherwise, regularised one of two ways (the stability study
  in drillstring/docs/cfd.md compares them):

  - ``"bi-viscosity"``: OpenFOAM's ``HerschelBulkley`` model, which caps the
    apparent viscosity at ``nu0``: ν = min(ν₀, (τ₀/ρ + k·γ̇ⁿ)/γ̇);
  - ``"papanastasiou"``: ``strainRateFunction`` with a tabulated
    ν(γ̇) = (τ₀(1 − e^{−mγ̇}) + κγ̇ⁿ)/(ργ̇) (Papanastasiou 1987, J. Rheol. 31:385),
    m = 1/γ̇_c, also capped at ν₀ (the power-law part alone diverges as γ̇ → 0).

Floors (documented in the stability study):

* ``KAPPA_FLOOR_PA_SN``: a design point with κ = 0 is run with κ = 1e-3 Pa·sⁿ
  (water-like consistency). κ = 0 with τ₀ = 0 would be an inviscid fluid, and
  κ = 0 with τ₀ > 0 an ideal plastic that no viscous solver can represent.
* ``MU_FLOOR_PA_S``: the apparent viscosity never falls below water's
  1e-3 Pa·s (nuMin = μ_floor/ρ); shear thinning at the run's strain rates
  stays above it except for the floored κ.
* the cap ν₀ is the apparent viscosity at the cap shear rate γ̇_c
  (``cap_shear_rate_s``, default 1 s⁻¹ — see the study for why).

Examples
--------
>>> water = Rheology.newtonian(mu_pa_s=1e-3, rho_kg_m3=1000.0)
>>> water.law, water.nu_at(10.0)
('Newtonian', 1e-06)
>>> mud = Rheology(tau0_pa=5.0, kappa_pa_sn=1.0, rho_kg_m3=1150.0)
>>> mud.law
'HerschelBulkley'
>>> round(mud.apparent_viscosity_pa_s(10.0), 4)     # (5 + 1·10^0.7)/10 Pa·s
1.0012
>>> round(mud.nu0, 6)                               # cap: ν at γ̇_c = 1 s⁻¹, m²/s
0.005217
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillstring.errors import SimulationError

#: Consistency used for a design point with κ = 0, Pa·sⁿ (water-like; see module docstring).
KAPPA_FLOOR_PA_SN = 1.0e-3
#: Smallest apparent dynamic viscosity, Pa·s (water at 20 °C).
MU_FLOOR_PA_S = 1.0e-3
#: Flow-behaviour index of the case study's fluid (paper §2.1.1).
CASE_STUDY_N = 0.7
REGULARISATIONS = ("bi-viscosity", "papanastasiou")
_TABLE_POINTS = 160


@dataclass(frozen=True)
class Rheology:
    """A Herschel–Bulkley fluid τ = τ₀ + κγ̇ⁿ at density ρ (SI units).

    ``kappa_pa_sn`` below :data:`KAPPA_FLOOR_PA_SN` is raised to it (see
    :attr:`kappa_used`); the case records both.
    """

    tau0_pa: float
    kappa_pa_sn: float
    rho_kg_m3: float
    n: float = CASE_STUDY_N
    regularisation: str = "bi-viscosity"
    cap_shear_rate_s: float = 1.0

    def __post_init__(self) -> None:
        checks = {
            "tau0_pa": self.tau0_pa >= 0, "kappa_pa_sn": self.kappa_pa_sn >= 0,
            "rho_kg_m3": self.rho_kg_m3 > 0, "n": 0.1 <= self.n <= 1.5,
            "cap_shear_rate_s": self.cap_shear_rate_s > 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not (math.isfinite(value) and ok):
                raise SimulationError(
                    f"Rheology: {name}={value} is out of range (τ₀ ≥ 0 Pa, κ ≥ 0 Pa·s^n, "
                    "ρ > 0 kg/m³, 0.1 ≤ n ≤ 1.5, cap shear rate > 0 1/s)")
        if self.regularisation not in REGULARISATIONS:
            raise SimulationError(
                f"Rheology: regularisation={self.regularisation!r}; "
                f"choose one of {REGULARISATIONS}")

    @classmethod
    def newtonian(cls, mu_pa_s: float, rho_kg_m3: float) -> Rheology:
        """A Newtonian fluid of dynamic viscosity ``mu_pa_s`` (Pa·s)."""
        return cls(tau0_pa=0.0, kappa_pa_sn=mu_pa_s, rho_kg_m3=rho_kg_m3, n=1.0)

    @property
    def kappa_used(self) -> float:
        """κ actually simulated, Pa·sⁿ (κ raised to the floor)."""
        return max(self.kappa_pa_sn, KAPPA_FLOOR_PA_SN)

    @property
    def law(self) -> str:
        """OpenFOAM ``transportModel`` written for this fluid."""
        if self.tau0_pa > 0:
            bi = self.regularisation == "bi-viscosity"
            return "HerschelBulkley" if bi else "strainRateFunction"
        return "Newtonian" if self.n == 1.0 else "powerLaw"

    def apparent_viscosity_pa_s(self, shear_rate_s: float) -> float:
        """Unregularised τ(γ̇)/γ̇ at ``shear_rate_s`` (1/s), floored at :data:`MU_FLOOR_PA_S`."""
        g = float(shear_rate_s)
        if not g > 0:
            raise SimulationError(f"Rheology: shear rate {g} 1/s must be positive")
        mu = (self.tau0_pa + self.kappa_used * g**self.n) / g
        return max(mu, MU_FLOOR_PA_S) if self.law != "Newtonian" else self.kappa_used

    @property
    def nu0(self) -> float:
        """Kinematic viscosity cap ν₀ = ν(γ̇_c), m²/s."""
        return self.apparent_viscosity_pa_s(self.cap_shear_rate_s) / self.rho_kg_m3

    @property
    def nu_min(self) -> float:
        """Kinematic viscosity floor, m²/s."""
        return MU_FLOOR_PA_S / self.rho_kg_m3

    def nu_at(self, shear_rate_s: float) -> float:
        """Kinematic viscosity OpenFOAM applies at ``shear_rate_s`` (1/s), m²/s."""
        if self.law == "Newtonian":
            return self.kappa_used / self.rho_kg_m3
        rho, g = self.rho_kg_m3, max(float(shear_rate_s), 1e-300)
        if self.law == "strainRateFunction":
            m = 1.0 / self.cap_shear_rate_s
            mu = (self.tau0_pa * -math.expm1(-m * g) + self.kappa_used * g**self.n) / g
            return min(max(mu / rho, self.nu_min), self.nu0)
        return min(max(self.apparent_viscosity_pa_s(g) / rho, self.nu_min), self.nu0)

    def transport_properties(self) -> str:
        """Body of ``constant/transportProperties`` (after the FoamFile header)."""
        rho, n = self.rho_kg_m3, self.n
        nu = f"nu              [0 2 -1 0 0 0 0] {self.nu_at(1.0):.8g};\n"
        if self.law == "Newtonian":
            return f"transportModel  Newtonian;\n\n{nu}"
        k = self.kappa_used / rho
        if self.law == "powerLaw":
            return (
                f"transportModel  powerLaw;\n\n{nu}\npowerLawCoeffs\n{{\n"
                f"    k       [0 2 -1 0 0 0 0] {k:.8g};\n    n       [0 0 0 0 0 0 0] {n:.8g};\n"
                f"    nuMin   [0 2 -1 0 0 0 0] {self.nu_min:.8g};\n"
                f"    nuMax   [0 2 -1 0 0 0 0] {self.nu0:.8g};\n}}\n")
        if self.law == "HerschelBulkley":
            return (
                f"transportModel  HerschelBulkley;\n\n{nu}\nHerschelBulkleyCoeffs\n{{\n"
                f"    k       [0 2 -1 0 0 0 0] {k:.8g};\n    n       [0 0 0 0 0 0 0] {n:.8g};\n"
                f"    tau0    [0 2 -2 0 0 0 0] {self.tau0_pa / rho:.8g};\n"
                f"    nu0     [0 2 -1 0 0 0 0] {self.nu0:.8g};\n}}\n")
        rates = np.concatenate([[0.0], np.logspace(-4, 5, _TABLE_POINTS)])
        rows = "\n".join(f"        ({g:.6g} {self.nu_at(g) if g > 0 else self.nu0:.8g})"
                         for g in rates)
        return (
            f"transportModel  strainRateFunction;\n\n{nu}\nstrainRateFunctionCoeffs\n{{\n"
            f"    // Papanastasiou-regularised Herschel-Bulkley, nu(strain rate) in m^2/s\n"
            f"    function table\n    (\n{rows}\n    );\n}}\n")

    def as_dict(self) -> dict:
        """Record for ``case.json`` (SI units in the key names)."""
        return {
            "law": self.law, "tau0_pa": self.tau0_pa, "kappa_pa_sn": self.kappa_pa_sn,
            "kappa_used_pa_sn": self.kappa_used, "n": self.n, "rho_kg_m3": self.rho_kg_m3,
            "regularisation": self.regularisation, "cap_shear_rate_s": self.cap_shear_rate_s,
            "nu0_m2_s": self.nu0, "nu_min_m2_s": self.nu_min,
        }
