"""Added mass, damping, ζ and f_n from a forced-oscillation run.

The section is moved with a prescribed displacement x(t) = X sin(ωt) and the
fluid force on it, F(t) per length, is recorded. Over whole periods after the
start-up transient, least squares fits

    F(t) ≈ F_s sin(ωt) + F_c cos(ωt) + F_0 + F_1 (t − t_mid),

(the mean and drift terms keep an offset from biasing the harmonic parts).
With F = −m_a ẍ − c ẋ for the linear fluid force,

    m_a = F_s / (X ω²)   (added mass per length, kg/m),
    c   = −F_c / (X ω)   (damping per length, N·s/m²),

and the section (structural + bore-fluid mass m per length, stiffness k per
length) then has f_n = √(k/(m + m_a))/2π and ζ = c / (2√(k(m + m_a))) — the
harmonic definitions of :func:`drillstring.cfd.theory.predict_section`.

For a nonlinear (power-law, yield-stress) fluid the force is not sinusoidal;
the first-harmonic parts are then the equivalent linearisation: F_c gives the
energy dissipated per cycle exactly (∮F dx = π X F_c), so ``zeta`` is the
energy-equivalent viscous damping ratio at amplitude X, and the
``residual`` (rms of what the fit leaves, relative to the harmonic's rms)
says how far from linear the response is.

The samples are weighted by their share of the time axis (trapezoid rule), so
an adaptive solver time step does not bias the fit; over whole periods the
fit is then the Fourier projection.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from drillstring.cfd.section import Section
from drillstring.errors import SimulationError

#: columns of :meth:`ForcedResult.to_dict`, in order (shared names with rsm.decay's DecayResult)
COLUMNS = (
    "zeta", "zeta_percent", "f_n", "omega_n", "method", "added_mass", "damping", "c_m", "c_v",
    "frequency", "amplitude", "n_periods", "samples_per_period", "residual", "lift_ratio",
    "start", "end", "flags",
)

#: Sideways/in-line force ratio above which a run is not trusted (the problems are symmetric
#: about the line of motion, so any sideways force is numerical; stability study,
#: drillstring/docs/cfd.md: runs above ~1e-2 gave non-physical ζ).
LIFT_LIMIT = 1.0e-2

#: warning names → what they mean
FLAGS = {
    "short-record": "fewer than 2 whole periods after the transient: coefficients uncertain",
    "not-periodic": "the first and second half of the window disagree by more than 2 % in "
                    "added mass or damping: the start-up transient has not died out",
    "off-resonance": "the section's f_n differs from the forcing frequency by more than "
                     "0.5 %: rerun at f_n (iterate_wet_frequency) if the fluid force depends "
                     "on frequency",
    "nonlinear": "more than 5 % of the force is not at the forcing frequency: ζ is the "
                 "energy-equivalent value at this amplitude",
    "overdamped": "ζ ≥ 1: the section would not oscillate freely in this fluid",
    "sideways": f"the sideways force exceeds {LIFT_LIMIT:g} of the in-line force in a problem "
                "symmetric about the line of motion: the run is not trustworthy",
}


@dataclass
class ForcedResult:
    """Damping ratio and natural frequency of a section from one forced-oscillation run.

    Units: ``zeta`` is a fraction (0.02 = 2 % of critical); ``f_n`` and the
    forcing ``frequency`` in Hz, ``omega_n`` rad/s; ``added_mass`` kg/m,
    ``damping`` N·s/m² (both per length of pipe); ``c_m``, ``c_v``
    dimensionless (F = −ρπa²(C_m ẍ + ω C_v ẋ)); ``amplitude`` m; ``start``/``end``
    the fitted window in s; ``residual`` the rms misfit relative to the rms of the
    fitted harmonic force; ``lift_ratio`` the largest sideways force over the largest
    in-line force in the window (NaN when no sideways force was given). ``flags`` name
    warnings (:data:`FLAGS`).

    Examples
    --------
    >>> import numpy as np
    >>> from drillstring.cfd.section import Section
    >>> sec = Section(0.0635, 0.1, 30.0, 30.0 * (2 * np.pi * 4.5) ** 2)
    >>> t = np.arange(0.0, 3.0, 1e-3)
    >>> w = 2 * np.pi * 3.0
    >>> force = 40.0 * 1.5e-3 * w**2 * np.sin(w * t) - 10.0 * 1.5e-3 * w * np.cos(w * t)
    >>> res = analyze_forced(t, force, amplitude=1.5e-3, frequency=3.0, section=sec,
    ...                      density=1000.0)
    >>> round(res.added_mass, 6), round(res.damping, 6), res.method
    (40.0, 10.0, 'forced')
    """

    zeta: float
    f_n: float
    omega_n: float
    added_mass: float
    damping: float
    c_m: float
    c_v: float
    frequency: float
    amplitude: float
    n_periods: int
    samples_per_period: float
    residual: float
    lift_ratio: float
    start: float
    end: float
    flags: list[str]
    notes: list[str] = field(default_factory=list)
    method: str = "forced"
    extras: dict[str, Any] = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Flat row for a table; ``flags`` joined with ``";"``."""
        row = {k: getattr(self, k) for k in COLUMNS if k not in ("zeta_percent", "flags")}
        row["zeta_percent"] = 100.0 * self.zeta
        row["flags"] = ";".join(self.flags)
        return {k: row[k] for k in COLUMNS}

    def __str__(self) -> str:
        lines = [
            f"Forced-oscillation analysis (X = {self.amplitude:.4g} m at {self.frequency:.5g} Hz)",
            f"  damping ratio   zeta = {self.zeta:.5g}  (fraction; {100 * self.zeta:.3g} % of "
            "critical)",
            f"  natural freq.    f_n = {self.f_n:.5g} Hz  (omega_n = {self.omega_n:.5g} rad/s)",
            f"  added mass       m_a = {self.added_mass:.5g} kg/m  (C_m = {self.c_m:.5g})",
            f"  damping            c = {self.damping:.5g} N·s/m²  (C_v = {self.c_v:.5g})",
            f"  window {self.start:.4g}–{self.end:.4g} s, {self.n_periods} periods, "
            f"{self.samples_per_period:.1f} samples/period, residual {100 * self.residual:.2g} %",
        ]
        lines += [f"  [{name}] {FLAGS[name]}" for name in self.flags]
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)


def _trapezoid_weights(t: np.ndarray) -> np.ndarray:
    dt = np.diff(t)
    w = np.zeros_like(t)
    w[:-1] += 0.5 * dt
    w[1:] += 0.5 * dt
    return w


def _harmonic_parts(t: np.ndarray, force: np.ndarray, omega: float,
                    phase: float) -> tuple[float, float, float]:
    """(F_s, F_c, rms residual) of the weighted least-squares fit on one window."""
    mid = 0.5 * (t[0] + t[-1])
    design = np.column_stack([np.sin(omega * t + phase), np.cos(omega * t + phase),
                              np.ones_like(t), t - mid])
    root_w = np.sqrt(_trapezoid_weights(t))
    coef, *_ = np.linalg.lstsq(design * root_w[:, None], force * root_w, rcond=None)
    misfit = force - design @ coef
    rms = math.sqrt(float(np.sum(root_w ** 2 * misfit ** 2) / np.sum(root_w ** 2)))
    return float(coef[0]), float(coef[1]), rms


def analyze_forced(time: np.ndarray, force: np.ndarray, *, amplitude: float, frequency: float,
                   section: Section, density: float, transient_periods: float = 1.0,
                   phase: float = 0.0, motion_start: float = 0.0,
                   side_force: np.ndarray | None = None) -> ForcedResult:
    """Fit the fluid force of a forced run; return the section's ζ and f_n.

    Parameters
    ----------
    time : s, increasing.
    force : fluid force on the section in the direction of motion, **per length**
        (N/m; divide OpenFOAM's per-slab force by the slab depth, see
        :func:`analyze_forced_file`).
    amplitude : X in m of the prescribed displacement x(t) = X sin(ωt + phase).
    frequency : forcing frequency ω/2π in Hz.
    section : the structure (mass incl. bore fluid, stiffness, radius a).
    density : fluid density in kg/m³ (bore fluid mass, C_m and C_v normalisation).
    transient_periods : periods skipped after ``motion_start`` (s, when the
        motion began; OpenFOAM runs start at 0 and record from the first step)
        before the window begins; the window is the whole periods after that,
        ending at the last sample.
    phase : phase of the motion law in rad (0 for OpenFOAM's
        ``oscillatingDisplacement``).
    side_force : the force across the line of motion (same samples and unit), for the
        ``lift_ratio`` and the ``sideways`` flag; None skips that check.
    """
    t = np.asarray(time, dtype=float)
    f = np.asarray(force, dtype=float)
    if t.ndim != 1 or t.shape != f.shape:
        raise SimulationError(f"analyze_forced: time {t.shape} and force {f.shape} must be 1-D "
                              "arrays of the same length")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(f))):
        bad = int(np.flatnonzero(~(np.isfinite(t) & np.isfinite(f)))[0])
        raise SimulationError(f"analyze_forced: sample {bad} (t = {float(t[bad]):g} s) is not "
                              "finite; the run diverged there — check the solver log")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise SimulationError("analyze_forced: time must be strictly increasing (splice restarts "
                              "first, as rsm.decay.readers.openfoam does)")
    for name, value, unit in (("amplitude", amplitude, "m"), ("frequency", frequency, "Hz"),
                              ("density", density, "kg/m³")):
        if not (math.isfinite(value) and value > 0):
            raise SimulationError(f"analyze_forced: {name} = {value!r} {unit} must be positive")
    if not (math.isfinite(transient_periods) and transient_periods >= 0):
        raise SimulationError(f"analyze_forced: transient_periods = {transient_periods!r} must "
                              "be ≥ 0")
    period = 1.0 / frequency
    earliest = max(float(t[0]), motion_start + transient_periods * period) if t.size else 0.0
    n_periods = int(math.floor((t[-1] - earliest) / period + 1e-6)) if t.size else 0
    if n_periods < 1:
        raise SimulationError(
            f"analyze_forced: the record spans {(t[-1] - t[0]) if t.size else 0:.4g} s = "
            f"{(t[-1] - t[0]) / period if t.size else 0:.3g} periods of {frequency:g} Hz; with "
            f"transient_periods = {transient_periods:g} no whole period is left — run longer")
    end = float(t[-1])
    start = end - n_periods * period
    inside = t >= start - 1e-6 * period
    tw, fw = t[inside], f[inside]
    omega = 2 * math.pi * frequency
    f_s, f_c, rms = _harmonic_parts(tw, fw, omega, phase)

    m_a = f_s / (amplitude * omega ** 2)
    c = -f_c / (amplitude * omega)
    mass = section.moving_mass_per_length(density)
    k = section.stiffness_per_length_n_m2
    flags, notes = [], []
    if mass + m_a <= 0:
        raise SimulationError(
            f"analyze_forced: the fitted added mass {m_a:.4g} kg/m makes the moving mass "
            f"negative (structure {mass:.4g} kg/m); the force sign or the amplitude is wrong")
    omega_n = math.sqrt(k / (mass + m_a))
    zeta = c / (2.0 * math.sqrt(k * (mass + m_a)))
    m_ref = density * math.pi * section.outer_radius_m ** 2

    if n_periods < 2:
        flags.append("short-record")
    else:
        half = start + (n_periods // 2) * period
        first = (tw >= start - 1e-6 * period) & (tw <= half + 1e-6 * period)
        second = tw >= half - 1e-6 * period
        (s1, c1, _), (s2, c2, _) = (_harmonic_parts(tw[sel], fw[sel], omega, phase)
                                    for sel in (first, second))
        floor = 1e-9 * math.hypot(f_s, f_c)
        if (abs(s1 - s2) > max(0.02 * abs(f_s), floor)
                or abs(c1 - c2) > max(0.02 * abs(f_c), floor)):
            flags.append("not-periodic")
            notes.append(f"added mass {s1 / (amplitude * omega ** 2):.4g} vs "
                         f"{s2 / (amplitude * omega ** 2):.4g} kg/m, damping "
                         f"{-c1 / (amplitude * omega):.4g} vs {-c2 / (amplitude * omega):.4g} "
                         "N·s/m² in the two halves")
    if abs(omega_n / omega - 1) > 0.005:
        flags.append("off-resonance")
        notes.append(f"forced at {frequency:.5g} Hz, section f_n = {omega_n / (2 * math.pi):.5g}"
                     " Hz")
    residual = rms / max(math.hypot(f_s, f_c) / math.sqrt(2.0), 1e-300)
    if residual > 0.05:
        flags.append("nonlinear")
    lift = math.nan
    if side_force is not None:
        side = np.asarray(side_force, dtype=float)
        if side.shape != f.shape:
            raise SimulationError(f"analyze_forced: side_force {side.shape} and force {f.shape} "
                                  "must have the same samples")
        lift = float(np.abs(side[inside]).max() / max(float(np.abs(fw).max()), 1e-300))
        if lift > LIFT_LIMIT:
            flags.append("sideways")
    if zeta >= 1:
        flags.append("overdamped")
    return ForcedResult(
        zeta=zeta, f_n=omega_n / (2 * math.pi), omega_n=omega_n, added_mass=m_a, damping=c,
        c_m=m_a / m_ref, c_v=c / (m_ref * omega), frequency=float(frequency),
        amplitude=float(amplitude), n_periods=n_periods,
        samples_per_period=float(tw.size - 1) / n_periods, residual=residual,
        lift_ratio=lift, start=start, end=end, flags=flags, notes=notes,
        extras={"force_sin": f_s, "force_cos": f_c, "moving_mass": mass})


def analyze_forced_file(path: str | os.PathLike, *, amplitude: float, frequency: float,
                        section: Section, density: float, direction: str = "x",
                        transient_periods: float = 1.0, phase: float = 0.0) -> ForcedResult:
    """:func:`analyze_forced` on an OpenFOAM ``forces/force.dat`` (or its case folder).

    The ``total_<direction>`` force (N per slab) is divided by
    ``section.depth_m`` to give N/m; the other in-plane component is the sideways force
    of the ``lift_ratio``; restarts are spliced by :mod:`rsm.decay.readers.openfoam`.
    """
    from rsm.decay.readers import read

    if direction not in ("x", "y"):
        raise SimulationError(f"analyze_forced_file: direction={direction!r}; the section "
                              "moves in its plane, x or y")
    trace = read(path, format="openfoam", signal=f"total_{direction}")
    side = read(path, format="openfoam", signal=f"total_{'y' if direction == 'x' else 'x'}")
    if trace.unit != "N":
        raise SimulationError(f"{path}: column {trace.meta.get('channel')} is in "
                              f"{trace.unit or 'no unit'}, not a force in N; give the forces "
                              "function object's force.dat")
    res = analyze_forced(trace.t, trace.x / section.depth_m, amplitude=amplitude,
                         frequency=frequency, section=section, density=density,
                         transient_periods=transient_periods, phase=phase, motion_start=0.0,
                         side_force=side.x / section.depth_m)
    res.notes.append(f"force from {trace.meta.get('segments', [path])[0]} "
                     f"(total_{direction}, per slab depth {section.depth_m:g} m)")
    return res


def analyze_forced_case(folder: str | os.PathLike, *,
                        transient_periods: float = 1.0) -> ForcedResult:
    """:func:`analyze_forced_file` on a forced case folder written by ``write_case``.

    Amplitude, frequency, direction, section and density come from the case's
    ``case.json``; the force history from its ``postProcessing/forces``.
    """
    from drillstring.cfd.case import FORCE_FILE, SPEC_FILE, read_record

    spec_path = os.path.join(folder, SPEC_FILE)
    try:
        record = read_record(folder)  # a regular file, an object (no FIFO, no link)
        motion = record["motion"]
        section = Section(**record["section"])
        density = float(record["factors"]["rho_kg_m3"])
    except SimulationError:  # missing, unreadable or not an object: read_record says which
        raise
    except (KeyError, TypeError, ValueError) as err:
        raise SimulationError(f"{spec_path}: not a forced-method case record ({err!r} missing "
                              "or invalid); write it with method='forced'") from None
    axis = "xyz"[max(range(3), key=lambda i: abs(motion["direction"][i]))]
    res = analyze_forced_file(os.path.join(folder, FORCE_FILE),
                              amplitude=float(motion["amplitude_m"]),
                              frequency=float(motion["omega_rad_s"]) / (2 * math.pi),
                              section=section, density=density, direction=axis,
                              transient_periods=transient_periods)
    res.extras["run_id"] = record.get("run_id")
    return res


def iterate_wet_frequency(run: Callable[[float], ForcedResult], start_frequency: float, *,
                          rtol: float = 0.005, max_runs: int = 4) -> list[ForcedResult]:
    """Force at ``start_frequency``, then at each run's f_n until they agree within ``rtol``.

    ``run(frequency_hz)`` performs one forced run and returns its
    :class:`ForcedResult`. Returns every result, the last one at the wet
    frequency; raises :class:`SimulationError` when ``max_runs`` are used up.

    Examples
    --------
    A fluid whose added mass rises with frequency (m_a = 20 + 2 f kg/m), so f_n solves
    f = 4.5 √(30/(50 + 2f)) Hz:

    >>> from drillstring.cfd.section import Section
    >>> sec = Section(0.0635, 0.1, 30.0, 30.0 * (2 * np.pi * 4.5) ** 2)
    >>> def run(freq):
    ...     t = np.linspace(0.0, 4.0 / freq, 801)
    ...     w = 2 * np.pi * freq
    ...     force = (20 + 2 * freq) * 1e-3 * w**2 * np.sin(w * t)
    ...     return analyze_forced(t, force, amplitude=1e-3, frequency=freq, section=sec,
    ...                           density=1000.0)
    >>> runs = iterate_wet_frequency(run, 3.5, rtol=1e-3)
    >>> len(runs), round(runs[-1].f_n, 3), "off-resonance" in runs[-1].flags
    (3, 3.277, False)
    """
    if not (math.isfinite(start_frequency) and start_frequency > 0):
        raise SimulationError(f"iterate_wet_frequency: start_frequency = {start_frequency!r} Hz "
                              "must be positive")
    results: list[ForcedResult] = []
    frequency = float(start_frequency)
    for _ in range(max_runs):
        res = run(frequency)
        results.append(res)
        if abs(res.f_n / frequency - 1) <= rtol:
            return results
        frequency = res.f_n
    raise SimulationError(
        f"iterate_wet_frequency: f_n still {results[-1].f_n:.5g} Hz after {max_runs} runs "
        f"(last forced at {results[-1].frequency:.5g} Hz); raise max_runs or rtol")
