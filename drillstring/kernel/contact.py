"""Wellbore contact at an end point (reference model §Contact), penalty spring without friction.

The displacement ``s`` is the point's inertial displacement from its initial
on-axis position. In contact (radial displacement δ ≥ clearance c_w) the
stored effort is k_w·(δ − c_w) times either the file's component-wise sign
vector ``[sgn s_x, sgn s_y, sgn s_z]`` (45° diagonals and a hidden axial
part, reference model §Quirks 1) or the radial unit vector ``[s_x/δ, s_y/δ, 0]``. The pipe
receives the negative of the effort.
"""

from __future__ import annotations

import math

from numba import njit

from drillstring import layout as L


@njit(cache=True, inline="always", error_model="numpy")
def _sign(x: float) -> float:
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True, inline="always", error_model="numpy")
def contact_effort(sx: float, sy: float, sz: float, kw: float, cw: float, law: int,
                   out, o: int) -> float:
    """Write the contact effort (N, inertial) for displacement ``s`` to ``out[o:o+3]``.

    Returns the signed penetration force k_w·(δ − c_w), negative out of contact, which
    :func:`contact_interval` interpolates to locate contact onsets and ends within a step.
    """
    delta = math.sqrt(sx * sx + sy * sy)
    pen = kw * (delta - cw)
    if delta < cw or delta == 0.0:
        out[o] = 0.0
        out[o + 1] = 0.0
        out[o + 2] = 0.0
        return pen
    f = pen
    if law == L.CONTACT_RADIAL:
        out[o] = f * sx / delta
        out[o + 1] = f * sy / delta
        out[o + 2] = 0.0
    else:
        out[o] = f * _sign(sx)
        out[o + 1] = f * _sign(sy)
        out[o + 2] = f * _sign(sz)
    return pen


@njit(cache=True, inline="always", error_model="numpy")
def contact_interval(wk, pen0, mag0, h: float, acc) -> None:
    """Add one step of length ``h`` (s) to the contact totals ``acc`` over all end points.

    ``acc``: impulse ∫|F| dt (N·s), time in contact (s, summed over end points), onsets
    and peak |F| (N). ``pen0``/``mag0`` hold each end point's signed penetration force
    and contact force magnitude at the step start (index 2·element + end) and are moved
    to the step end, read from the right-hand side's scratch slots (``W_PEN``,
    ``W_CMAG``) of the evaluation at the step end. The penetration is taken as linear
    over the step, so a contact that opens or closes within it counts for the part of
    the step it lasts (exact for a linear approach).
    """
    for i in range(wk.shape[0]):
        for end in range(2):
            e = 2 * i + end
            a, b = pen0[e], wk[i, L.W_PEN, end]
            ma, mb = mag0[e], wk[i, L.W_CMAG, end]
            if a > 0.0 and b > 0.0:
                acc[L.ACC_IMPULSE] += 0.5 * h * (ma + mb)
                acc[L.ACC_TIME] += h
            elif a > 0.0:
                part = a / (a - b)
                acc[L.ACC_IMPULSE] += 0.5 * part * h * ma
                acc[L.ACC_TIME] += part * h
            elif b > 0.0:
                part = b / (b - a)
                acc[L.ACC_IMPULSE] += 0.5 * part * h * mb
                acc[L.ACC_TIME] += part * h
                acc[L.ACC_ONSETS] += 1.0
            if mb > acc[L.ACC_PEAK]:
                acc[L.ACC_PEAK] = mb
            pen0[e] = b
            mag0[e] = mb


@njit(cache=True, error_model="numpy")
def contact_start(wk, pen0, mag0) -> None:
    """Load :func:`contact_interval`'s start values from the scratch slots of the last
    right-hand-side evaluation (index 2·element + end)."""
    for i in range(wk.shape[0]):
        for end in range(2):
            pen0[2 * i + end] = wk[i, L.W_PEN, end]
            mag0[2 * i + end] = wk[i, L.W_CMAG, end]
