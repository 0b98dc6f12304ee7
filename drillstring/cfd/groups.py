"""Dimensionless groups of a pipe section oscillating in a fluid-filled annulus.

The fluid force per length on a rigid section of radius ``a`` translating as
x = A sin ωt in a rigid wellbore of radius ``b`` (centre offset ``e``) is written
F = −ρπa²(C_m ẍ + ω C_v ẋ) (:mod:`drillstring.cfd.theory`). For a Newtonian fluid, C_m
and C_v depend on three groups only (Chen, Wambsganss & Jendrzejczyk 1976 for e = 0;
Chen 1987, ch. 2, for the eccentric annulus):

* the gap ratio ``(b − a)/a`` (its log, :attr:`SectionGroups.log_gap`; Chen's radius
  ratio b/a = 1 + gap ratio),
* the eccentricity ratio ``ε = e/(b − a)`` (0 concentric, 1 touching the wall),
* the Stokes number ``β = ωa²/ν`` (its decimal log, :attr:`SectionGroups.log_stokes`).

A drilling fluid (Herschel–Bulkley τ = τ₀ + κγ̇ⁿ, regularised as the CFD stage runs it,
:mod:`drillstring.cfd.rheology`) enters through an apparent viscosity at a characteristic
shear rate, and through the share of that stress the yield stress carries:

* characteristic shear rate γ̇_c = √(γ̇_sq² + γ̇_ax²) with
  γ̇_sq = 6 ωA a/(b − a)², the wall shear rate of the fluid the section displaces (it
  sweeps 2aωA per length through the two gaps b − a: mean speed ωA a/(b − a), plane
  Poiseuille wall rate 6ū/h), and γ̇_ax = 6v/(b − a), the wall shear rate of the axial
  annular flow in the slot approximation (API RP 13D's Newtonian slot). The axial shear
  lowers a shear-thinning fluid's viscosity for the lateral motion too (in a 2-D section
  of a Newtonian fluid the axial flow and the lateral one are uncoupled, so v enters only
  through the viscosity);
* the CFD's regularisation: the bi-viscosity cap at γ̇_cap (1 s⁻¹ by default: the fluid
  is Newtonian below it, ν₀ = ν(γ̇_cap)), so γ̇_eff = max(γ̇_c, γ̇_cap);
* apparent viscosity μ_app = max(μ_floor, τ₀/γ̇_eff + κγ̇_eff^(n−1)) and
  β = ρωa²/μ_app;
* plastic share ``Bn* = τ₀/(τ₀ + κγ̇_effⁿ)`` ∈ [0, 1): 0 for a power-law or Newtonian
  fluid, → 1 for an ideal plastic (a bounded Bingham number, Bn/(1 + Bn)).

Why this shear rate: at the paper's section (a = 63.5 mm, b = 0.1 m, A = 0.5 mm,
f ≈ 3.3 Hz) the CFD's damping of a power-law and two yield-stress fluids equals the exact
Newtonian damping at the viscosity of the fluid at 1.5–2.9 s⁻¹ (drillstring/docs/cfd.md
study points L1, P1, P2 and P2 at A = 0.25 mm); γ̇_sq is 3.0 (1.5 at 0.25 mm) there
(μ_app 4.8 Pa·s at P2, whose CFD damping is the Newtonian one at 5.8 Pa·s), while ω
(21 s⁻¹) and ωA/(b − a) (0.29 s⁻¹) are far off. The campaign's residuals test
the choice over every geometry (:mod:`drillstring.cfd.coefficients`).

Units: SI throughout (m, Hz, kg/m³, Pa, Pa·sⁿ, m/s).

Examples
--------
>>> g = section_groups(a=0.0635, b=0.1, e=0.0, amplitude=5e-4, frequency=3.31,
...                    rho=800.0, tau=10.0, kappa=2.0, n=0.7)
>>> round(g.shear_rate, 3), round(g.viscosity, 3), round(g.plastic, 3)   # 1/s, Pa·s, 1
(2.974, 4.805, 0.7)
>>> round(g.radius_ratio, 4), round(g.log_stokes, 3)
(1.5748, 1.145)
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from drillstring.errors import SimulationError

__all__ = ["FACTORS", "SectionGroups", "section_groups", "shear_rate", "MU_FLOOR_PA_S",
           "CAP_SHEAR_RATE_S"]

#: The CFD's floor on the apparent viscosity, Pa·s (:data:`drillstring.cfd.rheology.MU_FLOOR_PA_S`).
MU_FLOOR_PA_S = 1.0e-3
#: The CFD's regularisation cap: the fluid is Newtonian below this shear rate, 1/s.
CAP_SHEAR_RATE_S = 1.0
#: The coefficient models' factors: (name, unit, what it is).
FACTORS = (("log_gap", "1", "ln((b − a)/a), the log of the gap-to-radius ratio"),
           ("eccentricity", "1", "e/(b − a)"),
           ("log_stokes", "1", "log10(ρωa²/μ_app), the Stokes number's decimal log"),
           ("plastic", "1", "τ₀/(τ₀ + κγ̇ⁿ), the yield stress's share of the stress"))


@dataclass(frozen=True)
class SectionGroups:
    """The groups of one section and the quantities they come from (SI units).

    ``shear_rate`` γ̇_c (1/s), ``viscosity`` μ_app (Pa·s), ``stokes`` β (1),
    ``radius_ratio`` b/a, ``eccentricity`` e/(b − a), ``plastic`` Bn*.
    """

    radius_ratio: float
    eccentricity: float
    stokes: float
    plastic: float
    shear_rate: float
    viscosity: float

    @property
    def log_gap(self) -> float:
        return math.log(self.radius_ratio - 1.0)

    @property
    def log_stokes(self) -> float:
        return math.log10(self.stokes)

    def factors(self) -> dict[str, float]:
        """The models' factor values, by name (:data:`FACTORS`)."""
        return {"log_gap": self.log_gap, "eccentricity": self.eccentricity,
                "log_stokes": self.log_stokes, "plastic": self.plastic}

    def as_dict(self) -> dict[str, float]:
        return {**asdict(self), **self.factors()}


def shear_rate(a: float, b: float, amplitude: float, frequency: float, v: float = 0.0) -> float:
    """Characteristic shear rate γ̇_c = √((6ωA a/(b − a)²)² + (6v/(b − a))²), 1/s.

    >>> round(shear_rate(0.0635, 0.1, 5e-4, 3.31), 3)
    2.974
    """
    gap = b - a
    squeeze = 6.0 * 2.0 * math.pi * frequency * amplitude * a / (gap * gap)
    axial = 6.0 * v / gap
    return math.hypot(squeeze, axial)


def section_groups(*, a: float, b: float, e: float, amplitude: float, frequency: float,
                   rho: float, tau: float, kappa: float, n: float, v: float = 0.0,
                   cap_shear_rate: float = CAP_SHEAR_RATE_S,
                   mu_floor: float = MU_FLOOR_PA_S) -> SectionGroups:
    """The groups of a section (module docstring), all inputs SI.

    ``a`` section radius, ``b`` wellbore radius, ``e`` centre offset (m); ``amplitude`` of
    the lateral oscillation (m) at ``frequency`` (Hz); fluid ``rho`` (kg/m³), ``tau`` (Pa),
    ``kappa`` (Pa·sⁿ), ``n``; axial mean velocity ``v`` (m/s). A Newtonian fluid is
    ``tau=0, n=1, kappa=μ``.
    """
    values = {"a": a, "b": b, "amplitude": amplitude, "frequency": frequency, "rho": rho,
              "n": n, "cap_shear_rate": cap_shear_rate, "mu_floor": mu_floor}
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0):
            raise SimulationError(f"section_groups: {name}={value!r} must be a positive number")
    for name, value in {"tau": tau, "kappa": kappa, "v": v}.items():
        if not (math.isfinite(value) and value >= 0):
            raise SimulationError(f"section_groups: {name}={value!r} must be ≥ 0")
    if not (b > a and 0.0 <= e < b - a):
        raise SimulationError(f"section_groups: need b > a and 0 ≤ e < b − a; got a={a} m, "
                              f"b={b} m, e={e} m")
    if tau == 0.0 and kappa == 0.0:
        raise SimulationError("section_groups: tau = kappa = 0 is an inviscid fluid; give "
                              "kappa > 0 (the CFD floors it at 1e-3 Pa·sⁿ)")
    rate = shear_rate(a, b, amplitude, frequency, v)
    eff = max(rate, cap_shear_rate)
    stress_viscous = kappa * eff ** n
    mu = max(mu_floor, (tau + stress_viscous) / eff)
    plastic = tau / (tau + stress_viscous)
    stokes = rho * 2.0 * math.pi * frequency * a * a / mu
    return SectionGroups(b / a, e / (b - a), stokes, plastic, rate, mu)
