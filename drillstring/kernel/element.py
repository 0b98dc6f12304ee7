"""One rigid pipe element: kinematics, field forces at its centre of mass (ref. model §Element).

Translational momentum p is inertial, angular momentum h is body-frame; the
end points A (top) and B (bottom) sit at r_A = (0, 0, −L/2) and
r_B = (0, 0, +L/2). The contact displacements are algebraic,
s_P = X_G + (A − I)·r_P (exact: ṡ_P = v_P, reference model §State).
"""

from __future__ import annotations

import math

from numba import njit

from drillstring import layout as L
from drillstring.kernel.fluid import back_transform, beyond_pole, law_at, poly_in_d, reduce_in_d
from drillstring.kernel.kinematics import angle_rates, cross_add, mat_t_vec, mat_vec, rotation


@njit(cache=True, inline="always", error_model="numpy")
def kinematics(i: int, y, dy, eo: int, ho: int, par, omega_top, wk) -> None:
    """Fill element ``i``'s scratch slots and write Θ̇ and Ẋ_G into ``dy``."""
    m, half = par[L.P_M], 0.5 * par[L.P_L]
    a = wk[i, L.W_A:L.W_A + 3]
    rotation(y[eo + L.E_ANGLE], y[eo + L.E_ANGLE + 1], y[eo + L.E_ANGLE + 2], a)
    w = wk[i, L.W_OM]
    if ho < 0:
        w[0], w[1], w[2] = omega_top[0], omega_top[1], omega_top[2]
    else:
        w[0] = y[ho] / par[L.P_IXX]
        w[1] = y[ho + 1] / par[L.P_IXX]
        w[2] = y[ho + 2] / par[L.P_IZZ]
    vg = wk[i, L.W_VG]
    for c in range(3):
        vg[c] = y[eo + L.E_MOMENTUM + c] / m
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
def gaps(x: float, y: float, par) -> tuple[float, float]:
    """(d_min,x, d_min,y) in m: the file's signed gaps or the radial gap twice (ref. model §Gap)."""
    clearance = par[L.P_FLUID_CLEARANCE]
    if int(par[L.P_DMIN_MODE]) == L.DMIN_RADIAL:
        d = clearance - math.sqrt(x * x + y * y)
        return d, d
    return clearance - x, clearance - y


@njit(cache=True, error_model="numpy")
def damping_point(d: float, tau: float, kappa: float, rho: float, v: float, model,
                  data) -> float:
    """Lateral damper R (N·s/m) from a fixed value, a fixed ζ or the model (ref. model §Damping).

    R is raised to the floor ``par[L.P_DAMP_FLOOR]`` (−inf: none) whatever the kind.
    """
    red = data.scratch[L.X_DAMPING_POLY]
    reduce_in_d(model.damping_exps, model.damping_coefs, model.damping_mpar, tau, kappa, rho,
                v, red)
    return damping_at(d, tau, kappa, rho, v, model.par, red, model.damping_mpar,
                      model.laws[L.LAW_DAMPING])


@njit(cache=True, error_model="numpy")
def drag_point(d: float, tau: float, kappa: float, rho: float, v: float, model,
               data) -> float:
    """Upward axial drag F_a (N per element); the optional guard caps |F_a| (ref. model §Drag)."""
    red = data.scratch[L.X_DRAG_POLY]
    reduce_in_d(model.drag_exps, model.drag_coefs, model.drag_mpar, tau, kappa, rho, v, red)
    return drag_at(d, tau, kappa, rho, v, model.par, red, model.drag_mpar,
                   model.laws[L.LAW_DRAG])


@njit(cache=True, inline="always", error_model="numpy")
def damping_at(d: float, tau: float, kappa: float, rho: float, v: float, par, red, mpar,
               law) -> float:
    """:func:`damping_point` from the model reduced to the current fluid inputs (or its law).

    The floor ``par[L.P_DAMP_FLOOR]`` bounds R from below (a fitted model extrapolated
    outside its data can give R < 0, an energy source); −inf leaves R as it is and a
    NaN R stays NaN, so a broken model is still reported, not hidden.
    """
    r = _damping_unfloored(d, tau, kappa, rho, v, par, red, mpar, law)
    floor = par[L.P_DAMP_FLOOR]
    return floor if r < floor else r


@njit(cache=True, inline="always", error_model="numpy")
def _damping_unfloored(d: float, tau: float, kappa: float, rho: float, v: float, par, red,
                       mpar, law) -> float:
    """R (N·s/m) as the fixed value, fixed ζ or model gives it, before the floor."""
    mode = int(par[L.P_DAMP_MODE])
    if mode == L.DAMP_FIXED_R:
        return par[L.P_DAMP_VALUE]
    if mode == L.DAMP_FIXED_ZETA:
        return 0.01 * par[L.P_DAMP_VALUE] * par[L.P_CC]
    if law != 0:
        out = back_transform(law_at(law, d, tau, kappa, rho, v, mpar), mpar)
    else:
        out = back_transform(poly_in_d(red, mpar, d), mpar)
    kind = int(mpar[L.M_OUT])
    if kind == L.OUT_PERCENT:
        return 0.01 * out * par[L.P_CC]
    if kind == L.OUT_FRACTION:
        return out * par[L.P_CC]
    if kind == L.OUT_COEFFICIENT:
        return out
    return math.nan


@njit(cache=True, inline="always", error_model="numpy")
def drag_at(d: float, tau: float, kappa: float, rho: float, v: float, par, red, mpar,
            law) -> float:
    """:func:`drag_point` from the model reduced to the current fluid inputs (or its law)."""
    if int(par[L.P_DRAG_MODE]) != L.DRAG_MODEL:
        return 0.0
    if law != 0:
        w = law_at(law, d, tau, kappa, rho, v, mpar)
    else:
        w = poly_in_d(red, mpar, d)
    guard = par[L.P_DRAG_GUARD]
    if guard > 0.0 and beyond_pole(w, mpar):
        return guard
    f = back_transform(w, mpar)
    if guard > 0.0:
        return min(max(f, -guard), guard)
    return f


@njit(cache=True, inline="always", error_model="numpy")
def field_forces(y, eo: int, tau: float, kappa: float, rho: float, v: float, par, dm_red,
                 dm_p, dm_law, dr_red, dr_p, dr_law, force, diag) -> None:
    """Weight − buoyancy − drag and the lateral fluid damper at G, added to ``force``.

    ``dm_red``/``dr_red`` are the damping and drag models reduced to the current fluid
    inputs (:func:`drillstring.kernel.fluid.reduce_in_d`). ``diag`` receives
    (d_min,x, d_min,y, R_x, R_y, F_a).
    """
    m, g = par[L.P_M], par[L.P_G]
    dx, dyy = gaps(y[eo + L.E_DISPLACEMENT], y[eo + L.E_DISPLACEMENT + 1], par)
    rx = damping_at(dx, tau, kappa, rho, v, par, dm_red, dm_p, dm_law)
    ry = damping_at(dyy, tau, kappa, rho, v, par, dm_red, dm_p, dm_law)
    fa = drag_at(dx, tau, kappa, rho, v, par, dr_red, dr_p, dr_law)
    buoyancy = par[L.P_VOLUME] * rho * g if par[L.P_BUOYANCY] != 0.0 else 0.0
    force[0] -= rx * y[eo + L.E_MOMENTUM] / m
    force[1] -= ry * y[eo + L.E_MOMENTUM + 1] / m
    force[2] += par[L.P_GRAVITY_ON] * m * g - buoyancy - fa
    diag[L.D_DMIN_X], diag[L.D_DMIN_Y], diag[L.D_DRAG] = dx, dyy, fa
    diag[L.D_DAMPING_X], diag[L.D_DAMPING_Y] = rx, ry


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
