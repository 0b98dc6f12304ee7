"""The assembled right-hand side ẏ = f(t, y) of the 22-element string (spec §3–§7).

``model`` is the tuple built by :func:`drillstring.kernel.build.build_model`:
``(par, lay, fl_t, fl_v, fl_n, fl_abs, dm_e, dm_c, dm_p, dr_e, dr_c, dr_p, wk, aux)``
(parameters, layout, fluid-input knots, damping and drag models, scratch).
``sig`` is either empty (derivatives only) or receives every derived signal
of :func:`drillstring.kernel.layout.signal_names`.
"""

from __future__ import annotations

import math

from numba import njit

from drillstring.kernel.contact import contact_effort
from drillstring.kernel.element import field_forces, kinematics, point_load
from drillstring.kernel.fluid import fluid_input, reduce_in_d
from drillstring.kernel.joints import joint
from drillstring.kernel.kinematics import cross_add
from drillstring.kernel.layout import (
    AUX_CONTACTS,
    N_FIXED_SIGNALS,
    P_BOTTOM_FRAME,
    P_CONTACT_LAW,
    P_CW,
    P_IXX,
    P_IZZ,
    P_KBOT,
    P_KTOP,
    P_KU,
    P_KW,
    P_L,
    P_MU,
    P_PULSE_ELEM,
    P_PULSE_FX,
    P_PULSE_FY,
    P_PULSE_FZ,
    P_PULSE_T0,
    P_PULSE_T1,
    P_RBOT,
    P_RCX,
    P_RCY,
    P_RCZ,
    P_RTOP,
    P_RU,
    P_RWB,
    P_RWB_ALWAYS,
    PER_ELEMENT,
    PER_JOINT,
    S_HOOK,
    S_KAPPA,
    S_PULSE_X,
    S_PULSE_Y,
    S_RHO,
    S_SUPPORT_Z,
    S_TAU,
    S_TOP_ANGLE,
    S_TOP_SPEED,
    S_TOP_TORQUE,
    S_TOP_TORQUE_X,
    S_TOP_TORQUE_Y,
    S_V,
    S_WOB,
    W_A,
    W_CMAG,
    W_F,
    W_M,
    W_OM,
    W_PEN,
    W_SA,
    W_SB,
    W_VA,
    W_VB,
    W_VBB,
    W_VGB,
)
from drillstring.kernel.topdrive import top_drive


@njit(cache=True, error_model="numpy")
def rhs(t: float, y, dy, model, sig) -> None:
    """Write ẏ into ``dy`` (and the signals into ``sig`` when it is not empty)."""
    (par, lay, fl_t, fl_v, fl_n, fl_abs, dm_e, dm_c, dm_p, dr_e, dr_c, dr_p, wk, aux) = model
    n, pid, unb, bot, ue = lay[0], lay[1], lay[2], lay[3], lay[4]
    want = sig.shape[0] > 0
    tau = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 0)
    kappa = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 1)
    rho = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 2)
    v = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 3)
    # the fluid models reduced once to polynomials in d_min (same inputs for every element)
    dm_red, dr_red = aux[5], aux[6]
    reduce_in_d(dm_e, dm_c, dm_p, tau, kappa, rho, v, dm_red)
    reduce_in_d(dr_e, dr_c, dr_p, tau, kappa, rho, v, dr_red)
    omega_top, omega_top_dot = aux[0], aux[1]
    top_drive(t, y, dy, pid, par, omega_top, omega_top_dot)
    kw, cw, law, rwb = par[P_KW], par[P_CW], int(par[P_CONTACT_LAW]), par[P_RWB]
    rwb_always = par[P_RWB_ALWAYS] != 0.0
    pulse_on = par[P_PULSE_T0] <= t < par[P_PULSE_T1]
    diag = aux[2]
    signature = 0.0
    ebase = N_FIXED_SIGNALS + PER_JOINT * (n - 1)
    for i in range(n):
        eo, ho = lay[5 + i], lay[5 + n + i]
        kinematics(i, y, dy, eo, ho, par, omega_top, wk)
        force, moment = wk[i, W_F], wk[i, W_M]
        for c in range(3):
            force[c] = 0.0
            moment[c] = 0.0
        field_forces(y, eo, rho, par, dm_red, dm_p, dr_red, dr_p, force, diag)
        if pulse_on and i == int(par[P_PULSE_ELEM]):
            force[0] += par[P_PULSE_FX]
            force[1] += par[P_PULSE_FY]
            force[2] += par[P_PULSE_FZ]
        so = ebase + PER_ELEMENT * i
        for end in range(2):
            s = wk[i, W_SB] if end == 1 else wk[i, W_SA]
            vp = wk[i, W_VB] if end == 1 else wk[i, W_VA]
            fc = aux[3 + end]
            wk[i, W_PEN, end] = contact_effort(s[0], s[1], s[2], kw, cw, law, fc, 0)
            touching = fc[0] != 0.0 or fc[1] != 0.0
            wk[i, W_CMAG, end] = 0.0
            if touching:
                signature += (2 * i + end + 1) ** 2
                wk[i, W_CMAG, end] = math.sqrt(fc[0] * fc[0] + fc[1] * fc[1] + fc[2] * fc[2])
            # R_WB acts always in the file (spec §12-9); optionally only during contact
            r = rwb if rwb_always or touching else 0.0
            point_load(i, -fc[0] - r * vp[0], -fc[1] - r * vp[1], -fc[2] - r * vp[2],
                       end == 1, par, wk, force, moment)
            if want:
                o = so + 4 * end
                sig[o] = wk[i, W_CMAG, end]
                sig[o + 1], sig[o + 2], sig[o + 3] = fc[0], fc[1], fc[2]
        if want:
            for k in range(5):
                sig[so + 8 + k] = diag[k]
            for c in range(3):
                sig[so + 13 + c] = y[eo + 6 + c]
                sig[so + 16 + c] = y[eo + c]
            sig[so + 15] += (i + 0.5) * par[P_L]
    aux[AUX_CONTACTS, 0] = signature
    for j in range(n - 1):
        joint(j, y, dy, lay[5 + 2 * n + j], par, wk, sig,
              N_FIXED_SIGNALS + PER_JOINT * j if want else -1)
    _supports(y, dy, n, bot, par, wk, sig, want)
    if ue >= 0:
        _unbalance(y, dy, ue, unb, par, wk)
    for i in range(n):
        eo, ho = lay[5 + i], lay[5 + n + i]
        force, moment = wk[i, W_F], wk[i, W_M]
        for c in range(3):
            dy[eo + 3 + c] = force[c]
        if ho >= 0:
            w = wk[i, W_OM]
            h0, h1, h2 = y[ho], y[ho + 1], y[ho + 2]
            dy[ho] = moment[0] - (w[1] * h2 - w[2] * h1)
            dy[ho + 1] = moment[1] - (w[2] * h0 - w[0] * h2)
            dy[ho + 2] = moment[2] - (w[0] * h1 - w[1] * h0)
    if want:
        _top_signals(y, t, tau, kappa, rho, v, pulse_on, par, lay, wk, aux, sig)


@njit(cache=True, error_model="numpy")
def _supports(y, dy, n: int, bot: int, par, wk, sig, want: bool) -> None:
    """Top support (inertial, at element 1's A) and bottom support (element n's B)."""
    ktop, rtop = par[P_KTOP], par[P_RTOP]
    s, va = wk[0, W_SA], wk[0, W_VA]
    point_load(0, -(ktop * s[0] + rtop * va[0]), -(ktop * s[1] + rtop * va[1]),
               -(ktop * s[2] + rtop * va[2]), False, par, wk, wk[0, W_F], wk[0, W_M])
    kbot, rbot = par[P_KBOT], par[P_RBOT]
    e = n - 1
    if par[P_BOTTOM_FRAME] == 0.0:
        # the file's body-frame bottom spring (spec §6.2, §12-7)
        vb = wk[e, W_VBB]
        a = wk[e, W_A:W_A + 3]
        b0 = -(kbot * y[bot] + rbot * vb[0])
        b1 = -(kbot * y[bot + 1] + rbot * vb[1])
        b2 = -(kbot * y[bot + 2] + rbot * vb[2])
        f = wk[e, W_F]
        f[0] += a[0, 0] * b0 + a[0, 1] * b1 + a[0, 2] * b2
        f[1] += a[1, 0] * b0 + a[1, 1] * b1 + a[1, 2] * b2
        f[2] += a[2, 0] * b0 + a[2, 1] * b1 + a[2, 2] * b2
        cross_add(0.0, 0.0, 0.5 * par[P_L], b0, b1, b2, 1.0, wk[e, W_M], 0)
    else:
        vb = wk[e, W_VB]
        point_load(e, -(kbot * y[bot] + rbot * vb[0]), -(kbot * y[bot + 1] + rbot * vb[1]),
                   -(kbot * y[bot + 2] + rbot * vb[2]), True, par, wk, wk[e, W_F], wk[e, W_M])
    for c in range(3):
        dy[bot + c] = vb[c]
    if want:
        sig[S_HOOK] = ktop * s[2]
        sig[S_SUPPORT_Z] = ktop * s[2] + rtop * va[2]
        sig[S_WOB] = kbot * y[bot + 2]


@njit(cache=True, error_model="numpy")
def _unbalance(y, dy, e: int, unb: int, par, wk) -> None:
    """Point mass on a stiff spring-damper at r_C of element ``e`` (spec §7.2), body frame."""
    mu, ku, ru = par[P_MU], par[P_KU], par[P_RU]
    rc0, rc1, rc2 = par[P_RCX], par[P_RCY], par[P_RCZ]
    w, vgb = wk[e, W_OM], wk[e, W_VGB]
    vc0 = vgb[0] + w[1] * rc2 - w[2] * rc1
    vc1 = vgb[1] + w[2] * rc0 - w[0] * rc2
    vc2 = vgb[2] + w[0] * rc1 - w[1] * rc0
    p0, p1, p2 = y[unb + 3], y[unb + 4], y[unb + 5]
    d0 = vc0 - p0 / mu
    d1 = vc1 - p1 / mu
    d2 = vc2 - p2 / mu
    e0 = ku * y[unb] + ru * d0
    e1 = ku * y[unb + 1] + ru * d1
    e2 = ku * y[unb + 2] + ru * d2
    dy[unb], dy[unb + 1], dy[unb + 2] = d0, d1, d2
    dy[unb + 3] = e0 - (w[1] * p2 - w[2] * p1)
    dy[unb + 4] = e1 - (w[2] * p0 - w[0] * p2)
    dy[unb + 5] = e2 - (w[0] * p1 - w[1] * p0)
    a = wk[e, W_A:W_A + 3]
    f = wk[e, W_F]
    f[0] -= a[0, 0] * e0 + a[0, 1] * e1 + a[0, 2] * e2
    f[1] -= a[1, 0] * e0 + a[1, 1] * e1 + a[1, 2] * e2
    f[2] -= a[2, 0] * e0 + a[2, 1] * e1 + a[2, 2] * e2
    cross_add(rc0, rc1, rc2, e0, e1, e2, -1.0, wk[e, W_M], 0)


@njit(cache=True, error_model="numpy")
def _top_signals(y, t, tau, kappa, rho, v, pulse_on, par, lay, wk, aux, sig) -> None:
    """Fluid inputs, pulse, top speed/angle and the top-drive torque (MSe1 flow)."""
    sig[S_TAU], sig[S_KAPPA], sig[S_RHO], sig[S_V] = tau, kappa, rho, v
    sig[S_PULSE_X] = par[P_PULSE_FX] if pulse_on else 0.0
    sig[S_PULSE_Y] = par[P_PULSE_FY] if pulse_on else 0.0
    w, wd = aux[0], aux[1]
    sig[S_TOP_SPEED] = w[2]
    sig[S_TOP_ANGLE] = y[lay[5] + 2]
    # torque the drive must supply: I·ω̇ + ω × I·ω − (every other moment on element 1)
    ixx, izz = par[P_IXX], par[P_IZZ]
    m = wk[0, W_M]
    h0, h1, h2 = ixx * w[0], ixx * w[1], izz * w[2]
    sig[S_TOP_TORQUE_X] = ixx * wd[0] + (w[1] * h2 - w[2] * h1) - m[0]
    sig[S_TOP_TORQUE_Y] = ixx * wd[1] + (w[2] * h0 - w[0] * h2) - m[1]
    sig[S_TOP_TORQUE] = izz * wd[2] + (w[0] * h1 - w[1] * h0) - m[2]
