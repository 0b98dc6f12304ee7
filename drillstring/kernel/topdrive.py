"""The top drive: PID + effort source + unit gyrator = ideal speed source (ref. §Top drive).

The error is e = ω₁ − ω_set (the file's sign), the PID is 20-sim's with the
"tameness" β on the derivative:
pd = x_pd + (kp/β)·e, ẋ_pd = (kp·e − pd)/(β·τ_D), ẋ_pi = pd/τ_I, u = x_pi + pd,
and the gyrator makes ω₁ = u on all three axes, an algebraic loop solved in
closed form: ω₁ = ((kp/β)·ω_set − x_pd − x_pi)/((kp/β) − 1). The set-point
may ramp linearly from 0 over ``ramp`` seconds (0 = the file's step).
"""

from __future__ import annotations

from numba import njit

from drillstring import layout as L


@njit(cache=True, inline="always", error_model="numpy")
def set_point(t: float, par) -> tuple[float, float]:
    """(ω_set,z, dω_set,z/dt) at time ``t`` in rad/s and rad/s²."""
    w = par[L.P_WSET]
    ramp = par[L.P_RAMP]
    if ramp > 0.0 and t < ramp:
        return w * t / ramp, w / ramp
    return w, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def top_drive(t: float, y, dy, pid: int, par, omega, omega_dot) -> None:
    """Imposed ω₁ and dω₁/dt (3 each, body frame) and the PID state rates into ``dy``."""
    kp, beta, td, ti = par[L.P_KP], par[L.P_BETA], par[L.P_TD], par[L.P_TI]
    ratio = kp / beta
    wz, wz_dot = set_point(t, par)
    for c in range(3):
        ws = wz if c == 2 else 0.0
        ws_dot = wz_dot if c == 2 else 0.0
        xpd = y[pid + L.PID_PD + c]
        xpi = y[pid + L.PID_PI + c]
        w = (ratio * ws - xpd - xpi) / (ratio - 1.0)
        e = w - ws
        pd = xpd + ratio * e
        dxpd = (kp * e - pd) / (beta * td)
        dxpi = pd / ti
        dy[pid + L.PID_PD + c] = dxpd
        dy[pid + L.PID_PI + c] = dxpi
        omega[c] = w
        omega_dot[c] = (ratio * ws_dot - dxpd - dxpi) / (ratio - 1.0)
