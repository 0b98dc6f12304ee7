"""The lateral fluid force as added mass + damping per element (issue 21, simulator part).

References:
* Chen, Wambsganss & Jendrzejczyk (1976), J. Appl. Mech. 43:325–329: the exact force on a
  cylinder oscillating in a concentric viscous annulus (``drillstring.cfd.theory``), whose
  C_m, C_v at the section's wet frequency set a spring–mass section's f_n and ζ;
* the uniform-section rule c' = 2ζ·ω_wet·(m' + m_a') (``drillstring.zeta_convention``);
* a linear lumped chain's natural frequencies are the generalized eigenvalues K·φ = ω²·M·φ
  of its stiffness and mass matrices (any vibration text, e.g. Meirovitch, *Fundamentals
  of Vibrations*, §7.3), here with M augmented by the fluid's added mass.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg

from drillstring import layout as L
from drillstring import presets, simulate
from drillstring.build import build_model
from drillstring.cfd.theory import predict_spring_mass
from drillstring.config import FluidInputs, Geometry, apply_overrides
from drillstring.geometry import REFERENCE_2022_UNIT, StringSection, pipe_unit
from drillstring.kernel.rhs import rhs
from rsm.factors import Factor
from rsm.model import ResponseModel

M, LENGTH, R_IN, A, B = 196.8, 9.32, 0.0351, 0.06354, 0.1
RHO, NU = 1000.0, 1.0e-4
BORE = RHO * math.pi * R_IN ** 2  # kg/m of fluid moving with the pipe in its bore
#: a section held by a spring per length that gives 4.5 Hz without the annulus fluid
K_SECTION = (M / LENGTH + BORE) * (2 * math.pi * 4.5) ** 2


def constant(name: str, unit: str, value: float, beta: float) -> ResponseModel:
    """A coefficient model of the Stokes number that is ``value`` over its box."""
    return ResponseModel(factors=(Factor("stokes", 0.1 * beta, 10.0 * beta, "1"),),
                         response=name, response_unit=unit, terms=("Intercept",),
                         coefficients_actual={"Intercept": value})


def single_element(**models) -> object:
    """Element 1 alone on a lateral spring: its rotation is held by the speed source (set
    point 0), the joint to element 2 is made negligible (C_S = 1e3 m/N), no gravity, no
    other damper; the fluid is Newtonian (n = 1, κ the viscosity) and still."""
    fluid = FluidInputs(kind="constant", tau=0.0, kappa=RHO * NU, rho=RHO, v=0.0,
                        flow_index=1.0)
    cfg = presets.reference_2022(damping=0.0, drag=None, buoyancy=False, fluid=fluid)
    return apply_overrides(cfg, {
        "geometry.n_elements": 2, "geometry.gravity": 0.0, "top_drive.speed": 0.0,
        "pulse.element": 0, "unbalance.element": 0, "contact.wall_damping": 0.0,
        "supports.top_damping": 0.0, "supports.bottom_damping": 0.0,
        "compliance.shear": 1.0e3, "compliance.joint_damping": 0.0,
        "models.model_units": "declared", **{f"models.{k}": v for k, v in models.items()}})


def free_decay(cfg, t_end: float = 3.0) -> tuple[float, float]:
    """(f_n Hz, ζ) of element 1's free lateral oscillation from 1 mm: the damped period
    and the log decrement δ of successive peaks, ζ = δ/√(4π² + δ²) (the paper's Eq. 1–2),
    f_n = f_d/√(1 − ζ²)."""
    km = build_model(cfg, t_end)
    y0 = np.zeros(km.n_states)
    y0[km.state_names.index("displacement_e1_x")] = 1.0e-3
    res = simulate(cfg, t_end=t_end, rtol=1e-9, output_rate=4000.0, y0=y0)
    x, t = res.states[:, km.state_names.index("displacement_e1_x")], res.t
    k = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    # each peak refined by the parabola through its three samples
    d = 0.5 * (x[k - 1] - x[k + 1]) / (x[k - 1] - 2 * x[k] + x[k + 1])
    tp = t[k] + d * (t[1] - t[0])
    xp = x[k] - 0.25 * (x[k - 1] - x[k + 1]) * d
    delta = float(np.mean(np.log(xp[:-1] / xp[1:])))
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    return 1.0 / float(np.mean(np.diff(tp))) / math.sqrt(1 - zeta ** 2), zeta


def test_a_single_element_decays_with_the_sections_coefficients():
    # Chen et al. 1976 (exact, Newtonian, concentric): the section's harmonic f_n and ζ
    # with m' (structure + bore fluid) and k' per length; C_m, C_v taken at that f_n
    p = predict_spring_mass(M / LENGTH + BORE, K_SECTION, A, B, RHO, NU)
    beta = 2 * math.pi * p.f_n * A * A / NU
    for added, damping in ((constant("C_m", "1", p.c_m, beta), constant("C_v", "1", p.c_v, beta)),
                           (constant("m_a", "kg/m", p.added_mass, beta),
                            constant("c", "N*s/m^2", p.damping, beta))):
        cfg = single_element(added_mass=added, damping="coefficient", damping_model=damping,
                             coefficient_frequency=p.f_n)
        cfg = apply_overrides(cfg, {"supports.top_stiffness": K_SECTION * LENGTH})
        f_n, zeta = free_decay(cfg)
        assert f_n == pytest.approx(p.f_n, rel=0.01)
        assert zeta == pytest.approx(p.zeta, rel=0.01)
    # without the fluid's inertia the same spring gives the dry 4.5 Hz (bore fluid left out)
    dry = single_element(damping="fixed", damping_value=0.0)
    dry = apply_overrides(dry, {"supports.top_stiffness": K_SECTION * LENGTH})
    assert free_decay(dry, 1.0)[0] == pytest.approx(4.5 * math.sqrt((M / LENGTH + BORE)
                                                                    / (M / LENGTH)), rel=1e-3)


def test_a_unit_zeta_becomes_the_damper_of_the_uniform_section_rule():
    # c' = 2ζ·ω_wet·(m' + m_a') with ω_wet = √(k'/(m' + m_a')): an element on the unit's own
    # stiffness k'·L, with the potential-flow added mass, decays with the model's ζ and
    # the unit's wet frequency
    zeta = ResponseModel(factors=(Factor("rho", 0.0, 2000.0, "kg/m^3"),), response="zeta",
                         response_unit="1", terms=("Intercept",),
                         coefficients_actual={"Intercept": 0.08})
    cfg = single_element(added_mass="potential", damping="model", damping_model=zeta,
                         zeta_convention="unit")
    ep = build_model(cfg, 1.0).model.elem[0]
    cfg = apply_overrides(cfg, {"supports.top_stiffness": ep[L.EP_KUNIT] * LENGTH})
    wet = M / LENGTH + RHO * (ep[L.EP_BORE] + ep[L.EP_POTENTIAL])
    c_m = (B * B + A * A) / (B * B - A * A)  # concentric potential flow (Chen 1987, ch. 2)
    assert ep[L.EP_POTENTIAL] == pytest.approx(math.pi * A * A * c_m, rel=1e-12)
    f_n, z = free_decay(cfg)
    assert z == pytest.approx(0.08, rel=0.01)
    assert f_n == pytest.approx(math.sqrt(ep[L.EP_KUNIT] / wet) / (2 * math.pi), rel=0.01)


def _lateral_block(km) -> np.ndarray:
    """Indices of the x–z plane's lateral states (x translation, rotation about y, the
    joints' x shift and y rotation, the bottom spring's x), which decouple from the rest
    about the resting, non-spinning string."""
    keep = []
    for i, name in enumerate(km.state_names):
        if (name.startswith(("displacement_e", "momentum_e", "joint_shift_j"))
                and name.endswith("_x")) or (name.startswith(
                ("angle_e", "angular_momentum_e", "joint_rotation_j")) and name.endswith("_y")) \
                or name == "bottom_spring_x":
            keep.append(i)
    return np.array(keep)


def _simulator_frequencies(cfg) -> np.ndarray:
    """Natural frequencies (Hz) of the simulator's x–z lateral dynamics: the eigenvalues of
    its right-hand side's Jacobian (central differences) at rest."""
    km = build_model(cfg, 1.0)
    data, n = km.data(), km.n_states
    keep = _lateral_block(km)
    jac = np.zeros((keep.size, keep.size))
    f_plus, f_minus = np.empty(n), np.empty(n)
    for c, j in enumerate(keep):
        y = np.zeros(n)
        y[j] = 1e-7
        rhs(0.0, y, f_plus, km.model, data)
        y[j] = -1e-7
        rhs(0.0, y, f_minus, km.model, data)
        jac[:, c] = (f_plus[keep] - f_minus[keep]) / 2e-7
    lam = np.linalg.eigvals(jac)
    w = np.abs(lam.imag[lam.imag > 1e-6])
    return np.sort(w) / (2 * math.pi)


def _independent_frequencies(cfg, added: np.ndarray) -> np.ndarray:
    """The planar chain's natural frequencies (Hz) from K·φ = ω²·M·φ, written from the
    reference model's joints (shear spring on the end points' relative displacement,
    bending spring on the relative rotation), its supports and element 1's held rotation,
    with M = diag(m + M_a, I_xx + M_a·L²/12) (the strip integral of the added mass)."""
    km = build_model(cfg, 1.0)
    par, elem, joints = km.model.par, km.model.elem, km.model.joints
    n, half = int(par[L.P_N]), 0.5 * par[L.P_L]
    dof = 2 * n - 1  # x_1..x_n, θ_2..θ_n (θ_1 held by the speed source)

    def x(i):
        return i

    def th(i):
        return n + i - 1 if i > 0 else None

    def end(i, sign):
        """Row vector of the end point's lateral displacement x_i ± (L/2)·θ_i."""
        r = np.zeros(dof)
        r[x(i)] = 1.0
        if th(i) is not None:
            r[th(i)] = sign * half
        return r

    stiffness = np.zeros((dof, dof))
    for j in range(n - 1):
        q = end(j, +1) - end(j + 1, -1)
        stiffness += joints[j, L.JP_KS] * np.outer(q, q)
        b = np.zeros(dof)
        if th(j) is not None:
            b[th(j)] = 1.0
        b[th(j + 1)] -= 1.0
        stiffness += joints[j, L.JP_KB] * np.outer(b, b)
    top, bottom = end(0, -1), end(n - 1, +1)
    stiffness += par[L.P_KTOP] * np.outer(top, top) + par[L.P_KBOT] * np.outer(bottom, bottom)
    mass = np.zeros(dof)
    for i in range(n):
        mass[x(i)] = elem[i, L.EP_M] + added[i]
        if th(i) is not None:
            mass[th(i)] = elem[i, L.EP_IXX] + added[i] * par[L.P_L] ** 2 / 12.0
    omega2 = scipy.linalg.eigh(stiffness, np.diag(mass), eigvals_only=True)
    return np.sqrt(omega2) / (2 * math.pi)


#: 14 reference units over 4 heavy-weight joints over 4 collars (drillstring.geometry's catalogue)
MIXED = Geometry(n_elements=22, sections=(
    StringSection(REFERENCE_2022_UNIT, 14), StringSection(pipe_unit("5in-HWDP-NC50"), 4),
    StringSection(pipe_unit("DC-6.5x2.25-NC46"), 4)))


@pytest.mark.parametrize("added_mass", [None, "potential"])
@pytest.mark.parametrize("geometry", [None, MIXED], ids=["uniform", "mixed"])
def test_lateral_frequencies_with_added_mass_equal_the_mass_augmented_eigenproblem(
        added_mass, geometry):
    fluid = FluidInputs(kind="constant", tau=0.0, kappa=0.1, rho=RHO, v=0.0)
    cfg = presets.reference_2022(damping=0.0, drag=None, buoyancy=False, fluid=fluid)
    if geometry is not None:
        cfg = replace(cfg, geometry=geometry)
    cfg = apply_overrides(cfg, {
        "geometry.gravity": 0.0, "top_drive.speed": 0.0, "pulse.element": 0,
        "unbalance.element": 0, "contact.wall_damping": 0.0, "supports.top_damping": 0.0,
        "supports.bottom_damping": 0.0, "compliance.joint_damping": 0.0,
        "models.added_mass": added_mass})
    elem = build_model(cfg, 1.0).model.elem
    # each element's own M_a = ρ·(A_bore + πa²·C_m)·L (0 without added mass)
    per_element = np.zeros(22) if added_mass is None else \
        RHO * (elem[:, L.EP_BORE] + elem[:, L.EP_POTENTIAL]) * LENGTH
    independent = _independent_frequencies(cfg, per_element)
    simulator = _simulator_frequencies(cfg)
    lowest = independent[:6]
    matched = np.array([simulator[np.argmin(np.abs(simulator - f))] for f in lowest])
    np.testing.assert_allclose(matched, lowest, rtol=0.005)
    if added_mass is not None:
        # the fluid lowers every lateral mode (here by ~1/√(1 + M_a/m) for the mass-dominated
        # ones), so the comparison is not the dry string's
        dry = _independent_frequencies(cfg, np.zeros(22))[:6]
        assert np.all(lowest < 0.9 * dry)
