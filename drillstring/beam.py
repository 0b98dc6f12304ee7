"""The pipe unit as a clamped–clamped Euler–Bernoulli beam in a fluid-filled annulus.

The paper's FSI experiment (Galagedarage Don & Rideout 2022, §2.1.2) excites the first
bending mode of one fixed–fixed pipe unit (:mod:`drillstring.geometry`). Its frequency
and modal mass serve the virtual FSI lab (:mod:`drillstring.casestudy.virtual_lab`) and
the CFD stage's spring–mass section (:func:`drillstring.cfd.section.paper_pipe_unit`),
so both read them here.

* f = (β₁L)²/(2πL²)·√(EI/μ_eff), β₁L = 4.730041 (Blevins, *Formulas for Natural
  Frequency and Mode Shape*, Table 8-1; simulation-notes.md §5.6), EI of the pipe body;
* μ_eff = μ + ρ·πr_i² (fluid inside) + C_a·ρ·πr_o², with C_a = (r_w² + r_o²)/(r_w² − r_o²)
  the potential-flow added-mass coefficient of a cylinder of the body radius r_o in a
  concentric rigid annulus (Chen, Wambsganss & Jendrzejczyk 1976);
* the flow-velocity softening of a clamped–clamped pipe conveying fluid,
  f = f₀·√(1 − (u/2π)²), u = v·L·√(ρπr_i²/EI) (Païdoussis, *Fluid–Structure
  Interactions* vol. 1, §3.3);
* modal mass at unit mid-span deflection μ_eff·L·∫φ²/φ(L/2)² = 0.3965·μ_eff·L.

Examples
--------
>>> beam = ClampedUnit()
>>> round(beam.natural_frequency(rho=0.0, v=0.0), 3)    # in air, E = 200 GPa
5.461
>>> round(mode_mass_ratio(), 4)
0.3965
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from drillstring.errors import SimulationError
from drillstring.geometry import PAPER_UNIT, PAPER_WELLBORE, PipeUnit, Wellbore

#: First clamped–clamped beam eigenvalue β₁L (Blevins, Formulas for natural frequency, Table 8-1).
BETA1_L = 4.730040744862704


@functools.cache
def mode_mass_ratio() -> float:
    """∫₀¹ φ² dξ / φ(½)² for the first clamped–clamped mode (≈ 0.3965).

    Computed on first use (scipy's quad), so importing the geometry stays light.
    """
    from scipy.integrate import quad

    b = BETA1_L
    s = (math.cosh(b) - math.cos(b)) / (math.sinh(b) - math.sin(b))

    def phi(x: float) -> float:
        return math.cosh(b * x) - math.cos(b * x) - s * (math.sinh(b * x) - math.sin(b * x))

    return quad(lambda x: phi(x) ** 2, 0.0, 1.0)[0] / phi(0.5) ** 2



@dataclass(frozen=True)
class ClampedUnit:
    """A pipe unit clamped at both ends inside a wellbore (first bending mode, SI units)."""

    unit: PipeUnit = PAPER_UNIT
    wellbore: Wellbore = PAPER_WELLBORE

    @property
    def added_mass_coefficient(self) -> float:
        """Potential-flow C_a of the pipe body in the concentric annulus (dimensionless)."""
        rw2, ro2 = self.wellbore.radius_m**2, self.unit.body.outer_radius_m**2
        return (rw2 + ro2) / (rw2 - ro2)

    def effective_mass_per_length(self, rho: float) -> float:
        """Pipe + internal fluid + confined added mass, kg/m, for fluid density ``rho`` (kg/m³)."""
        body = self.unit.body
        inner = rho * math.pi * body.inner_radius_m**2
        added = self.added_mass_coefficient * rho * math.pi * body.outer_radius_m**2
        return self.unit.mass_per_length_kg_m + inner + added

    @property
    def stiffness_per_length(self) -> float:
        """Modal stiffness per length k' = (β₁L)⁴·EI/L⁴ of the first mode, N/m²: the
        section spring of the uniform string with the unit's frequency, k' = μ_eff·ω²
        (:mod:`drillstring.zeta_convention`'s uniform equivalent, joint left out)."""
        return BETA1_L ** 4 * self.unit.bending_stiffness_n_m2 / self.unit.length_m ** 4

    def natural_frequency(self, rho: float, v: float) -> float:
        """First bending natural frequency in Hz at density ``rho`` (kg/m³), flow ``v`` (m/s)."""
        if rho < 0 or v < 0:
            raise SimulationError(
                f"clamped unit: rho={rho} kg/m^3 and v={v} m/s must be non-negative")
        ei, length = self.unit.bending_stiffness_n_m2, self.unit.length_m
        f0 = BETA1_L**2 / (2 * math.pi * length**2) * math.sqrt(
            ei / self.effective_mass_per_length(rho))
        u = v * length * math.sqrt(rho * math.pi * self.unit.body.inner_radius_m**2 / ei)
        return f0 * math.sqrt(1.0 - (u / (2 * math.pi)) ** 2)

    def modal_mass(self, rho: float) -> float:
        """Mass of the first mode normalised to unit mid-span deflection, kg."""
        return mode_mass_ratio() * self.effective_mass_per_length(rho) * self.unit.length_m
