"""Modal quantities shared by every estimator: poles ↔ (ζ, f_n, f_d, δ)."""

from __future__ import annotations

import math
from dataclasses import dataclass


def zeta_from_delta(delta: float) -> float:
    """The paper's Eq. 2: ``ζ = δ / √(4π² + δ²)`` (exact for viscous damping).

    Examples
    --------
    >>> round(zeta_from_delta(2 * math.pi * 0.02 / math.sqrt(1 - 0.02**2)), 12)
    0.02
    """
    return delta / math.sqrt(4 * math.pi**2 + delta**2)


@dataclass(frozen=True)
class Mode:
    """One damped mode ``A e^{-σt} cos(ω_d t + φ)``.

    ``sigma`` (1/s) and ``f_d`` (Hz) are what estimators measure; the rest
    follows exactly: ``ω_n = √(ω_d² + σ²)``, ``ζ = σ/ω_n`` (a fraction),
    ``δ = σ T_d``. Standard errors are NaN when the method gives none.

    Examples
    --------
    >>> m = Mode(sigma=0.2 * math.pi, f_d=5.0 * math.sqrt(1 - 0.02**2))
    >>> round(m.zeta, 12), round(m.f_n, 12)
    (0.02, 5.0)
    """

    sigma: float
    f_d: float
    amplitude: float = math.nan
    sigma_stderr: float = math.nan
    f_d_stderr: float = math.nan

    @property
    def omega_d(self) -> float:
        """Damped angular frequency ω_d = 2π f_d (rad/s)."""
        return 2 * math.pi * self.f_d

    @property
    def omega_n(self) -> float:
        """Natural angular frequency ω_n = √(ω_d² + σ²) (rad/s)."""
        return math.hypot(self.omega_d, self.sigma)

    @property
    def f_n(self) -> float:
        """Natural frequency (Hz)."""
        return self.omega_n / (2 * math.pi)

    @property
    def zeta(self) -> float:
        """Damping ratio ζ = σ/ω_n (a fraction; NaN if ω_n = 0)."""
        return self.sigma / self.omega_n if self.omega_n > 0 else math.nan

    @property
    def delta(self) -> float:
        """Logarithmic decrement δ = σ/f_d per period (NaN if f_d = 0)."""
        return self.sigma / self.f_d if self.f_d > 0 else math.nan

    @property
    def zeta_stderr(self) -> float:
        """Standard error of ζ from those of σ and f_d (delta method)."""
        # dζ/dσ = ω_d²/ω_n³ and dζ/dω_d = -σω_d/ω_n³ (delta method).
        wn3 = self.omega_n**3
        if not wn3:
            return math.nan
        ds = self.omega_d**2 / wn3 * self.sigma_stderr
        dw = self.sigma * self.omega_d / wn3 * 2 * math.pi * self.f_d_stderr
        if math.isnan(dw):
            return abs(ds)
        return math.hypot(ds, dw)
