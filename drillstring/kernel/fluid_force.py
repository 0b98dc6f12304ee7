"""The fluid-force stage: every element's gaps, lateral added mass, lateral damper and drag.

One pass over the string before the element loop of the right-hand side (the way
MuJoCo's ``mj_step`` computes a quantity for all bodies in one stage): the rows of
``data.fluid`` (one per element, :data:`~drillstring.layout.FLUID_SIGNALS`) receive

* d_min,x and d_min,y (m): the file's signed gaps or the radial gap (ref. model §Gap);
* the added mass M_a = (m_a' + ρ·A_bore)·L (kg), m_a' = ρπa²·C_m with the potential-flow
  concentric C_m = (b² + a²)/(b² − a²) or a model's C_m (or m_a'), at the radial gap
  (the same for motion along and across the line of centres: Chen 1987, ch. 2);
* the lateral dampers R_x, R_y (N·s/m): a fixed R, a fixed ζ or a ζ model made a damper by
  the ζ convention (:mod:`drillstring.zeta_convention`: the file's C_c = 2√(m/C_S), or the
  pipe unit's c' = 2ζ·ω_wet·(m' + m_a'), R = 2ζ√(k'·L·(m + M_a))), a model of R, or a
  coefficient model (c' = ρπa²·ω·C_v, or c'; R = c'·L), raised to the floor;
* the upward drag F_a (N), capped by the optional guard (ref. model §Drag).

Each model is evaluated for all elements in one loop (:func:`model_column`): a model of
d_min, τ, κ, ρ, v reduced once to a polynomial in d_min (or its law), any other at the
element's quantities (:data:`~drillstring.layout.QUANTITIES`, ``data.quantities``: the
section's, recomputed only when the fluid inputs change, and the gap's). The stage takes
the whole model and data once, so the element loop handles plain numbers (the kernel's
right-hand side stays as fast as without these options: ``drillstring/docs/benchmarks.md``).
"""

from __future__ import annotations

import math

from numba import njit

from drillstring import layout as L
from drillstring.kernel.fluid import (
    apparent_viscosity,
    back_transform,
    beyond_pole,
    check_range,
    law_at,
    model_at_quantities,
    poly_in_d,
    reduce_in_d,
)


@njit(cache=True, inline="always", error_model="numpy")
def section_quantities(elem, e: int, tau: float, kappa: float, rho: float, v: float, par,
                       q) -> None:
    """Fill ``q`` (:data:`~drillstring.layout.QUANTITIES`, SI) but the gap's entries.

    The coefficient frequency is the configured one or the unit's wet first-mode frequency
    √(k'/(m' + ρ·(A_bore + π·a²·C_m,pot)))/2π with the potential-flow added mass (the
    frequency the CFD stage drives a unit at); ν_eff and β from
    :func:`~drillstring.kernel.fluid.apparent_viscosity` at the shear rate ω; the CFD
    coefficient models' groups (:func:`drillstring.cfd.groups.section_groups`, the same
    formulas) at the amplitude ``par[P_AMPLITUDE]``.
    """
    a, b = elem[e, L.EP_RADIUS], elem[e, L.EP_WELL]
    q[L.Q_TAU], q[L.Q_KAPPA], q[L.Q_RHO], q[L.Q_V] = tau, kappa, rho, v
    q[L.Q_RADIUS], q[L.Q_WELLBORE], q[L.Q_RATIO] = a, b, b / a
    f = elem[e, L.EP_FREQUENCY]
    if not f > 0.0:
        moving = elem[e, L.EP_M] / par[L.P_L] + rho * (elem[e, L.EP_BORE]
                                                       + elem[e, L.EP_POTENTIAL])
        f = math.sqrt(elem[e, L.EP_KUNIT] / moving) / (2.0 * math.pi)
    q[L.Q_FREQUENCY] = f
    omega = 2.0 * math.pi * f
    n = par[L.P_FLOW_INDEX]
    nu = apparent_viscosity(tau, kappa, n, omega) / rho
    q[L.Q_VISCOSITY] = nu
    q[L.Q_STOKES] = omega * a * a / nu
    # the CFD coefficient models' groups (drillstring.cfd.groups): the squeeze flow's wall
    # shear rate 6ωA·a/(b − a)² and the axial flow's 6v/(b − a), capped below as the CFD's
    # regularisation, the apparent viscosity floored as the CFD floors it
    gap = b - a
    q[L.Q_LOG_GAP] = math.log(gap / a)
    rate = math.hypot(6.0 * omega * par[L.P_AMPLITUDE] * a / (gap * gap), 6.0 * v / gap)
    rate = max(rate, L.CAP_SHEAR_RATE_S)
    viscous = kappa * rate ** n
    mu = max(L.MU_FLOOR_PA_S, (tau + viscous) / rate)
    q[L.Q_PLASTIC] = tau / (tau + viscous) if tau + viscous > 0.0 else 0.0
    q[L.Q_LOG_STOKES] = math.log10(rho * omega * a * a / mu)


@njit(cache=True, inline="always", error_model="numpy")
def gap_quantities(d: float, elem, e: int, q) -> None:
    """The gap's entries of ``q``: d_min (m), d_min/a and the eccentricity ratio."""
    a = elem[e, L.EP_RADIUS]
    q[L.Q_DMIN] = d
    q[L.Q_GAP_RATIO] = d / a
    q[L.Q_ECCENTRICITY] = 1.0 - d / (elem[e, L.EP_WELL] - a)


@njit(cache=True, error_model="numpy")
def update_sections(tau: float, kappa: float, rho: float, v: float, model, data) -> bool:
    """The elements' section quantities at the fluid inputs into ``data.quantities``,
    recomputed only when the inputs changed since the last call (then True)."""
    key = data.scratch[L.X_QUANTITIES_KEY]
    if (key[L.K_VALID] == 1.0 and key[L.K_TAU] == tau and key[L.K_KAPPA] == kappa
            and key[L.K_RHO] == rho and key[L.K_V] == v):
        return False
    for i in range(model.elem.shape[0]):
        section_quantities(model.elem, i, tau, kappa, rho, v, model.par, data.quantities[i])
    key[L.K_TAU], key[L.K_KAPPA], key[L.K_RHO], key[L.K_V] = tau, kappa, rho, v
    key[L.K_VALID] = 1.0
    return True


@njit(cache=True, inline="always", error_model="numpy")
def reads_gap(mpar) -> bool:
    """Whether a model reads the gap (d_min, d_min/a or the eccentricity): a model reduced in
    d_min does; any other only if one of its inputs is one of them."""
    if mpar[L.M_REDUCED] != 0.0:
        return True
    for k in range(L.MODEL_SLOTS):
        index = int(mpar[L.M_INPUTS + k])
        if index == L.Q_DMIN or index == L.Q_GAP_RATIO or index == L.Q_ECCENTRICITY:
            return True
    return False


@njit(cache=True, error_model="numpy")
def model_column(src: int, dst: int, tau: float, kappa: float, rho: float, v: float, red, exps,
                 coefs, mpar, law, t: float, check: bool, ranges, role: int, fresh: bool,
                 model, data) -> None:
    """A model's value on its transformed scale at every element's gap ``fluid[:, src]``
    into ``fluid[:, dst]``; with ``check``, its inputs outside the factor box are counted
    into ``ranges`` (:func:`~drillstring.kernel.fluid.check_range`).

    A model that reads no gap (:func:`reads_gap`: of the section's quantities only) keeps
    its values in ``data.section_models[:, role]`` and evaluates again only when the section
    quantities were recomputed (``fresh``): for constant fluid inputs, once per run.
    """
    fl, elem, quantities, cache = data.fluid, model.elem, data.quantities, data.section_models
    reduced = mpar[L.M_REDUCED] != 0.0
    sectional = not reads_gap(mpar)
    for i in range(fl.shape[0]):
        d = fl[i, src]
        if sectional and not fresh:
            w = cache[i, role]
        elif not reduced:
            gap_quantities(d, elem, i, quantities[i])
            w = model_at_quantities(exps, coefs, mpar, law, quantities[i])
            cache[i, role] = w
        elif law != 0:
            w = law_at(law, d, tau, kappa, rho, v, mpar)
        else:
            w = poly_in_d(red, mpar, d)
        if check:
            check_range(t, i, d, tau, kappa, rho, v, mpar, quantities[i], ranges)
        fl[i, dst] = w


@njit(cache=True, inline="always", error_model="numpy")
def zeta_damper(m: float, cc: float, k_unit: float, wet: float, length: float,
                convention: int) -> float:
    """The damper per unit ζ (N·s/m): the file's C_c, or 2√(k'·L·(m + M_a)) with the wet
    mass ``wet`` = M_a (kg) the element adds (the pipe unit's rule, ζ referred to the wet
    mass at the wet frequency)."""
    if convention == L.ZETA_UNIT:
        return 2.0 * math.sqrt(k_unit * length * (m + wet))
    return cc


@njit(cache=True, inline="always", error_model="numpy")
def damper_of(out: float, kind: int, rho: float, a: float, frequency: float, length: float,
              per_zeta: float) -> float:
    """The damper R (N·s/m) a model's output ``out`` of output ``kind`` stands for."""
    if kind == L.OUT_PERCENT:
        return 0.01 * out * per_zeta
    if kind == L.OUT_FRACTION:
        return out * per_zeta
    if kind == L.OUT_COEFFICIENT:
        return out
    if kind == L.OUT_DIMENSIONLESS:
        # C_v: c' = ρ·π·a²·ω·C_v per length (drillstring.cfd.theory's convention)
        return rho * math.pi * a * a * 2.0 * math.pi * frequency * out * length
    if kind == L.OUT_PER_LENGTH:
        return out * length
    return math.nan


@njit(cache=True, error_model="numpy")
def fluid_stage(t: float, y, tau: float, kappa: float, rho: float, v: float, model, data,
                check: bool) -> None:
    """Every element's d_min,x, d_min,y, R_x, R_y, F_a and M_a into ``data.fluid``.

    ``check``: also count every model's inputs outside its factor box into
    ``data.ranges`` (at the output samples only, where the signals are computed).
    """
    par, lay, elem, fl, aux = model.par, model.lay, model.elem, data.fluid, data.scratch
    n, length = fl.shape[0], par[L.P_L]
    dm_red, dr_red, am_red = aux[L.X_DAMPING_POLY], aux[L.X_DRAG_POLY], aux[L.X_ADDED_MASS_POLY]
    dm_p, dr_p, am_p = model.damping_mpar, model.drag_mpar, model.added_mass_mpar
    reduce_in_d(model.damping_exps, model.damping_coefs, dm_p, tau, kappa, rho, v, dm_red)
    reduce_in_d(model.drag_exps, model.drag_coefs, dr_p, tau, kappa, rho, v, dr_red)
    reduce_in_d(model.added_mass_exps, model.added_mass_coefs, am_p, tau, kappa, rho, v,
                am_red)
    damp, drag = int(par[L.P_DAMP_MODE]), int(par[L.P_DRAG_MODE])
    added_mode = int(par[L.P_ADDED_MASS_MODE])
    if ((added_mode == L.ADDED_MODEL and am_p[L.M_REDUCED] == 0.0)
            or (damp >= L.DAMP_MODEL and (dm_p[L.M_REDUCED] == 0.0 or (
                damp == L.DAMP_COEFFICIENT and int(dm_p[L.M_OUT]) == L.OUT_DIMENSIONLESS)))
            or (drag == L.DRAG_MODEL and dr_p[L.M_REDUCED] == 0.0)):
        fresh = update_sections(tau, kappa, rho, v, model, data)
    else:
        fresh = False
    radial = int(par[L.P_DMIN_MODE]) == L.DMIN_RADIAL
    for i in range(n):
        eo = lay[L.LAY_EO + i]
        x, yy = y[eo + L.E_DISPLACEMENT], y[eo + L.E_DISPLACEMENT + 1]
        clearance = elem[i, L.EP_FLUID_CLEARANCE]
        if radial:
            d = clearance - math.sqrt(x * x + yy * yy)
            fl[i, L.D_DMIN_X], fl[i, L.D_DMIN_Y] = d, d
        else:
            fl[i, L.D_DMIN_X], fl[i, L.D_DMIN_Y] = clearance - x, clearance - yy
        # the added mass column holds the radial gap until the added mass replaces it
        fl[i, L.D_ADDED_MASS] = clearance - math.sqrt(x * x + yy * yy) \
            if added_mode == L.ADDED_MODEL else 0.0
    if added_mode == L.ADDED_MODEL:
        model_column(L.D_ADDED_MASS, L.D_ADDED_MASS, tau, kappa, rho, v, am_red,
                     model.added_mass_exps, model.added_mass_coefs, am_p,
                     model.laws[L.LAW_ADDED_MASS], t, check, data.ranges[L.LAW_ADDED_MASS],
                     L.LAW_ADDED_MASS, fresh, model, data)
        dimensionless = int(am_p[L.M_OUT]) == L.OUT_DIMENSIONLESS
        for i in range(n):
            out = back_transform(fl[i, L.D_ADDED_MASS], am_p)
            a = elem[i, L.EP_RADIUS]
            per_length = rho * math.pi * a * a * out if dimensionless else out
            fl[i, L.D_ADDED_MASS] = (rho * elem[i, L.EP_BORE] + per_length) * length
    elif added_mode == L.ADDED_POTENTIAL:
        for i in range(n):
            fl[i, L.D_ADDED_MASS] = rho * (elem[i, L.EP_BORE]
                                           + elem[i, L.EP_POTENTIAL]) * length
    if damp >= L.DAMP_MODEL:
        law = model.laws[L.LAW_DAMPING]
        model_column(L.D_DMIN_X, L.D_DAMPING_X, tau, kappa, rho, v, dm_red,
                     model.damping_exps, model.damping_coefs, dm_p, law, t, check,
                     data.ranges[L.LAW_DAMPING], L.LAW_DAMPING, fresh, model, data)
        if radial:
            # one radial gap for both directions: the same model value (counted once)
            for i in range(n):
                fl[i, L.D_DAMPING_Y] = fl[i, L.D_DAMPING_X]
        else:
            model_column(L.D_DMIN_Y, L.D_DAMPING_Y, tau, kappa, rho, v, dm_red,
                         model.damping_exps, model.damping_coefs, dm_p, law, t, check,
                         data.ranges[L.LAW_DAMPING], L.LAW_DAMPING, fresh, model, data)
    convention, kind = int(par[L.P_ZETA_CONVENTION]), int(dm_p[L.M_OUT])
    value, floor = par[L.P_DAMP_VALUE], par[L.P_DAMP_FLOOR]
    for i in range(n):
        if convention == L.ZETA_UNIT and added_mode == L.ADDED_NONE:
            # ζ is referred to the unit's wet mass even when the run leaves it out
            wet = rho * (elem[i, L.EP_BORE] + elem[i, L.EP_POTENTIAL]) * length
        else:
            wet = fl[i, L.D_ADDED_MASS]
        for col in (L.D_DAMPING_X, L.D_DAMPING_Y):
            if damp == L.DAMP_FIXED_R:
                r = value
            elif damp == L.DAMP_FIXED_ZETA:
                r = 0.01 * value * zeta_damper(elem[i, L.EP_M], elem[i, L.EP_CC],
                                               elem[i, L.EP_KUNIT], wet, length, convention)
            else:
                per_zeta = zeta_damper(elem[i, L.EP_M], elem[i, L.EP_CC], elem[i, L.EP_KUNIT],
                                       wet, length, convention)
                r = damper_of(back_transform(fl[i, col], dm_p), kind, rho,
                              elem[i, L.EP_RADIUS], data.quantities[i, L.Q_FREQUENCY], length,
                              per_zeta)
            # the floor bounds R from below (a fitted model extrapolated outside its data can
            # give R < 0, an energy source); −inf leaves R as it is and a NaN R stays NaN, so
            # a broken model is still reported, not hidden
            fl[i, col] = floor if r < floor else r
    if drag == L.DRAG_MODEL:
        model_column(L.D_DMIN_X, L.D_DRAG, tau, kappa, rho, v, dr_red, model.drag_exps,
                     model.drag_coefs, dr_p, model.laws[L.LAW_DRAG], t, check,
                     data.ranges[L.LAW_DRAG], L.LAW_DRAG, fresh, model, data)
        guard = par[L.P_DRAG_GUARD]
        for i in range(n):
            w = fl[i, L.D_DRAG]
            if guard > 0.0 and beyond_pole(w, dr_p):
                fl[i, L.D_DRAG] = guard
                continue
            f = back_transform(w, dr_p)
            fl[i, L.D_DRAG] = min(max(f, -guard), guard) if guard > 0.0 else f
    else:
        for i in range(n):
            fl[i, L.D_DRAG] = 0.0


@njit(cache=True, error_model="numpy")
def fluid_point(d: float, tau: float, kappa: float, rho: float, v: float, element: int,
                model, data):
    """(R_x, F_a) of element ``element`` (0-based) at gap ``d`` (m) at rest, as the kernel
    applies them (the element displaced by the clearance − d along x)."""
    y = data.y
    y[:] = 0.0
    eo = model.lay[L.LAY_EO + element]
    y[eo + L.E_DISPLACEMENT] = model.elem[element, L.EP_FLUID_CLEARANCE] - d
    fluid_stage(0.0, y, tau, kappa, rho, v, model, data, False)
    return data.fluid[element, L.D_DAMPING_X], data.fluid[element, L.D_DRAG]
