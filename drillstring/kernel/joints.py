"""Element-to-element joints (ref. model §Joints): body-frame translational and rotational springs.

Joint j links element j (upper, u) to element j+1 (lower, l). With
R = A_lᵀ·A_u: q̇ = R·v_B,u − v_A,l and β̇ = R·ω_u − ω_l, both in the lower
element's body frame and integrated without the −ω × δ transport term (the
file's shortcut). F = diag(k_s, k_s, k_a)·q (no translational damping),
M = diag(k_b, k_b, k_t)·β + R_CON·β̇. The lower element gets +F at A and
+M; the upper gets −Rᵀ·F at B and −Rᵀ·M.
"""

from __future__ import annotations

import math

from numba import njit

from drillstring import layout as L
from drillstring.kernel.kinematics import cross_add, mat_vec


@njit(cache=True, inline="always", error_model="numpy")
def joint(j: int, y, dy, jo: int, par, joints, wk, sig, so: int) -> None:
    """Rates of joint ``j``'s states and its loads on both elements (``so`` < 0: no signals).

    ``joints`` is ``Model.joints`` (each joint's stiffnesses and dampers).
    """
    u, lo = j, j + 1
    au, al = wk[u, L.W_A:L.W_A + 3], wk[lo, L.W_A:L.W_A + 3]
    r = wk[u, L.W_JR:L.W_JR + 3]
    for a in range(3):
        for b in range(3):
            r[a, b] = al[0, a] * au[0, b] + al[1, a] * au[1, b] + al[2, a] * au[2, b]
    vb, va = wk[u, L.W_VBB], wk[lo, L.W_VAB]
    wu, wl = wk[u, L.W_OM], wk[lo, L.W_OM]
    q, b = jo + L.J_SHIFT, jo + L.J_ROTATION
    mat_vec(r, vb[0], vb[1], vb[2], dy, q)
    mat_vec(r, wu[0], wu[1], wu[2], dy, b)
    for c in range(3):
        dy[q + c] -= va[c]
        dy[b + c] -= wl[c]
    ks, ka, kb, kt = joints[j, L.JP_KS], joints[j, L.JP_KA], joints[j, L.JP_KB], joints[j, L.JP_KT]
    rb, rt = joints[j, L.JP_RB], joints[j, L.JP_RT]
    f0, f1, f2 = ks * y[q], ks * y[q + 1], ka * y[q + 2]
    m0 = kb * y[b] + rb * dy[b]
    m1 = kb * y[b + 1] + rb * dy[b + 1]
    m2 = kt * y[b + 2] + rt * dy[b + 2]
    half = 0.5 * par[L.P_L]
    fl, ml = wk[lo, L.W_F], wk[lo, L.W_M]
    fu, mu = wk[u, L.W_F], wk[u, L.W_M]
    # lower element: +F at A (body l) and +M
    fl[0] += al[0, 0] * f0 + al[0, 1] * f1 + al[0, 2] * f2
    fl[1] += al[1, 0] * f0 + al[1, 1] * f1 + al[1, 2] * f2
    fl[2] += al[2, 0] * f0 + al[2, 1] * f1 + al[2, 2] * f2
    cross_add(0.0, 0.0, -half, f0, f1, f2, 1.0, ml, 0)
    ml[0] += m0
    ml[1] += m1
    ml[2] += m2
    # upper element: −Rᵀ·F at B and −Rᵀ·M (A_u·Rᵀ·F = A_l·F in the inertial frame)
    fu[0] -= al[0, 0] * f0 + al[0, 1] * f1 + al[0, 2] * f2
    fu[1] -= al[1, 0] * f0 + al[1, 1] * f1 + al[1, 2] * f2
    fu[2] -= al[2, 0] * f0 + al[2, 1] * f1 + al[2, 2] * f2
    g0 = r[0, 0] * f0 + r[1, 0] * f1 + r[2, 0] * f2
    g1 = r[0, 1] * f0 + r[1, 1] * f1 + r[2, 1] * f2
    g2 = r[0, 2] * f0 + r[1, 2] * f1 + r[2, 2] * f2
    cross_add(0.0, 0.0, half, g0, g1, g2, -1.0, mu, 0)
    mu[0] -= r[0, 0] * m0 + r[1, 0] * m1 + r[2, 0] * m2
    mu[1] -= r[0, 1] * m0 + r[1, 1] * m1 + r[2, 1] * m2
    mu[2] -= r[0, 2] * m0 + r[1, 2] * m1 + r[2, 2] * m2
    if so >= 0:
        sig[so + L.SJ_X] = kb * y[b]
        sig[so + L.SJ_Y] = kb * y[b + 1]
        sig[so + L.SJ_MAGNITUDE] = math.hypot(sig[so + L.SJ_X], sig[so + L.SJ_Y])
