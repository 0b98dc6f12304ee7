"""Flat-array layout shared by the Python side and the compiled kernel.

Parameter vector ``par`` (float64): the indices ``P_*`` below. State vector
(402 scalars for 22 elements, spec §11 without the algebraic contact
displacements): per element ``Θ (3), p (3), X_G (3)`` and ``h (3)`` (for
element 1, whose rotation is imposed, the PID states ``x_pd (3), x_pi (3)``
instead), the unbalance
``δ (3), p_m (3)`` after its element, joint ``q (3), β (3)`` after each
element but the last, and the bottom spring ``s_bot (3)`` at the end. This
element-major order keeps the Jacobian banded. Integer layout vector ``lay``:
``[n, pid, unb, bot, unb_element, eo[0..n), ho[0..n), jo[0..n-1)]``.
"""

from __future__ import annotations

import numpy as np

# --- parameter indices -------------------------------------------------------
(P_N, P_M, P_L, P_G, P_IXX, P_IZZ, P_KS, P_KA, P_KB, P_KT, P_RB, P_RT, P_RWB, P_KW, P_CW,
 P_CONTACT_LAW, P_KTOP, P_RTOP, P_KBOT, P_RBOT, P_BOTTOM_FRAME, P_KP, P_TD, P_BETA, P_TI,
 P_WSET, P_RAMP, P_PULSE_ELEM, P_PULSE_T0, P_PULSE_T1, P_PULSE_FX, P_PULSE_FY, P_PULSE_FZ,
 P_UNB_ELEM, P_MU, P_KU, P_RU, P_RCX, P_RCY, P_RCZ, P_FLUID_CLEARANCE, P_DMIN_MODE, P_VOLUME,
 P_BUOYANCY, P_DAMP_MODE, P_DAMP_VALUE, P_CC, P_DRAG_MODE, P_DRAG_GUARD,
 P_GRAVITY_ON, P_RWB_ALWAYS, P_DAMP_FLOOR) = range(52)
#: ``P_DAMP_FLOOR``: lower bound (N·s/m) on the lateral damper R of every element,
#: −inf for none (the file: a fitted model may return R < 0 and pump energy in).
N_PAR = 52

#: Contact laws: the file's component-wise sign vector with its axial part, or radial.
CONTACT_COMPONENTWISE, CONTACT_RADIAL = 0, 1
#: d_min definitions: the file's signed x (y) displacement, or the radial gap.
DMIN_SIGNED, DMIN_RADIAL = 0, 1
#: Lateral damping: fixed R (N·s/m), fixed ζ (percent of C_c), or a model.
DAMP_FIXED_R, DAMP_FIXED_ZETA, DAMP_MODEL = 0, 1, 2
#: Axial drag: none or a model.
DRAG_NONE, DRAG_MODEL = 0, 1

# --- model parameter block (``mpar``) for a polynomial response model ---------
#: transform code, k, λ, output kind, then five input scale factors (SI → model unit).
M_TRANSFORM, M_K, M_LAM, M_OUT, M_SCALE = 0, 1, 2, 3, 4
N_MPAR = 9
#: Transform codes, in the order of :data:`rsm.transform.KINDS`.
TRANSFORM_CODES = {"none": 0, "sqrt": 1, "ln": 2, "log10": 3, "inverse-sqrt": 4, "inverse": 5,
                   "power": 6}
#: Model output kinds: ζ in percent, ζ as a fraction, a coefficient in N·s/m, a force in N.
OUT_PERCENT, OUT_FRACTION, OUT_COEFFICIENT, OUT_FORCE = 0, 1, 2, 3
#: Simulator quantities a model can take as inputs, in kernel order (SI units).
MODEL_INPUTS = ("dmin", "tau", "kappa", "rho", "v")

# --- per-element scratch slots (``wk`` has shape (n, N_SLOTS, 3)) -------------
#: A (3 rows), ω (body), v_G (inertial), v_G/v_A/v_B (body), force (inertial) and
#: moment (body) accumulators, s_A and s_B (inertial), v_A and v_B (inertial), and the
#: joint rotation A_lᵀ·A_u (3 rows, stored at the upper element's index), and per end
#: point (A, B) the signed penetration force k_w·(δ − c_w) (negative out of contact) and
#: the contact force magnitude, for the step-wise contact metrics of the integrator.
(W_A, W_OM, W_VG, W_VGB, W_VAB, W_VBB, W_F, W_M, W_SA, W_SB, W_VA, W_VB,
 W_JR, W_PEN, W_CMAG) = (0, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 17, 18)
N_SLOTS = 19

#: Positions of the ``wk`` and ``aux`` scratch arrays in the model tuple (build_model).
MODEL_WK, MODEL_AUX = 12, 13
#: Row of the right-hand side's ``aux`` scratch whose first slot holds the contact
#: signature Σ (2·i + end + 1)² over the end points in contact at the last evaluation
#: (0 = none): the integrator refreshes its Jacobian when it changes.
AUX_CONTACTS = 7

# --- output signals ----------------------------------------------------------
(S_HOOK, S_SUPPORT_Z, S_WOB, S_TOP_SPEED, S_TOP_TORQUE, S_TOP_TORQUE_X, S_TOP_TORQUE_Y,
 S_TAU, S_KAPPA, S_RHO, S_V, S_PULSE_X, S_PULSE_Y, S_TOP_ANGLE) = range(14)
N_FIXED_SIGNALS = 14
FIXED_SIGNALS = ("hook_load", "support_force_z", "wob", "top_speed", "top_torque",
                 "top_torque_x", "top_torque_y", "tau", "kappa", "rho", "v", "pulse_x",
                 "pulse_y", "top_angle")
PER_JOINT = 3
PER_ELEMENT = 19


def signal_names(n: int) -> list[str]:
    """Column names of the derived signals, in kernel order (1-based element/joint numbers)."""
    names = list(FIXED_SIGNALS)
    for j in range(1, n):
        names += [f"bending_moment_j{j}_x", f"bending_moment_j{j}_y", f"bending_moment_j{j}"]
    for e in range(1, n + 1):
        for end in ("a", "b"):
            names += [f"contact_force_e{e}_{end}"] + [
                f"contact_force_e{e}_{end}_{c}" for c in "xyz"]
        names += [f"dmin_e{e}", f"dmin_e{e}_y", f"damping_e{e}", f"damping_e{e}_y",
                  f"drag_e{e}"]
        names += [f"position_e{e}_{c}" for c in "xyz"]
        names += [f"angle_e{e}_{c}" for c in "xyz"]
    return names


def build_layout(n: int, unbalance_element: int) -> tuple[np.ndarray, list[str]]:
    """The integer layout vector and a name for every state (1-based numbers).

    ``unbalance_element`` is 0-based, or -1 for no unbalance mass.

    Examples
    --------
    >>> lay, names = build_layout(22, 10)
    >>> len(names)
    402
    >>> names[9:11]
    ['pid_pd_x', 'pid_pd_y']
    """
    names: list[str] = []
    eo = np.zeros(n, np.int64)
    ho = np.full(n, -1, np.int64)
    jo = np.zeros(max(n - 1, 0), np.int64)

    def add(prefix: str, comps: str = "xyz") -> int:
        start = len(names)
        names.extend(f"{prefix}_{c}" for c in comps)
        return start

    unb = pid = -1
    for i in range(n):
        e = i + 1
        eo[i] = add(f"angle_e{e}")
        add(f"momentum_e{e}")
        add(f"displacement_e{e}")
        if i > 0:
            ho[i] = add(f"angular_momentum_e{e}")
        else:
            # the PID states set element 1's spin: keep them inside its block (narrow band)
            pid = add("pid_pd")
            add("pid_pi")
        if i == unbalance_element:
            unb = add("unbalance_deflection")
            add("unbalance_momentum")
        if i < n - 1:
            jo[i] = add(f"joint_shift_j{e}")
            add(f"joint_rotation_j{e}")
    bot = add("bottom_spring")
    lay = np.concatenate([np.array([n, pid, unb, bot, unbalance_element], np.int64), eo, ho, jo])
    return lay, names
