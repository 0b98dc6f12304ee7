"""Fluid inputs over time and response models of the fluid force, compiled.

Inputs: four knot tables (τ, κ, ρ, v in SI units) interpolated linearly and,
for the reference noise, passed through abs() after the interpolation (reference
model §Fluid inputs: |FOH-interpolated uniform noise|, V-shaped kinks at sign changes). A
constant input is a single knot.

Models: a polynomial over up to :data:`~drillstring.layout.MODEL_SLOTS` of the
kernel's quantities (:data:`drillstring.layout.QUANTITIES`: d_min, τ, κ, ρ, v and the
element's section and dimensionless groups) given by an exponent matrix (terms × slots)
and actual-unit coefficients, each input first multiplied by its SI → model-unit scale
factor, the result back-transformed with the model's response transform (codes in
:data:`drillstring.layout.TRANSFORM_CODES`); or a compiled law of the same inputs
(:func:`call_law`).
"""

from __future__ import annotations

import math

from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from drillstring import layout as L
from drillstring.layout import (
    LAW_SIGNATURE,
    M_HIGH,
    M_INPUTS,
    M_K,
    M_LAM,
    M_LOW,
    M_REDUCED,
    M_SCALE,
    M_TRANSFORM,
    MODEL_SLOTS,
)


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


@njit(cache=True, inline="always", error_model="numpy")
def apparent_viscosity(tau: float, kappa: float, flow_index: float, shear_rate: float) -> float:
    """Apparent dynamic viscosity (Pa·s) of a Herschel–Bulkley fluid τ = τ_y + κ·γ̇ⁿ.

    μ_app = τ/γ̇ = τ_y/γ̇ + κ·γ̇^(n−1) at the shear rate γ̇ (1/s). The kernel takes γ̇ = ω,
    the coefficient's angular frequency: the shear rate of a Stokes layer as thick as the
    oscillation's amplitude. The Stokes number of a coefficient model is β = ω·a²·ρ/μ_app
    (:data:`drillstring.layout.QUANTITIES`); a fit over β must use this same definition.

    >>> round(apparent_viscosity(5.0, 1.0, 0.7, 10.0), 4)   # (5 + 1·10^0.7)/10
    1.0012
    """
    return tau / shear_rate + kappa * shear_rate ** (flow_index - 1.0)


@njit(cache=True, inline="always", error_model="numpy")
def model_input(k: int, d: float, tau: float, kappa: float, rho: float, v: float, mpar,
                q) -> float:
    """Input slot ``k`` of a model in its declared unit (0 for an unused slot).

    A model reduced in d_min takes (d, τ, κ, ρ, v) in that order; any other reads its
    quantities from ``q`` (:data:`drillstring.layout.QUANTITIES`, SI units).
    """
    if mpar[M_REDUCED] != 0.0:
        x = d if k == 0 else (tau if k == 1 else (kappa if k == 2 else (rho if k == 3 else v)))
        return x * mpar[M_SCALE + k]
    index = int(mpar[M_INPUTS + k])
    if index < 0:
        return 0.0
    return q[index] * mpar[M_SCALE + k]


@njit(cache=True, inline="always", error_model="numpy")
def poly_at(exps, coefs, x0: float, x1: float, x2: float, x3: float, x4: float) -> float:
    """The polynomial Σ c_r·Π x_k^e_rk at the inputs (in model units)."""
    total = 0.0
    for r in range(coefs.shape[0]):
        term = coefs[r]
        for _ in range(exps[r, 0]):
            term *= x0
        for _ in range(exps[r, 1]):
            term *= x1
        for _ in range(exps[r, 2]):
            term *= x2
        for _ in range(exps[r, 3]):
            term *= x3
        for _ in range(exps[r, 4]):
            term *= x4
        total += term
    return total


@njit(cache=True, inline="always", error_model="numpy")
def model_at(d: float, tau: float, kappa: float, rho: float, v: float, red, exps, coefs,
             mpar, law, q) -> float:
    """A model on its transformed scale at gap ``d`` (m) and the current inputs.

    A model reduced in d_min (:func:`reduce_in_d`) evaluates ``red`` (or calls its law with
    d, τ, κ, ρ, v); any other evaluates its terms (or law) at its quantities in ``q``.
    """
    if mpar[M_REDUCED] != 0.0:
        if law != 0:
            return law_at(law, d, tau, kappa, rho, v, mpar)
        return poly_in_d(red, mpar, d)
    return model_at_quantities(exps, coefs, mpar, law, q)


@njit(cache=True, error_model="numpy")
def model_at_quantities(exps, coefs, mpar, law, q) -> float:
    """:func:`model_at` of a model not reduced in d_min, at its quantities in ``q``.

    Not inlined: the reduced path stays small inside the right-hand side (the general one
    inlined four times over made the whole right-hand side ~50 % slower).
    """
    d, tau, kappa, rho, v = q[0], q[1], q[2], q[3], q[4]
    x0 = model_input(0, d, tau, kappa, rho, v, mpar, q)
    x1 = model_input(1, d, tau, kappa, rho, v, mpar, q)
    x2 = model_input(2, d, tau, kappa, rho, v, mpar, q)
    x3 = model_input(3, d, tau, kappa, rho, v, mpar, q)
    x4 = model_input(4, d, tau, kappa, rho, v, mpar, q)
    if law != 0:
        return call_law(law, x0, x1, x2, x3, x4)
    return poly_at(exps, coefs, x0, x1, x2, x3, x4)


@njit(cache=True, inline="always", error_model="numpy")
def check_range(t: float, element: int, d: float, tau: float, kappa: float, rho: float,
                v: float, mpar, q, ranges) -> None:
    """Count the inputs of a model outside its factor box into ``ranges`` (slots × fields:
    count, and the first time, element and value; :data:`drillstring.layout.RANGE_FIELDS`)."""
    for k in range(MODEL_SLOTS):
        lo, hi = mpar[M_LOW + k], mpar[M_HIGH + k]
        if not lo <= hi:
            continue  # no box (an unused slot, or a law without one)
        x = model_input(k, d, tau, kappa, rho, v, mpar, q)
        if not lo <= x <= hi:
            row = ranges[k]
            if row[L.R_COUNT] == 0.0:
                row[L.R_TIME], row[L.R_ELEMENT], row[L.R_VALUE] = t, element, x
            row[L.R_COUNT] += 1.0
