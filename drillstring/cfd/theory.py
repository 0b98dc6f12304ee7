"""Exact linear fluid forces on a pipe section oscillating in an annulus.

The validation reference of the OpenFOAM stage: a rigid circular cylinder of
radius ``a`` translating harmonically inside a fixed, rigid, concentric
cylinder of radius ``b`` filled with a viscous incompressible (Newtonian) fluid,
small amplitude (linearised, unsteady Stokes equations). Closed forms in
modified Bessel functions, after Chen, Wambsganss & Jendrzejczyk (1976),
"Added mass and damping of a vibrating rod in confined viscous fluids",
J. Appl. Mech. 43:325–329:

* stream function ψ = f(r) sin θ, f = A r + B a²/r + C I₁(λr) + D K₁(λr) with
  λ² = s/ν (s = iω for harmonic motion), no slip on both walls fixes A…D;
* the potential part A r + B a²/r carries the pressure p = −ρ s φ, the Bessel
  (vortical) part carries no pressure; the force per length is
  F = π a [ρ s (A a − B a) + μ f''(a)] for a unit displacement.

The force is written F = −ρπa² (C_m ẍ + ω C_v ẋ) (per unit length), i.e. the
complex coefficient H = C_m − i C_v = F / (ρπa² ω² X) for x = X e^{iωt};
``C_m`` is the added-mass coefficient and ``C_v`` the damping coefficient.

Limits checked in the tests: b → ∞ gives Stokes' (1851) oscillating cylinder
H = 1 + 4 K₁(λa)/(λa K₀(λa)); ν → 0 gives the inviscid concentric value
C_m = (b² + a²)/(b² − a²). The inviscid *eccentric* added mass comes from the
Möbius (bipolar-coordinate) map of the eccentric annulus onto a concentric one
(:func:`eccentric_added_mass_coefficient`).

Units: radii and eccentricity in m, frequency in Hz, kinematic viscosity in
m²/s, density in kg/m³, mass per length in kg/m, stiffness per length in N/m²
(N per m of deflection per m of pipe), damping per length in N·s/m².
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, special

from drillstring.cfd.section import Section
from drillstring.errors import SimulationError

__all__ = [
    "HydrodynamicCoefficients",
    "SectionPrediction",
    "wet_frequency_hz",
    "annulus_coefficients",
    "annulus_force_coefficient",
    "concentric_added_mass_coefficient",
    "eccentric_added_mass_coefficient",
    "predict_section",
    "predict_spring_mass",
    "stokes_coefficients",
    "stokes_force_coefficient",
]


def _check_geometry(inner_radius: float, outer_radius: float, eccentricity: float = 0.0) -> None:
    if not (inner_radius > 0 and math.isfinite(inner_radius)):
        raise SimulationError(f"inner_radius = {inner_radius!r} m: give the pipe's outer "
                              "radius, a positive number of metres")
    if not (outer_radius > inner_radius and math.isfinite(outer_radius)):
        raise SimulationError(f"outer_radius = {outer_radius!r} m must exceed inner_radius = "
                              f"{inner_radius!r} m (the wellbore wall encloses the pipe)")
    if not (0 <= eccentricity < outer_radius - inner_radius):
        raise SimulationError(f"eccentricity = {eccentricity!r} m must lie in [0, b − a) = "
                              f"[0, {outer_radius - inner_radius:g}) m (the pipe may not touch "
                              "the wall)")


def _check_positive(name: str, value: float, unit: str) -> None:
    if not (value > 0 and math.isfinite(value)):
        raise SimulationError(f"{name} = {value!r} {unit} must be a positive finite number")


def _bessel_basis(lam: complex, r: float, ref: float, kind: str) -> tuple[complex, complex,
                                                                           complex]:
    """y(λr)/y(λ·ref) and its first two r-derivatives for y = I₁ or K₁.

    Exponentially scaled Bessel functions keep the ratio finite when |λ|·(b − a)
    is large (thin Stokes layers): the unscaled I₁(λb) overflows near ν → 0.
    """
    z = lam * r
    if kind == "I":
        scale = cmath.exp(lam.real * (r - ref)) / special.ive(1, lam * ref)
        y, y0 = special.ive(1, z) * scale, special.ive(0, z) * scale
        dy = y0 - y / z                      # I₁'(z) = I₀(z) − I₁(z)/z
    else:
        scale = cmath.exp(-lam * (r - ref)) / special.kve(1, lam * ref)
        y, y0 = special.kve(1, z) * scale, special.kve(0, z) * scale
        dy = -y0 - y / z                     # K₁'(z) = −K₀(z) − K₁(z)/z
    d2y = ((z * z + 1) * y - z * dy) / (z * z)   # modified Bessel equation of order 1
    return y, lam * dy, lam * lam * d2y


def annulus_force_coefficient(inner_radius: float, outer_radius: float, s: complex,
                              kinematic_viscosity: float) -> complex:
    """Complex force coefficient H(s) = C_m − i C_v of a cylinder in a concentric annulus.

    ``s`` is the Laplace variable in 1/s (``1j * omega`` for harmonic motion at
    ω rad/s; a complex ``s`` with negative real part gives the analytic
    continuation used for a free decay). The fluid force per length on the
    inner cylinder for a displacement X e^{st} is F = −ρπa² s² H(s) X.

    Examples
    --------
    >>> h = annulus_force_coefficient(0.0635, 0.1, 2j * math.pi * 3.0, 1e-12)
    >>> round(h.real, 3)   # inviscid limit (b² + a²)/(b² − a²) = 2.3513
    2.351
    """
    a, b = float(inner_radius), float(outer_radius)
    _check_geometry(a, b)
    _check_positive("kinematic_viscosity", kinematic_viscosity, "m²/s")
    lam = cmath.sqrt(s / kinematic_viscosity)
    ia, iad, iadd = _bessel_basis(lam, a, b, "I")
    ib, ibd, _ = _bessel_basis(lam, b, b, "I")
    ka, kad, kadd = _bessel_basis(lam, a, a, "K")
    kb, kbd, _ = _bessel_basis(lam, b, a, "K")
    # rigid translation with velocity V = s·X (X = 1): f(a) = V a, f'(a) = V; no slip at b
    matrix = np.array([[a, a, ia, ka],
                       [1.0, -1.0, iad, kad],
                       [b, a * a / b, ib, kb],
                       [1.0, -a * a / (b * b), ibd, kbd]], dtype=complex)
    rhs = np.array([s * a, s, 0.0, 0.0], dtype=complex)
    coef_a, coef_b, coef_c, coef_d = np.linalg.solve(matrix, rhs)
    f2 = 2.0 * coef_b / a + coef_c * iadd + coef_d * kadd      # f''(a)
    # force per length per unit density: pressure of the potential part + wall shear
    force = math.pi * a * (s * (coef_a - coef_b) * a + kinematic_viscosity * f2)
    return complex(force / (-math.pi * a * a * s * s))


def stokes_force_coefficient(radius: float, s: complex, kinematic_viscosity: float) -> complex:
    """Stokes' (1851) unconfined oscillating cylinder: H = 1 + 4 K₁(λa)/(λa K₀(λa)).

    Same convention as :func:`annulus_force_coefficient` (its b → ∞ limit).

    Examples
    --------
    >>> h = stokes_force_coefficient(0.0635, 2j * math.pi * 3.0, 1e-4)
    >>> round(h.real, 4), round(-h.imag, 4)
    (1.1026, 0.1052)
    """
    _check_positive("radius", radius, "m")
    _check_positive("kinematic_viscosity", kinematic_viscosity, "m²/s")
    z = cmath.sqrt(s / kinematic_viscosity) * radius
    return complex(1.0 + 4.0 * special.kve(1, z) / (z * special.kve(0, z)))


@dataclass(frozen=True)
class HydrodynamicCoefficients:
    """Added-mass and damping coefficients at one frequency.

    ``c_m``, ``c_v`` are dimensionless (force per length
    F = −ρπa²(C_m ẍ + ω C_v ẋ)); ``stokes_number`` β = ω a²/ν (Chen et al.'s
    frequency parameter); ``frequency`` in Hz, ``kinematic_viscosity`` in m²/s,
    ``inner_radius``/``outer_radius`` in m.
    """

    inner_radius: float
    outer_radius: float
    frequency: float
    kinematic_viscosity: float
    c_m: float
    c_v: float

    @property
    def stokes_number(self) -> float:
        return 2 * math.pi * self.frequency * self.inner_radius ** 2 / self.kinematic_viscosity

    def added_mass(self, density: float) -> float:
        """Added mass per length m_a = ρπa² C_m in kg/m (``density`` in kg/m³)."""
        return density * math.pi * self.inner_radius ** 2 * self.c_m

    def damping(self, density: float) -> float:
        """Damping per length c = ρπa² ω C_v in N·s/m² (``density`` in kg/m³)."""
        return (density * math.pi * self.inner_radius ** 2 * 2 * math.pi * self.frequency
                * self.c_v)

    def __str__(self) -> str:
        return (f"Cylinder a = {self.inner_radius:g} m in annulus b = {self.outer_radius:g} m, "
                f"f = {self.frequency:.5g} Hz, nu = {self.kinematic_viscosity:.4g} m²/s "
                f"(beta = {self.stokes_number:.4g}): C_m = {self.c_m:.5g}, C_v = {self.c_v:.5g}")


def annulus_coefficients(inner_radius: float, outer_radius: float, frequency: float,
                         kinematic_viscosity: float) -> HydrodynamicCoefficients:
    """C_m and C_v of a cylinder oscillating at ``frequency`` Hz in a concentric annulus.

    Examples
    --------
    >>> c = annulus_coefficients(0.0635, 0.1, 3.0, 1e-6)
    >>> round(c.c_m, 3), round(c.c_v, 4)
    (2.388, 0.0368)
    """
    _check_positive("frequency", frequency, "Hz")
    h = annulus_force_coefficient(inner_radius, outer_radius, 2j * math.pi * frequency,
                                  kinematic_viscosity)
    return HydrodynamicCoefficients(float(inner_radius), float(outer_radius), float(frequency),
                                    float(kinematic_viscosity), h.real, -h.imag)


def stokes_coefficients(radius: float, frequency: float,
                        kinematic_viscosity: float) -> HydrodynamicCoefficients:
    """C_m and C_v of Stokes' unconfined oscillating cylinder (``outer_radius`` = inf)."""
    _check_positive("frequency", frequency, "Hz")
    h = stokes_force_coefficient(radius, 2j * math.pi * frequency, kinematic_viscosity)
    return HydrodynamicCoefficients(float(radius), math.inf, float(frequency),
                                    float(kinematic_viscosity), h.real, -h.imag)


def concentric_added_mass_coefficient(inner_radius: float, outer_radius: float) -> float:
    """Inviscid C_m = (b² + a²)/(b² − a²) of a cylinder in a concentric annulus.

    Examples
    --------
    >>> round(concentric_added_mass_coefficient(0.0635, 0.1), 4)
    2.3513
    """
    _check_geometry(inner_radius, outer_radius)
    a2, b2 = inner_radius ** 2, outer_radius ** 2
    return (b2 + a2) / (b2 - a2)


def wet_frequency_hz(section: Section, rho: float, eccentricity_m: float = 0.0) -> float:
    """Potential-flow estimate of a section's wet natural frequency, Hz.

    Added mass from the inviscid C_m of the (eccentric) annulus for motion along the
    line of centres (:func:`eccentric_added_mass_coefficient`); ``rho`` in kg/m³,
    ``eccentricity_m`` in m. The forced method drives the section at this frequency;
    the force's in-phase part then measures the actual added mass (viscosity included).

    >>> from drillstring.cfd.section import paper_pipe_unit
    >>> round(wet_frequency_hz(paper_pipe_unit(), 1000.0), 3)   # water, concentric
    3.391
    """
    c_m = eccentric_added_mass_coefficient(section.outer_radius_m, section.wellbore_radius_m,
                                           eccentricity_m)
    added = c_m * rho * math.pi * section.outer_radius_m**2
    total = section.moving_mass_per_length(rho) + added
    return math.sqrt(section.stiffness_per_length_n_m2 / total) / (2 * math.pi)


def eccentric_added_mass_coefficient(inner_radius: float, outer_radius: float,
                                     eccentricity: float, *, tol: float = 1e-14) -> float:
    """Inviscid added-mass coefficient C_m of a cylinder in an eccentric annulus.

    Potential flow, inner cylinder (radius a, centre offset e) moving, outer
    cylinder (radius b) fixed, no circulation. The Möbius map
    w = b(z − p)/(b² − p z), p the limiting point of the two circles inside
    the pipe (p(b²/p) = b² and (p − e)(b²/p − e) = a²), takes the eccentric
    annulus onto the concentric ring ρ₁ < |w| < 1 — this is the bipolar
    coordinate system of the classical two-cylinder solutions (Chen 1987,
    *Flow-Induced Vibration of Circular Cylindrical Structures*, ch. 2
    "fluid inertia coupling"; Mazur 1970). The kinetic energy is conformally
    invariant, so with q = p/b and L = −ln ρ₁ it sums to

        C_m = (b/a)² (1 − q²)² Σ_{n≥1} n q^{2(n−1)} ρ₁^{2n} coth(nL),

    the same for motion along and across the line of centres (2D potential
    flow: the self coefficients of a circle pair are equal, Chen 1987). At
    e = 0 the series is its first term, (b² + a²)/(b² − a²).

    Examples
    --------
    >>> round(eccentric_added_mass_coefficient(0.0635, 0.1, 0.0), 4)
    2.3513
    >>> round(eccentric_added_mass_coefficient(0.0635, 0.1, 0.02), 4)
    2.613
    """
    a, b, e = float(inner_radius), float(outer_radius), float(eccentricity)
    _check_geometry(a, b, e)
    if e == 0.0:
        return concentric_added_mass_coefficient(a, b)
    # limiting points x1·x2 = b², x1 + x2 = (b² + e² − a²)/e; p is the one inside the pipe
    half_sum = 0.5 * (b * b + e * e - a * a) / e
    p = b * b / (half_sum + math.sqrt(half_sum * half_sum - b * b))   # no cancellation at e → 0
    q = p / b
    rho1 = abs(b * (e + a - p) / (b * b - p * (e + a)))
    log_ratio = -math.log(rho1)
    ratio = (q * rho1) ** 2
    if not ratio < 1.0:   # only reachable through round-off at contact
        raise SimulationError(f"eccentricity = {e!r} m is too close to contact for the "
                              "conformal-map series; reduce it")
    n_terms = int(math.ceil(math.log(tol) / math.log(ratio))) + 2 if ratio > 0 else 1
    n = np.arange(1, n_terms + 1, dtype=float)
    terms = n * q ** (2 * (n - 1)) * rho1 ** (2 * n) / np.tanh(n * log_ratio)
    return float((b / a) ** 2 * (1 - q * q) ** 2 * terms.sum())


@dataclass(frozen=True)
class SectionPrediction:
    """Predicted wet natural frequency and damping ratio of a spring–mass pipe section.

    Two readings of the same linear theory:

    * ``f_n``, ``zeta`` — harmonic (forced-oscillation) definition: ω_n solves
      ω²(m + m_a(ω)) = k and ζ = c(ω_n)/(2√(k(m + m_a(ω_n)))) — what the forced
      method measures;
    * ``f_n_decay``, ``zeta_decay`` — the complex root s of
      (m + ρπa² H(s)) s² + k = 0 (free decay x ∝ e^{st}): f_n = |s|/2π,
      ζ = −Re s/|s| — what a free-decay fit measures (NaN if no oscillatory
      root was found, e.g. overdamped).

    ``added_mass`` kg/m and ``damping`` N·s/m² at ``f_n``; ``f_vacuum`` Hz is
    √(k/m)/2π without the annulus fluid.
    """

    f_n: float
    zeta: float
    f_n_decay: float
    zeta_decay: float
    c_m: float
    c_v: float
    added_mass: float
    damping: float
    f_vacuum: float

    def __str__(self) -> str:
        return "\n".join([
            "Spring-mass section in a viscous annulus (exact linear theory)",
            f"  without annulus fluid f_0 = {self.f_vacuum:.5g} Hz",
            f"  harmonic (forced)     f_n = {self.f_n:.5g} Hz, zeta = {self.zeta:.5g}",
            f"  free decay root       f_n = {self.f_n_decay:.5g} Hz, zeta = "
            f"{self.zeta_decay:.5g}",
            f"  at f_n: C_m = {self.c_m:.5g}, C_v = {self.c_v:.5g}, added mass "
            f"{self.added_mass:.5g} kg/m, damping {self.damping:.5g} N·s/m²",
        ])


def predict_section(section: Section, density: float,
                    kinematic_viscosity: float) -> SectionPrediction:
    """Wet f_n and ζ of a :class:`~drillstring.cfd.section.Section` in a concentric annulus.

    The moving mass includes the fluid in the pipe bore
    (:meth:`Section.moving_mass_per_length`); ``density`` in kg/m³,
    ``kinematic_viscosity`` in m²/s.

    Examples
    --------
    >>> from drillstring.cfd.section import paper_pipe_unit
    >>> p = predict_section(paper_pipe_unit(), 1000.0, 1e-6)
    >>> round(p.f_n, 3), round(p.zeta, 5)
    (3.378, 0.00397)
    """
    return predict_spring_mass(section.moving_mass_per_length(density),
                               section.stiffness_per_length_n_m2, section.outer_radius_m,
                               section.wellbore_radius_m, density, kinematic_viscosity)


def predict_spring_mass(mass_per_length: float, stiffness_per_length: float,
                        inner_radius: float, outer_radius: float, density: float,
                        kinematic_viscosity: float) -> SectionPrediction:
    """Wet f_n and ζ of a rigid section on a spring in a concentric viscous annulus.

    Examples
    --------
    The probe's section (30 kg/m, 4.5 Hz in vacuum, a = 63.5 mm, b = 0.1 m) in water:

    >>> k = 30.0 * (2 * math.pi * 4.5) ** 2
    >>> p = predict_spring_mass(30.0, k, 0.0635, 0.1, 1000.0, 1e-6)
    >>> round(p.f_n, 4), round(p.zeta, 5)
    (3.1759, 0.00376)
    """
    m, k, rho = float(mass_per_length), float(stiffness_per_length), float(density)
    _check_positive("mass_per_length", m, "kg/m")
    _check_positive("stiffness_per_length", k, "N/m²")
    _check_positive("density", rho, "kg/m³")
    a, b, nu = float(inner_radius), float(outer_radius), float(kinematic_viscosity)
    _check_geometry(a, b)
    _check_positive("kinematic_viscosity", nu, "m²/s")
    m_ref = rho * math.pi * a * a
    omega_0 = math.sqrt(k / m)

    def coefficient(omega: float) -> complex:
        return annulus_force_coefficient(a, b, 1j * omega, nu)

    def frequency_equation(omega: float) -> float:
        return omega * omega * (m + m_ref * coefficient(omega).real) - k

    # m_a > 0 lowers the frequency below the vacuum one; at ω → 0 the left side → −k
    omega_n = optimize.brentq(frequency_equation, omega_0 * 1e-6, omega_0, xtol=1e-13,
                              rtol=1e-13)
    h = coefficient(omega_n)
    added, damping = m_ref * h.real, -m_ref * omega_n * h.imag
    zeta = damping / (2.0 * math.sqrt(k * (m + added)))
    f_decay, zeta_decay = _decay_root(m, k, m_ref, a, b, nu, omega_n, zeta)
    return SectionPrediction(omega_n / (2 * math.pi), zeta, f_decay, zeta_decay, h.real,
                             -h.imag, added, damping, omega_0 / (2 * math.pi))


def _decay_root(m: float, k: float, m_ref: float, a: float, b: float, nu: float,
                omega_n: float, zeta: float) -> tuple[float, float]:
    """Oscillatory root of (m + ρπa² H(s)) s² + k = 0 near the harmonic estimate."""

    def residual(v: np.ndarray) -> list[float]:
        s = complex(v[0], v[1])
        r = ((m + m_ref * annulus_force_coefficient(a, b, s, nu)) * s * s + k) / k
        return [r.real, r.imag]

    start = np.array([-zeta * omega_n, omega_n * math.sqrt(max(1.0 - zeta * zeta, 0.01))])
    root, _info, ok, _msg = optimize.fsolve(residual, start, full_output=True, xtol=1e-13)
    s = complex(root[0], root[1])
    if ok != 1 or s.imag <= 0 or max(abs(x) for x in residual(root)) > 1e-9:
        return math.nan, math.nan
    return abs(s) / (2 * math.pi), -s.real / abs(s)
