"""The assembled right-hand side ẏ = f(t, y) of the string (ref. model §Element-§Excitations).

``model`` is the immutable :class:`~drillstring.layout.Model` built by
:func:`drillstring.build.build_model`; everything the right-hand side writes
besides ``dy`` goes to ``data`` (:class:`~drillstring.layout.Data`): the
per-element slots ``wk``, the rows ``scratch`` (its contact signature included)
and, when ``data.sig`` is not empty, every derived signal of
:func:`drillstring.layout.signal_names`.
"""

from __future__ import annotations

import math

from numba import njit

from drillstring import layout as L
from drillstring.kernel.contact import contact_effort
from drillstring.kernel.element import field_forces, kinematics, point_load
from drillstring.kernel.fluid import fluid_input
from drillstring.kernel.fluid_force import fluid_stage
from drillstring.kernel.joints import joint
from drillstring.kernel.kinematics import cross_add
from drillstring.kernel.topdrive import top_drive


@njit(cache=True, error_model="numpy")
def rhs(t: float, y, dy, model, data) -> None:
    """Write ẏ into ``dy`` (and the signals into ``data.sig`` when it is not empty).

    The fluid stage (:func:`drillstring.kernel.fluid_force.fluid_stage`) first fills every
    element's gaps, dampers, drag and added mass into ``data.fluid``; with signals, it also
    counts the inputs of every fluid model outside its factor box into ``data.ranges``.
    """
    par, lay, wk, aux, sig = model.par, model.lay, data.wk, data.scratch, data.sig
    elem, fl = model.elem, data.fluid
    n, pid, unb = lay[L.LAY_N], lay[L.LAY_PID], lay[L.LAY_UNB]
    bot, ue = lay[L.LAY_BOT], lay[L.LAY_UE]
    want = sig.shape[0] > 0
    fl_t, fl_v, fl_n, fl_abs = model.fluid_t, model.fluid_v, model.fluid_n, model.fluid_abs
    tau = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 0)
    kappa = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 1)
    rho = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 2)
    v = fluid_input(t, fl_t, fl_v, fl_n, fl_abs, 3)
    fluid_stage(t, y, tau, kappa, rho, v, model, data, want)
    omega_top, omega_top_dot = aux[L.X_TOP_OMEGA], aux[L.X_TOP_OMEGA_DOT]
    top_drive(t, y, dy, pid, par, omega_top, omega_top_dot)
    kw, law, rwb = par[L.P_KW], int(par[L.P_CONTACT_LAW]), par[L.P_RWB]
    rwb_always = par[L.P_RWB_ALWAYS] != 0.0
    pulse_on = par[L.P_PULSE_T0] <= t < par[L.P_PULSE_T1]
    signature = 0.0
    ebase = L.N_FIXED_SIGNALS + L.PER_JOINT * (n - 1)
    for i in range(n):
        eo, ho = lay[L.LAY_EO + i], lay[L.LAY_EO + n + i]
        force, moment = wk[i, L.W_F], wk[i, L.W_M]
        for c in range(3):
            force[c] = 0.0
            moment[c] = 0.0
        added = fl[i, L.D_ADDED_MASS]
        kinematics(i, y, dy, eo, ho, elem, par, added, omega_top, wk)
        field_forces(i, y, eo, rho, fl[i, L.D_DAMPING_X], fl[i, L.D_DAMPING_Y],
                     fl[i, L.D_DRAG], added, elem, par, wk, force, moment)
        if pulse_on and i == int(par[L.P_PULSE_ELEM]):
            force[0] += par[L.P_PULSE_FX]
            force[1] += par[L.P_PULSE_FY]
            force[2] += par[L.P_PULSE_FZ]
        so = ebase + L.PER_ELEMENT * i
        cw = elem[i, L.EP_CW]
        for end in range(2):
            s = wk[i, L.W_SB] if end == 1 else wk[i, L.W_SA]
            vp = wk[i, L.W_VB] if end == 1 else wk[i, L.W_VA]
            fc = aux[L.X_CONTACT + end]
            wk[i, L.W_PEN, end] = contact_effort(s[0], s[1], s[2], kw, cw, law, fc, 0)
            touching = fc[0] != 0.0 or fc[1] != 0.0
            wk[i, L.W_CMAG, end] = 0.0
            if touching:
                signature += (2 * i + end + 1) ** 2
                wk[i, L.W_CMAG, end] = math.sqrt(fc[0] * fc[0] + fc[1] * fc[1] + fc[2] * fc[2])
            # R_WB acts always in the file (ref. model §Quirks 9); optionally only during contact
            r = rwb if rwb_always or touching else 0.0
            point_load(i, -fc[0] - r * vp[0], -fc[1] - r * vp[1], -fc[2] - r * vp[2],
                       end == 1, par, wk, force, moment)
            if want:
                o = so + L.SE_CONTACT + L.PER_END * end
                sig[o + L.SC_MAGNITUDE] = wk[i, L.W_CMAG, end]
                for c in range(3):
                    sig[o + L.SC_COMPONENTS + c] = fc[c]
        if want:
            for k in range(L.N_FLUID_SIGNALS):
                sig[so + L.SE_FLUID + k] = fl[i, k]
            for c in range(3):
                sig[so + L.SE_POSITION + c] = y[eo + L.E_DISPLACEMENT + c]
                sig[so + L.SE_ANGLE + c] = y[eo + L.E_ANGLE + c]
            sig[so + L.SE_POSITION + 2] += (i + 0.5) * par[L.P_L]
    aux[L.X_CONTACTS, 0] = signature
    joints = model.joints
    for j in range(n - 1):
        joint(j, y, dy, lay[L.LAY_EO + 2 * n + j], par, joints, wk, sig,
              L.N_FIXED_SIGNALS + L.PER_JOINT * j if want else -1)
    _supports(y, dy, n, bot, par, wk, sig, want)
    if ue >= 0:
        _unbalance(y, dy, ue, unb, par, wk)
    for i in range(n):
        eo, ho = lay[L.LAY_EO + i], lay[L.LAY_EO + n + i]
        force, moment = wk[i, L.W_F], wk[i, L.W_M]
        for c in range(3):
            dy[eo + L.E_MOMENTUM + c] = force[c]
        if ho >= 0:
            w = wk[i, L.W_OM]
            h0, h1, h2 = y[ho], y[ho + 1], y[ho + 2]
            dy[ho] = moment[0] - (w[1] * h2 - w[2] * h1)
            dy[ho + 1] = moment[1] - (w[2] * h0 - w[0] * h2)
            dy[ho + 2] = moment[2] - (w[0] * h1 - w[1] * h0)
    if want:
        _top_signals(y, t, tau, kappa, rho, v, pulse_on, par, lay, wk, aux, sig)


@njit(cache=True, error_model="numpy")
def _supports(y, dy, n: int, bot: int, par, wk, sig, want: bool) -> None:
    """Top support (inertial, at element 1's A) and bottom support (element n's B)."""
    ktop, rtop = par[L.P_KTOP], par[L.P_RTOP]
    s, va = wk[0, L.W_SA], wk[0, L.W_VA]
    point_load(0, -(ktop * s[0] + rtop * va[0]), -(ktop * s[1] + rtop * va[1]),
               -(ktop * s[2] + rtop * va[2]), False, par, wk, wk[0, L.W_F], wk[0, L.W_M])
    kbot, rbot = par[L.P_KBOT], par[L.P_RBOT]
    e = n - 1
    if par[L.P_BOTTOM_FRAME] == 0.0:
        # the file's body-frame bottom spring (reference model §Supports, §Quirks 7)
        vb = wk[e, L.W_VBB]
        a = wk[e, L.W_A:L.W_A + 3]
        b0 = -(kbot * y[bot] + rbot * vb[0])
        b1 = -(kbot * y[bot + 1] + rbot * vb[1])
        b2 = -(kbot * y[bot + 2] + rbot * vb[2])
        f = wk[e, L.W_F]
        f[0] += a[0, 0] * b0 + a[0, 1] * b1 + a[0, 2] * b2
        f[1] += a[1, 0] * b0 + a[1, 1] * b1 + a[1, 2] * b2
        f[2] += a[2, 0] * b0 + a[2, 1] * b1 + a[2, 2] * b2
        cross_add(0.0, 0.0, 0.5 * par[L.P_L], b0, b1, b2, 1.0, wk[e, L.W_M], 0)
    else:
        vb = wk[e, L.W_VB]
        point_load(e, -(kbot * y[bot] + rbot * vb[0]), -(kbot * y[bot + 1] + rbot * vb[1]),
                   -(kbot * y[bot + 2] + rbot * vb[2]), True, par, wk, wk[e, L.W_F], wk[e, L.W_M])
    for c in range(3):
        dy[bot + c] = vb[c]
    if want:
        sig[L.S_HOOK] = ktop * s[2]
        sig[L.S_SUPPORT_Z] = ktop * s[2] + rtop * va[2]
        sig[L.S_WOB] = kbot * y[bot + 2]


@njit(cache=True, error_model="numpy")
def _unbalance(y, dy, e: int, unb: int, par, wk) -> None:
    """Point mass on a stiff spring-damper at r_C of element ``e``, body frame.

    Reference model §Excitations.
    """
    mu, ku, ru = par[L.P_MU], par[L.P_KU], par[L.P_RU]
    rc0, rc1, rc2 = par[L.P_RCX], par[L.P_RCY], par[L.P_RCZ]
    w, vgb = wk[e, L.W_OM], wk[e, L.W_VGB]
    vc0 = vgb[0] + w[1] * rc2 - w[2] * rc1
    vc1 = vgb[1] + w[2] * rc0 - w[0] * rc2
    vc2 = vgb[2] + w[0] * rc1 - w[1] * rc0
    u, pm = unb + L.U_DEFLECTION, unb + L.U_MOMENTUM
    p0, p1, p2 = y[pm], y[pm + 1], y[pm + 2]
    d0 = vc0 - p0 / mu
    d1 = vc1 - p1 / mu
    d2 = vc2 - p2 / mu
    e0 = ku * y[u] + ru * d0
    e1 = ku * y[u + 1] + ru * d1
    e2 = ku * y[u + 2] + ru * d2
    dy[u], dy[u + 1], dy[u + 2] = d0, d1, d2
    dy[pm] = e0 - (w[1] * p2 - w[2] * p1)
    dy[pm + 1] = e1 - (w[2] * p0 - w[0] * p2)
    dy[pm + 2] = e2 - (w[0] * p1 - w[1] * p0)
    a = wk[e, L.W_A:L.W_A + 3]
    f = wk[e, L.W_F]
    f[0] -= a[0, 0] * e0 + a[0, 1] * e1 + a[0, 2] * e2
    f[1] -= a[1, 0] * e0 + a[1, 1] * e1 + a[1, 2] * e2
    f[2] -= a[2, 0] * e0 + a[2, 1] * e1 + a[2, 2] * e2
    cross_add(rc0, rc1, rc2, e0, e1, e2, -1.0, wk[e, L.W_M], 0)


@njit(cache=True, error_model="numpy")
def _top_signals(y, t, tau, kappa, rho, v, pulse_on, par, lay, wk, aux, sig) -> None:
    """Fluid inputs, pulse, top speed/angle and the top-drive torque (MSe1 flow)."""
    sig[L.S_TAU], sig[L.S_KAPPA], sig[L.S_RHO], sig[L.S_V] = tau, kappa, rho, v
    sig[L.S_PULSE_X] = par[L.P_PULSE_FX] if pulse_on else 0.0
    sig[L.S_PULSE_Y] = par[L.P_PULSE_FY] if pulse_on else 0.0
    w, wd = aux[L.X_TOP_OMEGA], aux[L.X_TOP_OMEGA_DOT]
    sig[L.S_TOP_SPEED] = w[2]
    sig[L.S_TOP_ANGLE] = y[lay[L.LAY_EO] + L.E_ANGLE + 2]
    # torque the drive must supply: I·ω̇ + ω × I·ω − (every other moment on element 1)
    ixx, izz = wk[0, L.W_INERTIA, 1], wk[0, L.W_INERTIA, 2]
    m = wk[0, L.W_M]
    h0, h1, h2 = ixx * w[0], ixx * w[1], izz * w[2]
    sig[L.S_TOP_TORQUE_X] = ixx * wd[0] + (w[1] * h2 - w[2] * h1) - m[0]
    sig[L.S_TOP_TORQUE_Y] = ixx * wd[1] + (w[2] * h0 - w[0] * h2) - m[1]
    sig[L.S_TOP_TORQUE] = izz * wd[2] + (w[0] * h1 - w[1] * h0) - m[2]
