"""Rotation matrix, Euler-angle rates and cross products (reference model §Frames).

A(Θ) = R_x(φ)·R_y(θ)·R_z(ψ) maps body to inertial components (the 1-2-3
Cardan sequence, although the file's block is named "Body3_213");
Θ̇ = B(θ, ψ)·ω with ω in body components.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def rotation(phi: float, theta: float, psi: float, a) -> None:
    """Fill the 3×3 array ``a`` with A(φ, θ, ψ) (body → inertial)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    a[0, 0] = ct * cp
    a[0, 1] = -ct * sp
    a[0, 2] = st
    a[1, 0] = cf * sp + sf * st * cp
    a[1, 1] = cf * cp - sf * st * sp
    a[1, 2] = -sf * ct
    a[2, 0] = sf * sp - cf * st * cp
    a[2, 1] = sf * cp + cf * st * sp
    a[2, 2] = cf * ct


@njit(cache=True, inline="always", error_model="numpy")
def angle_rates(theta: float, psi: float, wx: float, wy: float, wz: float, out, o: int) -> None:
    """Θ̇ = B(θ, ψ)·ω written to ``out[o:o+3]`` (singular only at θ = ±90°)."""
    ct, tt = math.cos(theta), math.tan(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    out[o] = (cp * wx - sp * wy) / ct
    out[o + 1] = sp * wx + cp * wy
    out[o + 2] = -cp * tt * wx + sp * tt * wy + wz


@njit(cache=True, inline="always", error_model="numpy")
def mat_vec(a, x0: float, x1: float, x2: float, out, o: int) -> None:
    """``out[o:o+3] = a @ x``."""
    out[o] = a[0, 0] * x0 + a[0, 1] * x1 + a[0, 2] * x2
    out[o + 1] = a[1, 0] * x0 + a[1, 1] * x1 + a[1, 2] * x2
    out[o + 2] = a[2, 0] * x0 + a[2, 1] * x1 + a[2, 2] * x2


@njit(cache=True, inline="always", error_model="numpy")
def mat_t_vec(a, x0: float, x1: float, x2: float, out, o: int) -> None:
    """``out[o:o+3] = a.T @ x`` (inertial → body for a rotation matrix)."""
    out[o] = a[0, 0] * x0 + a[1, 0] * x1 + a[2, 0] * x2
    out[o + 1] = a[0, 1] * x0 + a[1, 1] * x1 + a[2, 1] * x2
    out[o + 2] = a[0, 2] * x0 + a[1, 2] * x1 + a[2, 2] * x2


@njit(cache=True, inline="always", error_model="numpy")
def cross_add(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float, scale: float,
              out, o: int) -> None:
    """``out[o:o+3] += scale · (a × b)``."""
    out[o] += scale * (a1 * b2 - a2 * b1)
    out[o + 1] += scale * (a2 * b0 - a0 * b2)
    out[o + 2] += scale * (a0 * b1 - a1 * b0)
