"""Synthetic decay traces with known truth, for tests, benchmarks and demos."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rsm.decay.trace import Trace
from rsm.errors import RsmError


def synthetic(
    zeta: float = 0.02,
    f_n: float = 5.0,
    *,
    dt: float | None = None,
    samples_per_cycle: float = 40.0,
    duration: float = 10.0,
    amplitude: float = 1.0,
    phase: float = 0.0,
    modes: Sequence[tuple[float, float, float]] = (),
    noise: float = 0.0,
    offset: float = 0.0,
    drift: float = 0.0,
    quantisation: float = 0.0,
    coulomb: float = 0.0,
    impulse: float = 0.0,
    seed: int | np.random.Generator | None = None,
    unit: str = "m",
) -> Trace:
    """Free decay ``A e^{-ζω_n t} cos(ω_d t + φ)`` plus chosen imperfections.

    Parameters
    ----------
    zeta, f_n : damping ratio (a fraction, 0.02 = 2 %) and natural frequency in Hz
        of the main mode.
    dt : sampling step in s; default ``1 / (samples_per_cycle * f_n)``.
    duration : record length in s (after the pre-trigger segment, if any).
    amplitude, phase : first amplitude A₀ (in ``unit``) and phase in rad.
    modes : extra modes as ``(f_n [Hz], zeta, amplitude)``.
    noise : white-noise standard deviation as a fraction of A₀.
    offset : constant offset as a fraction of A₀.
    drift : linear drift in A₀ per second.
    quantisation : quantisation step in ``unit`` (0: none).
    coulomb : dry-friction amplitude loss per cycle ΔA = 4F/k as a fraction
        of A₀; the main mode then decays linearly and stops in the dead band.
    impulse : length in s of a quiet pre-trigger segment before an impulse;
        the response then starts from rest, ``A e^{-σt} sin(ω_d t)``.
    seed : random seed or generator for the noise.

    Returns
    -------
    Trace with ``meta["truth"]`` holding the parameters.

    Examples
    --------
    >>> tr = synthetic(zeta=0.05, f_n=2.0, dt=0.01, duration=5.0)
    >>> len(tr), tr.meta["truth"]["zeta"]
    (501, 0.05)
    """
    if not 0 <= zeta < 1:
        raise RsmError(f"synthetic: zeta={zeta} must be a fraction in [0, 1)")
    if f_n <= 0 or duration <= 0:
        raise RsmError("synthetic: f_n and duration must be positive")
    step = float(dt) if dt else 1.0 / (samples_per_cycle * f_n)
    rng = np.random.default_rng(seed)
    t_rel = np.arange(0.0, duration + 0.5 * step, step)
    if coulomb > 0:
        x = _coulomb_decay(t_rel, zeta, f_n, amplitude, coulomb * amplitude / 4.0)
    else:
        x = _mode(t_rel, zeta, f_n, amplitude, phase, from_rest=impulse > 0)
    for f_k, z_k, a_k in modes:
        x = x + _mode(t_rel, z_k, f_k, a_k * amplitude, phase, from_rest=impulse > 0)
    t = t_rel
    if impulse > 0:
        pre = np.arange(-impulse, 0.0, step)
        t = np.concatenate([pre, t_rel]) + impulse
        x = np.concatenate([np.zeros(pre.size), x])
    x = x + amplitude * (offset + drift * t)
    if noise:
        x = x + rng.normal(0.0, noise * amplitude, t.size)
    if quantisation:
        x = np.round(x / quantisation) * quantisation
    truth = {"zeta": zeta, "f_n": f_n, "modes": [list(m) for m in modes], "noise": noise,
             "offset": offset, "drift": drift, "coulomb": coulomb, "impulse": impulse}
    return Trace(t, x, unit=unit, source_format="synthetic", meta={"truth": truth})


def _mode(t, zeta, f_n, amplitude, phase, from_rest):
    w_n = 2 * np.pi * f_n
    w_d = w_n * np.sqrt(1 - zeta**2)
    env = amplitude * np.exp(-zeta * w_n * t)
    if from_rest:
        # Impulse response scaled so its first peak is close to `amplitude`.
        return env * np.sin(w_d * t) / np.exp(-zeta * w_n * np.pi / (2 * w_d))
    return env * np.cos(w_d * t + phase)


def _coulomb_decay(t, zeta, f_n, amplitude, mu):
    """Piecewise-exact response with dry friction ``mu = F/k`` (and viscous ``zeta``).

    Between turning points the velocity sign s is fixed, so ``x + s·mu`` is a
    free viscous decay from rest; motion stops once |x| ≤ mu (static friction).
    """
    w_n = 2 * np.pi * f_n
    w_d = w_n * np.sqrt(1 - zeta**2)
    half = np.pi / w_d
    turns, x_turn = [0.0], [amplitude]
    while abs(x_turn[-1]) > mu and turns[-1] < t[-1]:
        s = -np.sign(x_turn[-1])  # moving towards the other side
        x_turn.append(-(x_turn[-1] + s * mu) * np.exp(-zeta * w_n * half) - s * mu)
        turns.append(turns[-1] + half)
    turns_a, x_a = np.array(turns), np.array(x_turn)
    k = np.clip(np.searchsorted(turns_a, t, side="right") - 1, 0, len(turns_a) - 1)
    tau = t - turns_a[k]
    s = -np.sign(x_a[k])
    y0 = x_a[k] + s * mu
    y = y0 * np.exp(-zeta * w_n * tau) * (np.cos(w_d * tau) + zeta * w_n / w_d * np.sin(w_d * tau))
    x = y - s * mu
    stopped = (k == len(turns_a) - 1) & (np.abs(x_a[-1]) <= mu)
    return np.where(stopped, x_a[-1], x)
