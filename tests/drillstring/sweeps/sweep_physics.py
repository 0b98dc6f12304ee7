"""Point functions for the sweep tests: a damped single-degree-of-freedom rotor under imbalance.

m x'' + 2 ζ ω m x' + ω² m x = m e Ω² cos(Ω t). The steady-state amplitude is
r = e (Ω/ω)² / √((1 − (Ω/ω)²)² + (2 ζ Ω/ω)²)
(simulation-notes.md §5.7, the classic imbalance-response formula). These live
in a plain module (not a test file) so Dask workers can import them.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from drillstring.sweeps.points import PointResult

#: Base configuration: natural frequency f_n (Hz), damping ratio zeta (fraction),
#: imbalance eccentricity e (m), rotary speed rpm (rev/min), simulated periods.
BASE = {"f_n": 2.0, "zeta": 0.05, "e": 1e-3, "rpm": 60.0, "periods": 60}


def analytic_amplitude(c: dict) -> float:
    """Steady-state imbalance amplitude, m."""
    r = (c["rpm"] * 2 * math.pi / 60) / (2 * math.pi * c["f_n"])
    return c["e"] * r**2 / math.sqrt((1 - r**2) ** 2 + (2 * c["zeta"] * r) ** 2)


def imbalance_response(c: dict, series: bool = False):
    """Integrate the SDOF rotor and measure its steady-state amplitude (last 10 periods).

    With ``series`` the last 10 periods come back too (a PointResult with t, x in s, m).
    """
    if c["zeta"] <= 0:
        raise ValueError(f"zeta = {c['zeta']}: an undamped rotor has no steady state")
    w = 2 * math.pi * c["f_n"]
    big_w = c["rpm"] * 2 * math.pi / 60
    period = 2 * math.pi / big_w

    def rhs(t, y):
        return [y[1], c["e"] * big_w**2 * math.cos(big_w * t) - 2 * c["zeta"] * w * y[1]
                - w**2 * y[0]]

    t_end = c["periods"] * period
    t_eval = np.linspace(t_end - 10 * period, t_end, 2001)
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-14,
                    t_eval=t_eval)
    metrics = {"amplitude_m": float(np.max(np.abs(sol.y[0]))), "analytic_m": analytic_amplitude(c)}
    if not series:
        return metrics
    return PointResult(metrics, pd.DataFrame({"t": sol.t, "x": sol.y[0]}))


#: Fluid state (case-study factors, paper Eq. 6 units with d_min in mm) and rotor at resonance.
FLUID = {"dmin": 18.25, "tau": 5.0, "kappa": 1.0, "rho": 1150.0, "v": 0.75}


def fluid_damped_rotor(c: dict) -> dict[str, float]:
    """The rotor with ζ (percent) from the damping model ``c["damping"]`` at the fluid state."""
    zeta = float(c["damping"].predict({k: [c[k]] for k in FLUID})[0]) / 100.0
    return {"zeta": zeta, **imbalance_response(dict(c, zeta=zeta))}


def eq6_refits(sigmas: tuple[float, ...], seed: int) -> dict:
    """Eq. 6's terms refitted on the case-study design to Eq. 6 + white noise of each σ (pp).

    The case-study model with a known truth: its coefficient covariance is σ²(XᵀX)⁻¹.
    """
    import rsm
    from drillstring.casestudy.design import CASE_FACTORS, case_study_design
    from drillstring.casestudy.published import zeta_eq6_mm

    runs = case_study_design().to_frame()
    truth = zeta_eq6_mm()
    rng = np.random.default_rng(seed)
    return {
        sigma: rsm.fit(runs.assign(zeta=truth.predict(runs) + rng.normal(0.0, sigma, len(runs))),
                       "zeta", CASE_FACTORS, model=list(truth.terms), response_unit="%")
        for sigma in sigmas
    }
