"""Fluid inputs over time and polynomial response models, compiled.

Inputs: four knot tables (τ, κ, ρ, v in SI units) interpolated linearly and,
for the reference noise, passed through abs() after the interpolation (reference
model §Fluid inputs: |FOH-interpolated uniform noise|, V-shaped kinks at sign changes). A
constant input is a single knot.

Models: a polynomial over the five simulator quantities (d_min, τ, κ, ρ, v)
given by an exponent matrix (terms × 5) and actual-unit coefficients, each
input first multiplied by its SI → model-unit scale factor, the result
back-transformed with the model's response transform (codes in
:data:`drillstring.layout.TRANSFORM_CODES`).
"""

from __future__ import annotations

import math

from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from drillstring import layout as L
from drillstring.layout import LAW_SIGNATURE, M_K, M_LAM, M_SCALE, M_TRANSFORM


@njit(cache=True, inline="always", error_model="numpy")
def fluid_input(t: float, times, values, count, take_abs, k: int) -> float:
    """Input ``k`` (0 τ, 1 κ, 2 ρ, 3 v) at time ``t``, held constant outside its knots."""
    n = count[k]
    if n == 1 or t <= times[k, 0]:
        x = values[k, 0]
    elif t >= times[k, n - 1]:
        x = values[k, n - 1]
    else:
        lo, hi = 0, n - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if times[k, mid] <= t:
                lo = mid
            else:
                hi = mid
        w = (t - times[k, lo]) / (times[k, hi] - times[k, lo])
        x = values[k, lo] + w * (values[k, hi] - values[k, lo])
    if take_abs[k] != 0:
        return abs(x)
    return x


@intrinsic
def call_law(typingctx, address, d, tau, kappa, rho, v):
    """Call the C callback of :data:`~drillstring.layout.LAW_SIGNATURE` at ``address``.

    A law enters the kernel as a function pointer in the model's data (``Model.laws``),
    so every law shares one compiled kernel. (A numba first-class function object in
    the arguments would too, but typing and unboxing it is paid on every call from
    Python into the kernel, one per integration chunk: ``drillstring/docs/benchmarks.md``.)
    """
    sig = LAW_SIGNATURE.return_type(types.int64, *LAW_SIGNATURE.args)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.DoubleType(), [ir.DoubleType()] * len(LAW_SIGNATURE.args))
        return builder.call(builder.inttoptr(args[0], fnty.as_pointer()), args[1:])

    return sig, codegen


@njit(cache=True, inline="always", error_model="numpy")
def law_at(law: int, d: float, tau: float, kappa: float, rho: float, v: float, mpar) -> float:
    """The compiled law at address ``law`` at the SI inputs, each scaled to its unit first."""
    return call_law(law, d * mpar[M_SCALE], tau * mpar[M_SCALE + 1], kappa * mpar[M_SCALE + 2],
                    rho * mpar[M_SCALE + 3], v * mpar[M_SCALE + 4])


@njit(cache=True, inline="always", error_model="numpy")
def reduce_in_d(exps, coefs, mpar, tau: float, kappa: float, rho: float, v: float,
                red) -> None:
    """The polynomial as one in d_min: ``red[p]`` = Σ of its terms with d_min^p, d_min = 1.

    The fluid inputs are the same for every element, so the right-hand side reduces the
    model once per call and each element evaluates only :func:`poly_in_d` (``red`` needs
    the d_min degree + 1 slots; unused ones are zeroed).
    """
    x1 = tau * mpar[M_SCALE + 1]
    x2 = kappa * mpar[M_SCALE + 2]
    x3 = rho * mpar[M_SCALE + 3]
    x4 = v * mpar[M_SCALE + 4]
    for p in range(red.shape[0]):
        red[p] = 0.0
    for r in range(coefs.shape[0]):
        term = coefs[r]
        for _ in range(exps[r, 1]):
            term *= x1
        for _ in range(exps[r, 2]):
            term *= x2
        for _ in range(exps[r, 3]):
            term *= x3
        for _ in range(exps[r, 4]):
            term *= x4
        red[exps[r, 0]] += term


@njit(cache=True, inline="always", error_model="numpy")
def poly_in_d(red, mpar, d: float) -> float:
    """The reduced polynomial of :func:`reduce_in_d` at the SI d_min (Horner)."""
    x0 = d * mpar[M_SCALE]
    total = 0.0
    for p in range(red.shape[0] - 1, -1, -1):
        total = total * x0 + red[p]
    return total


@njit(cache=True, inline="always", error_model="numpy")
def back_transform(w: float, mpar) -> float:
    """Response from the transformed scale (``1/w² − k`` for the inverse square root)."""
    code = int(mpar[M_TRANSFORM])
    k = mpar[M_K]
    if code == L.T_NONE:
        z = w
    elif code == L.T_SQRT:
        z = w * w
    elif code == L.T_LN:
        z = math.exp(w)
    elif code == L.T_LOG10:
        z = 10.0 ** w
    elif code == L.T_INVERSE_SQRT:
        z = 1.0 / (w * w)
    elif code == L.T_INVERSE:
        z = 1.0 / w
    else:
        lam = mpar[M_LAM]
        z = math.exp(w) if lam == 0.0 else w ** (1.0 / lam)
    return z - k


@njit(cache=True, inline="always", error_model="numpy")
def beyond_pole(w: float, mpar) -> bool:
    """True when the polynomial of a transform with a pole (every negative power, λ < 0:
    :func:`rsm.transform.has_pole`) is at or past it (w ≤ 0)."""
    return mpar[M_LAM] < 0.0 and w <= 0.0
