"""One rigid pipe element: kinematics, field forces at its centre of mass (ref. model §Element).

Translational momentum p is inertial, angular momentum h is body-frame; the
end points A (top) and B (bottom) sit at r_A = (0, 0, −L/2) and
r_B = (0, 0, +L/2). The contact displacements are algebraic,
s_P = X_G + (A − I)·r_P (exact: ṡ_P = v_P, reference model §State).

Each element has its own section (``Model.elem``: mass, inertias, radii, clearances).
The lateral fluid force on it is an added mass and a damper, from the fluid stage
(:mod:`drillstring.kernel.fluid_force`). The added mass M_a = (m_a' + ρ·A_bore)·L (the
fluid the pipe moves around it and in its bore) acts across the pipe axis u = A·e_z: the inertia is
M = m·I + M_a·(I − u·uᵀ), so v = M⁻¹·p = p/(m + M_a) + M_a/(m·(m + M_a))·(u·p)·u
(Sherman–Morrison); the strip integral of m_a' over the element adds M_a·L²/12 to the
lateral rotary inertia (``strip_rotation``). Axially the fluid adds no mass. With the
mass depending on the fluid inputs, p = M·v keeps d(M·v)/dt = F (the Lagrangian form for
a mass that varies in time); the gap's effect on the added mass enters M only (the
½·vᵀ·(∂M/∂x)·v force of a gap-dependent added mass is left out: second order in the
lateral speed).
"""

from __future__ import annotations

from numba import njit

from drillstring import layout as L
from drillstring.kernel.kinematics import angle_rates, cross_add, mat_t_vec, mat_vec, rotation


@njit(cache=True, inline="always", error_model="numpy")
def kinematics(i: int, y, dy, eo: int, ho: int, elem, par, added: float, omega_top,
               wk) -> None:
    """Fill element ``i``'s scratch slots and write Θ̇ and Ẋ_G into ``dy``.

    ``added`` is the element's lateral added mass M_a (kg, 0 for none).
    """
    m, half = elem[i, L.EP_M], 0.5 * par[L.P_L]
    a = wk[i, L.W_A:L.W_A + 3]
    rotation(y[eo + L.E_ANGLE], y[eo + L.E_ANGLE + 1], y[eo + L.E_ANGLE + 2], a)
    ixx = elem[i, L.EP_IXX]
    if added != 0.0 and par[L.P_STRIP] != 0.0:
        ixx += added * par[L.P_L] * par[L.P_L] / 12.0
    wk[i, L.W_INERTIA, 0] = m + added
    wk[i, L.W_INERTIA, 1] = ixx
    wk[i, L.W_INERTIA, 2] = elem[i, L.EP_IZZ]
    w = wk[i, L.W_OM]
    if ho < 0:
        w[0], w[1], w[2] = omega_top[0], omega_top[1], omega_top[2]
    else:
        w[0] = y[ho] / ixx
        w[1] = y[ho + 1] / ixx
        w[2] = y[ho + 2] / elem[i, L.EP_IZZ]
    vg = wk[i, L.W_VG]
    p = eo + L.E_MOMENTUM
    if added == 0.0:
        for c in range(3):
            vg[c] = y[p + c] / m
    else:
        total = m + added
        along = added / (m * total) * (a[0, 2] * y[p] + a[1, 2] * y[p + 1]
                                       + a[2, 2] * y[p + 2])
        for c in range(3):
            vg[c] = y[p + c] / total + along * a[c, 2]
    vgb = wk[i, L.W_VGB]
    mat_t_vec(a, vg[0], vg[1], vg[2], vgb, 0)
    # ω × r with r = (0, 0, ∓L/2): (ω_y·r_z, −ω_x·r_z, 0)
    vab, vbb = wk[i, L.W_VAB], wk[i, L.W_VBB]
    vab[0] = vgb[0] - w[1] * half
    vab[1] = vgb[1] + w[0] * half
    vab[2] = vgb[2]
    vbb[0] = vgb[0] + w[1] * half
    vbb[1] = vgb[1] - w[0] * half
    vbb[2] = vgb[2]
    mat_vec(a, vab[0], vab[1], vab[2], wk[i, L.W_VA], 0)
    mat_vec(a, vbb[0], vbb[1], vbb[2], wk[i, L.W_VB], 0)
    sa, sb = wk[i, L.W_SA], wk[i, L.W_SB]
    for c in range(3):
        tilt = a[c, 2] - (1.0 if c == 2 else 0.0)
        sa[c] = y[eo + L.E_DISPLACEMENT + c] - half * tilt
        sb[c] = y[eo + L.E_DISPLACEMENT + c] + half * tilt
    angle_rates(y[eo + L.E_ANGLE + 1], y[eo + L.E_ANGLE + 2], w[0], w[1], w[2], dy,
                eo + L.E_ANGLE)
    for c in range(3):
        dy[eo + L.E_DISPLACEMENT + c] = vg[c]


@njit(cache=True, inline="always", error_model="numpy")
def per_length_damper(par) -> bool:
    """Whether the lateral damper is a damping per length (a coefficient model, or ζ by
    the pipe unit's convention), whose strip integral also damps the lateral rotation."""
    return (int(par[L.P_DAMP_MODE]) == L.DAMP_COEFFICIENT
            or (int(par[L.P_ZETA_CONVENTION]) == L.ZETA_UNIT
                and int(par[L.P_DAMP_MODE]) != L.DAMP_FIXED_R))


@njit(cache=True, inline="always", error_model="numpy")
def field_forces(i: int, y, eo: int, rho: float, rx: float, ry: float, fa: float,
                 added: float, elem, par, wk, force, moment) -> None:
    """Weight − buoyancy − drag and the lateral fluid damper at G, added to ``force`` (and,
    for a damper per length with ``strip_rotation``, the rotary damper R·L²/12 on the
    lateral angular velocity, to ``moment``); R_x, R_y, F_a and M_a from the fluid stage
    (:func:`drillstring.kernel.fluid_force.fluid_stage`)."""
    m, g = elem[i, L.EP_M], par[L.P_G]
    buoyancy = elem[i, L.EP_VOLUME] * rho * g if par[L.P_BUOYANCY] != 0.0 else 0.0
    if added == 0.0:
        force[0] -= rx * y[eo + L.E_MOMENTUM] / m
        force[1] -= ry * y[eo + L.E_MOMENTUM + 1] / m
    else:
        vg = wk[i, L.W_VG]
        force[0] -= rx * vg[0]
        force[1] -= ry * vg[1]
    force[2] += par[L.P_GRAVITY_ON] * m * g - buoyancy - fa
    if par[L.P_STRIP] != 0.0 and per_length_damper(par):
        rotary = 0.5 * (rx + ry) * par[L.P_L] * par[L.P_L] / 12.0
        w = wk[i, L.W_OM]
        moment[0] -= rotary * w[0]
        moment[1] -= rotary * w[1]


@njit(cache=True, inline="always", error_model="numpy")
def point_load(i: int, f0: float, f1: float, f2: float, at_b: bool, par, wk, force,
               moment) -> None:
    """Add an inertial force at end A or B: to ``force`` and its moment (body) to ``moment``."""
    a = wk[i, L.W_A:L.W_A + 3]
    force[0] += f0
    force[1] += f1
    force[2] += f2
    b0 = a[0, 0] * f0 + a[1, 0] * f1 + a[2, 0] * f2
    b1 = a[0, 1] * f0 + a[1, 1] * f1 + a[2, 1] * f2
    b2 = a[0, 2] * f0 + a[1, 2] * f1 + a[2, 2] * f2
    rz = 0.5 * par[L.P_L] if at_b else -0.5 * par[L.P_L]
    cross_add(0.0, 0.0, rz, b0, b1, b2, 1.0, moment, 0)
