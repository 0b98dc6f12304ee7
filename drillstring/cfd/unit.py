"""The paper's pipe unit as a wet beam: strip model of its fluid forces and its modal values.

The unit (Galagedarage Don & Rideout 2022, §2.1.2, Fig. 4) is two half pipe bodies and the
tool joint at mid-span, clamped at both ends, in a rigid wellbore of radius b, displaced
by a uniform eccentricity e. Its experiment is the free decay of the first clamped–clamped
bending mode after a mid-span impulse, ζ from the log decrement (the paper's Eq. 1–2).

Strip model. Every cross-section of the unit feels the 2-D fluid force of its own local
annulus (radius a(z), gap b − a(z) − e at the narrow side): per length, for a displacement
w(z) e^{st},

    f(z) = −q(z, s) s² w(z),    q = ρπa² H(s),    H = C_m − i C_v  at s = iω,

with H the section's complex force coefficient (:mod:`drillstring.cfd.theory` for a
Newtonian concentric annulus; a CFD section run measures H at the forcing frequency). The
beam (Euler–Bernoulli, Hermite finite elements, the joint's own stiffness and mass) with
these strips gives the nonlinear eigenproblem

    [K + s² (M_s + Σ_p q_p(s) M_p)] φ = 0,

M_s the structure plus the fluid in the bore, M_p the unit-coefficient mass matrix of part
p (body, joint). Two readings of it, as for a section:

* **free decay** (the paper's experiment): the oscillatory root s of the first mode,
  f_n = |s|/2π and ζ = −Re s/|s|, which equals the log-decrement ζ = δ/√(4π² + δ²) of
  the decaying mode (Eq. 1–2);
* **harmonic** (what a forced run at resonance measures): ω_n with K φ = ω_n² (M_s +
  Σ Re q_p M_p) φ and ζ = C/(2 ω_n M) with the modal damping C = Σ c'_p W_p.

Modal values are those of the mode normalised to unit mid-span deflection, φ(L/2) = 1,
the point where the paper strikes and measures: W_p = φᵀ M_p φ = ∫_p φ² dz is the
weight of part p; the modal added mass is Σ m_a'_p W_p and the modal damping
C = Σ c'_p W_p. These are the unit's physical outputs beside the per-length section
coefficients (m_a' = ρπa² C_m, c' = ρπa² ω C_v), from which
:mod:`drillstring.zeta_convention` builds a simulator's damper.

d_min is the paper's Eq. 5 measured from the unit's largest radius, the tool joint's:
d_min = b − r_joint − e, so the body sits at the local gap d_min + (r_joint − r_body).

Examples
--------
>>> unit = PipeUnitModel()
>>> round(unit.joint.length_m, 4), round(unit.steel_density_kg_m3, 1)
(0.4699, 7850.3)
>>> round(unit.dry_frequency_hz(), 3)                 # Hz, clamped–clamped, in air
5.19
>>> round(unit.local_gap_m("body", d_min_m=0.002) * 1e3, 2)   # mm
21.05
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg, optimize

from drillstring.errors import SimulationError
from drillstring.geometry import PAPER_UNIT, PAPER_WELLBORE

__all__ = [
    "Part",
    "PipeUnitModel",
    "UnitRoot",
    "UnitHarmonic",
    "measured_coefficient",
    "ELEMENTS_PER_METRE",
]

#: Beam elements per metre of the unit (the joint gets at least 8). The first wet mode's f_n
#: and ζ change by < 1e-7 from 12 to 24 per metre; much finer meshes lose digits to
#: round-off (the stiffness matrix's condition number grows as the fourth power of the count).
ELEMENTS_PER_METRE = 12.0

#: Real wet modes the free-decay root is solved on (the first mode's frequency and damping
#: change by < 1e-10 from 8 to 12 modes).
MODAL_BASIS = 12

#: ``q(s)`` of one part: complex fluid mass per length ρπa²H(s), kg/m, at Laplace variable s (1/s).
FluidMass = Callable[[complex], complex]


@dataclass(frozen=True)
class Part:
    """A length of the unit with one cross-section (SI units).

    ``outer_radius_m`` is the radius the annulus fluid sees, ``inner_radius_m`` the bore
    (its fluid moves with the pipe), ``length_m`` the axial extent.
    """

    name: str
    outer_radius_m: float
    inner_radius_m: float
    length_m: float

    @property
    def steel_area_m2(self) -> float:
        return math.pi * (self.outer_radius_m ** 2 - self.inner_radius_m ** 2)

    @property
    def second_moment_m4(self) -> float:
        return math.pi / 4 * (self.outer_radius_m ** 4 - self.inner_radius_m ** 4)

    @property
    def bore_area_m2(self) -> float:
        return math.pi * self.inner_radius_m ** 2

    @property
    def fluid_reference_mass_kg_m(self) -> float:
        """ρπa² per unit density (m²): multiply by ρ for the displaced fluid mass per length."""
        return math.pi * self.outer_radius_m ** 2


@dataclass(frozen=True)
class UnitRoot:
    """The first mode's free-decay root of the wet unit.

    ``s`` (1/s) the complex eigenvalue; ``f_n`` = |s|/2π in Hz and ``zeta`` = −Re s/|s|
    (NaN when the mode is overdamped: no oscillatory root, no log decrement);
    ``log_decrement`` δ = 2πζ/√(1 − ζ²) (the paper's Eq. 1); ``iterations`` of the
    nonlinear eigen-solve.
    """

    s: complex
    f_n: float
    zeta: float
    log_decrement: float
    iterations: int


@dataclass(frozen=True)
class UnitHarmonic:
    """Harmonic (forced-at-resonance) reading of the wet unit and its modal values.

    ``f_n`` Hz solves ω² = K/M(ω); ``zeta`` = C/(2ω_n M) (may exceed 1: then the unit is
    overdamped). Modal values for φ(L/2) = 1: ``stiffness`` K (N/m), ``structural_mass``
    (steel + bore fluid, kg), ``added_mass`` (kg), ``damping`` C (N·s/m). ``weights``
    W_p = ∫_p φ² dz per part (m); ``added_mass_per_length`` m_a' (kg/m) and
    ``damping_per_length`` c' (N·s/m²) of each part at f_n.
    """

    f_n: float
    zeta: float
    stiffness: float
    structural_mass: float
    added_mass: float
    damping: float
    weights: dict[str, float]
    added_mass_per_length: dict[str, float]
    damping_per_length: dict[str, float]
    deflection_ratio: dict[str, float]

    @property
    def total_mass(self) -> float:
        return self.structural_mass + self.added_mass


def _paper_parts() -> tuple[Part, Part]:
    """Body and joint of :data:`drillstring.geometry.PAPER_UNIT`."""
    u, j = PAPER_UNIT, PAPER_UNIT.tool_joint
    return (Part("body", u.body.outer_radius_m, u.body.inner_radius_m, u.length_m - j.length_m),
            Part("joint", j.outer_radius_m, j.inner_radius_m, j.length_m))


def _hermite(length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (per EI) and consistent mass (per μ) matrices of a Hermite beam element."""
    h = length
    k = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                  [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h ** 3
    m = np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                  [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]]) \
        * h / 420
    return k, m


@dataclass(frozen=True)
class PipeUnitModel:
    """The clamped–clamped pipe unit: two half bodies and a mid-span tool joint (SI units).

    Defaults are the paper's unit of the one geometry (:data:`drillstring.geometry.PAPER_UNIT`:
    3½ in 13.30 lb/ft pipe, NC38 joint of 5 in OD, API Spec 5DP pin + box tong length 18½ in;
    196.8 kg over 9.32 m, E = 200 GPa) in its r_w = 0.1 m wellbore. The steel density is the
    one that puts the unit's mass on this geometry (:attr:`steel_density_kg_m3`, 7850 kg/m³
    for the defaults).
    """

    body: Part = field(default_factory=lambda: _paper_parts()[0])
    joint: Part = field(default_factory=lambda: _paper_parts()[1])
    mass_kg: float = PAPER_UNIT.mass_kg
    youngs_modulus_pa: float = PAPER_UNIT.youngs_modulus_pa
    wellbore_radius_m: float = PAPER_WELLBORE.radius_m

    def __post_init__(self) -> None:
        for name in ("mass_kg", "youngs_modulus_pa", "wellbore_radius_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise SimulationError(f"PipeUnitModel: {name}={value!r} must be a positive number")
        for part in self.parts:
            if not (0 <= part.inner_radius_m < part.outer_radius_m < self.wellbore_radius_m
                    and part.length_m > 0):
                raise SimulationError(
                    f"PipeUnitModel: part {part.name!r} needs 0 ≤ inner radius < outer radius "
                    f"< wellbore radius {self.wellbore_radius_m} m and a positive length; got "
                    f"{part}")

    @classmethod
    def from_geometry(cls, unit, wellbore) -> PipeUnitModel:
        """The model of a :class:`drillstring.geometry.PipeUnit` in a ``Wellbore``."""
        joint = unit.tool_joint
        if joint is None:
            raise SimulationError(f"unit {unit.name!r} has no tool joint; the strip model "
                                  "needs the joint at mid-span")
        body = unit.body
        return cls(body=Part("body", body.outer_radius_m, body.inner_radius_m,
                             unit.length_m - joint.length_m),
                   joint=Part("joint", joint.outer_radius_m, joint.inner_radius_m,
                              joint.length_m),
                   mass_kg=unit.mass_kg, youngs_modulus_pa=unit.youngs_modulus_pa,
                   wellbore_radius_m=wellbore.radius_m)

    @property
    def parts(self) -> tuple[Part, Part]:
        return (self.body, self.joint)

    @property
    def length_m(self) -> float:
        return self.body.length_m + self.joint.length_m

    @property
    def steel_density_kg_m3(self) -> float:
        volume = sum(p.steel_area_m2 * p.length_m for p in self.parts)
        return self.mass_kg / volume

    @property
    def concentric_gap_m(self) -> float:
        """d_min of the concentric unit: wellbore minus the joint radius, m."""
        return self.wellbore_radius_m - self.joint.outer_radius_m

    def eccentricity_m(self, d_min_m: float) -> float:
        """Uniform offset e = b − r_joint − d_min (Eq. 5, d_min from the joint radius), m."""
        if not (math.isfinite(d_min_m) and 0.0 < d_min_m <= self.concentric_gap_m + 1e-12):
            raise SimulationError(
                f"PipeUnitModel: d_min={d_min_m * 1e3:g} mm must lie in (0, "
                f"{self.concentric_gap_m * 1e3:g}] mm (wellbore minus joint radius)")
        return max(self.concentric_gap_m - d_min_m, 0.0)

    def part(self, name: str) -> Part:
        for p in self.parts:
            if p.name == name:
                return p
        raise SimulationError(f"PipeUnitModel: no part {name!r}; parts are body, joint")

    def local_gap_m(self, name: str, d_min_m: float) -> float:
        """Narrowest wall gap of part ``name`` at the unit's d_min (m)."""
        return self.wellbore_radius_m - self.part(name).outer_radius_m \
            - self.eccentricity_m(d_min_m)

    # --- finite elements -----------------------------------------------------------------

    def _mesh(self) -> list[tuple[str, float]]:
        """(part, element length) from z = 0 to L: body half, joint, body half."""
        half = 0.5 * self.body.length_m
        n_half = max(4, math.ceil(half * ELEMENTS_PER_METRE))
        n_joint = 2 * max(4, math.ceil(0.5 * self.joint.length_m * ELEMENTS_PER_METRE))
        return ([("body", half / n_half)] * n_half + [("joint", self.joint.length_m / n_joint)]
                * n_joint + [("body", half / n_half)] * n_half)

    def matrices(self, rho: float) -> dict[str, np.ndarray]:
        """Clamped–clamped FE matrices: ``K`` (N/m), ``M_s`` (steel + bore fluid at ``rho``
        kg/m³, kg) and one unit-coefficient mass matrix per part (m), free DOFs only, in
        Jacobi-scaled coordinates (unit stiffness diagonal; a physical DOF is the scaled one
        times its entry of ``scale``); the mid-span deflection is DOF ``mid``."""
        mesh = self._mesh()
        n_dof = 2 * (len(mesh) + 1)
        k_glob = np.zeros((n_dof, n_dof))
        m_glob = np.zeros((n_dof, n_dof))
        parts = {p.name: np.zeros((n_dof, n_dof)) for p in self.parts}
        steel = self.steel_density_kg_m3
        for i, (name, h) in enumerate(mesh):
            p = self.part(name)
            ke, me = _hermite(h)
            sl = slice(2 * i, 2 * i + 4)
            k_glob[sl, sl] += self.youngs_modulus_pa * p.second_moment_m4 * ke
            m_glob[sl, sl] += (steel * p.steel_area_m2 + rho * p.bore_area_m2) * me
            parts[name][sl, sl] += me
        free = np.arange(2, n_dof - 2)
        # Jacobi scaling: translations and rotations get unit stiffness diagonals, which keeps
        # the eigen-solves accurate to round-off (unscaled, λ₁ loses ~7 digits)
        scale = 1.0 / np.sqrt(np.diag(k_glob)[free])
        sym = np.outer(scale, scale)
        mid = 2 * (len(mesh) // 2) - 2
        out = {"K": k_glob[np.ix_(free, free)] * sym, "M_s": m_glob[np.ix_(free, free)] * sym,
               "mid": np.array([mid]), "scale": scale}
        out.update({n: m[np.ix_(free, free)] * sym for n, m in parts.items()})
        return out

    def dry_frequency_hz(self) -> float:
        """First clamped–clamped bending frequency in vacuum (no fluid anywhere), Hz."""
        return self.frequency_without_annulus_hz(0.0)

    def frequency_without_annulus_hz(self, rho: float) -> float:
        """First bending frequency with the bore full of fluid of density ``rho`` (kg/m³) and
        no annulus fluid, Hz: the ceiling of any wet f_n (added mass is positive)."""
        mats = self.matrices(rho)
        lam = linalg.eigh(mats["K"], mats["M_s"], eigvals_only=True, driver="gv")
        return math.sqrt(lam[0]) / (2 * math.pi)

    # --- wet readings ---------------------------------------------------------------------

    def harmonic(self, fluid: Mapping[str, FluidMass], rho: float, *,
                 rtol: float = 1e-13) -> UnitHarmonic:
        """Harmonic reading: ω_n with K φ = ω² (M_s + Σ Re q_p(iω) M_p) φ and ζ = C/(2ω_n M).

        ``fluid[part](s)`` returns q_p(s) = ρπa_p² H_p(s) (kg/m); ``rho`` (kg/m³) fills the
        bore.
        """
        mats = self.matrices(rho)

        def first_mode(omega: float) -> tuple[float, np.ndarray]:
            mass = mats["M_s"] + sum(complex(fluid[p](1j * omega)).real * mats[p]
                                     for p in fluid)
            lam, vec = linalg.eigh(mats["K"], mass, driver="gv")
            return math.sqrt(lam[0]), vec[:, :1]

        def gap(omega: float) -> float:
            try:
                return first_mode(omega)[0] - omega
            except linalg.LinAlgError:
                # a measured q continued far from its frequencies can make the mass indefinite;
                # a vanishing mass means a high frequency: the root lies above this ω
                return omega

        low, high = 2 * math.pi * self.dry_frequency_hz() * np.array([0.5, 1.0])
        for _ in range(60):          # bracket the fixed point ω = ω₁(ω)
            if gap(low) > 0 > gap(high):
                break
            low, high = (low * 0.5, high) if gap(low) <= 0 else (low, high * 1.5)
        else:
            raise SimulationError("PipeUnitModel.harmonic: no wet frequency found (the fluid "
                                  "mass makes the unit's mass non-positive?)")
        omega = optimize.brentq(gap, low, high, xtol=1e-14, rtol=rtol)
        _, vec = first_mode(omega)
        # φ(L/2) = 1 in physical units (the solve works in Jacobi-scaled coordinates)
        mid = mats["mid"][0]
        phi = vec[:, 0] / (vec[mid, 0] * mats["scale"][mid])
        q = {p: complex(fluid[p](1j * omega)) for p in fluid}
        weights = {p: float(phi @ mats[p] @ phi) for p in (x.name for x in self.parts)}
        added = {p: q[p].real for p in q}
        damping = {p: -omega * q[p].imag for p in q}
        m_s = float(phi @ mats["M_s"] @ phi)
        m_a = sum(added[p] * weights[p] for p in q)
        c = sum(damping[p] * weights[p] for p in q)
        stiffness = float(phi @ mats["K"] @ phi)
        ratios = self._deflection_ratios(phi * mats["scale"])
        return UnitHarmonic(omega / (2 * math.pi), c / (2 * omega * (m_s + m_a)), stiffness,
                            m_s, m_a, c, weights, added, damping, ratios)

    def _deflection_ratios(self, dofs: np.ndarray) -> dict[str, float]:
        """∫_p |φ|³ dz / ∫_p φ² dz per part (4-point Gauss on the Hermite interpolant)."""
        full = np.concatenate([[0.0, 0.0], dofs, [0.0, 0.0]])
        xg, wg = np.polynomial.legendre.leggauss(4)
        xi = 0.5 * (xg + 1.0)
        shape = np.stack([1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3,
                          3 * xi**2 - 2 * xi**3, -xi**2 + xi**3])
        sums = {p.name: np.zeros(2) for p in self.parts}
        for i, (name, h) in enumerate(self._mesh()):
            w0, t0, w1, t1 = full[2 * i: 2 * i + 4]
            phi = np.abs(w0 * shape[0] + h * t0 * shape[1] + w1 * shape[2] + h * t1 * shape[3])
            sums[name] += 0.5 * h * np.array([np.sum(wg * phi**3), np.sum(wg * phi**2)])
        return {name: float(v[0] / v[1]) for name, v in sums.items()}

    def decay_root(self, fluid: Mapping[str, FluidMass], rho: float, *,
                   start: complex | None = None, tol: float = 1e-11,
                   max_iter: int = 200) -> UnitRoot:
        """Free-decay root of the first mode: s with det[K + s²(M_s + Σ q_p(s) M_p)] = 0.

        Solved by a secant iteration on s = √(−λ₁(s)), λ₁ the first eigenvalue of the
        linear problem frozen at s. ``start`` defaults to the harmonic estimate.
        """
        mats = self.matrices(rho)
        h = self.harmonic(fluid, rho)
        # Project on the first real modes at the harmonic frequency: exact symmetric solves
        # for the basis, and a small complex problem free of the stiff DOFs' round-off.
        w_h = 2 * math.pi * h.f_n
        mass_h = mats["M_s"] + sum(complex(fluid[p](1j * w_h)).real * mats[p] for p in fluid)
        basis = linalg.eigh(mats["K"], mass_h, driver="gv")[1][:, :MODAL_BASIS]
        k_red = basis.T @ mats["K"] @ basis
        m_red = {name: basis.T @ mats[name] @ basis for name in ("M_s", *fluid)}

        def image(s: complex) -> complex:
            mass = m_red["M_s"] + sum(complex(fluid[p](s)) * m_red[p] for p in fluid)
            lam = linalg.eigvals(k_red, mass)
            lam1 = lam[np.argmin(np.abs(lam))]
            root = -cmath.sqrt(-lam1)        # the decaying root: Re s ≤ 0
            return root.conjugate() if root.imag < 0 else root

        if start is None:
            w = w_h
            z = min(h.zeta, 0.99)
            start = complex(-z * w, w * math.sqrt(1 - z * z))
        s, used = self._secant(image, start, tol, max_iter)
        if s.imag <= 1e-9 * abs(s):
            return UnitRoot(s, abs(s) / (2 * math.pi), math.nan, math.nan, used)
        zeta = -s.real / abs(s)
        return UnitRoot(s, abs(s) / (2 * math.pi), zeta,
                        2 * math.pi * zeta / math.sqrt(1 - zeta * zeta), used)

    @staticmethod
    def _secant(image: Callable[[complex], complex], start: complex, tol: float,
                max_iter: int) -> tuple[complex, int]:
        """Fixed point s = image(s) by the secant method on g(s) = image(s) − s."""
        s0, g0 = start, image(start) - start
        s1 = s0 + g0
        for used in range(1, max_iter + 1):
            g1 = image(s1) - s1
            if abs(g1) <= tol * abs(s1):
                return s1 + g1, used
            denom = g1 - g0
            s_new = s1 + g1 if denom == 0 else s1 - g1 * (s1 - s0) / denom
            s0, g0, s1 = s1, g1, s_new
        raise SimulationError(f"PipeUnitModel.decay_root: no convergence in {max_iter} "
                              "iterations (strongly overdamped mode?)")

    def theory_fluid(self, rho: float, kinematic_viscosity: float,
                     eccentricity_m: float = 0.0) -> dict[str, FluidMass]:
        """q_p(s) of each part in a Newtonian annulus: concentric (Chen et al. 1976) or, at
        a uniform ``eccentricity_m``, the exact eccentric solution of
        :mod:`drillstring.cfd.eccentric`."""
        from drillstring.cfd.eccentric import eccentric_force_coefficient
        from drillstring.cfd.theory import annulus_force_coefficient

        def law(part: Part) -> FluidMass:
            ref = rho * part.fluid_reference_mass_kg_m
            a, b = part.outer_radius_m, self.wellbore_radius_m
            if eccentricity_m > 0:
                return lambda s: ref * eccentric_force_coefficient(a, b, eccentricity_m, s,
                                                                   kinematic_viscosity)
            return lambda s: ref * annulus_force_coefficient(a, b, s, kinematic_viscosity)

        return {p.name: law(p) for p in self.parts}


def measured_coefficient(points: list[tuple[float, float, float]]) -> FluidMass:
    """q(s) of a section from forced runs: (frequency Hz, added mass kg/m, damping N·s/m²).

    At s = iω a run measures q(iω) = m_a − i c/ω, i.e. the force per length −(m_a s² + c s)
    of an added mass and a damper. The continuation off the imaginary axis keeps that form,
    q(s) = A + B/s: one point gives A = m_a, B = c (exact for a frequency-independent added
    mass and damper, whatever ζ); two or more give complex A, B through the two points
    nearest in frequency to where q is evaluated (the fluid's frequency dependence there,
    to first order). A continuation straight in s instead misplaces the root of a heavily
    damped unit, whose s lies far from the forcing frequency's iω.

    >>> q = measured_coefficient([(4.0, 10.0, 8.0), (4.2, 10.0, 8.0)])
    >>> s = complex(-5.0, 20.0)                 # a constant m_a and c are continued exactly
    >>> abs(q(s) - (10.0 + 8.0 / s)) < 1e-12
    True
    """
    if not points:
        raise SimulationError("measured_coefficient: give at least one (frequency, added mass, "
                              "damping) point")
    pts = sorted((float(f), float(m), float(c)) for f, m, c in points)
    for f, _, _ in pts:
        if not (math.isfinite(f) and f > 0):
            raise SimulationError(f"measured_coefficient: frequency {f!r} Hz must be positive")
    if len(pts) == 1:
        _, mass, damping = pts[0]
        return lambda s: mass + damping / s

    def q(s: complex) -> complex:
        f_eval = abs(s) / (2 * math.pi)
        near = sorted(pts, key=lambda p: abs(p[0] - f_eval))[:2]
        (f1, m1, c1), (f2, m2, c2) = sorted(near)
        s1, s2 = 2j * math.pi * f1, 2j * math.pi * f2
        q1, q2 = m1 + c1 / s1, m2 + c2 / s2
        b = (q1 - q2) / (1 / s1 - 1 / s2)
        return q1 - b / s1 + b / s

    return q
