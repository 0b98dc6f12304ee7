"""One run of the paper's experiment in CFD: the pipe unit forced at its own wet frequency.

A unit run (:class:`UnitSpec`) is a small sequence of 2-D forced-oscillation cases, two per
iteration — the pipe body and the tool joint, each in its own local annulus at the unit's
uniform eccentricity (:mod:`drillstring.cfd.unit`) — written and run in sub-folders of the
run's folder::

    run007/
      unit.json            the spec, every iteration's frequency and amplitude, the result
      it1-body/ it1-joint/ plain OpenFOAM cases (drillstring.cfd.case), one per part and
      it2-body/ it2-joint/ iteration, each with its drillrsm-status.json and force history

Iteration (:func:`run_unit`):

1. force both parts at the unit's potential-flow wet frequency f₀ (inviscid eccentric added
   mass of each part, :func:`start_frequency`), at the amplitude of the paper's impulse;
2. from the measured added mass and damping per length of each part, the strip model gives
   the unit's wet f_n; force again at f_n (always a second iteration, at least 1 % away from
   the first, so that every unit has two frequencies: the slope of H(ω) the free-decay root
   needs);
3. repeat until the last forcing frequency is within :data:`RESONANCE_RTOL` of the f_n that
   the last two iterations give (and the amplitude within 5 %), at most
   :data:`MAX_ITERATIONS` iterations.

The unit's ζ and f_n are then its free-decay root (the paper's log-decrement ζ, Eq. 1–2)
from the two points nearest in frequency, continued linearly in s
(:func:`drillstring.cfd.unit.measured_coefficient`); the harmonic reading (forced at
resonance) is reported beside it.

Amplitude. The paper strikes the unit at mid-span with 100 N for one 0.03 s step
(§2.1.2). The joint (mid-span) is forced at the first peak of the unit's response to that
impulse (:func:`impulse_peak`), the body at the dissipation-weighted mean of its mode
shape times that peak (∫φ³/∫φ² over the body), both at most :data:`AMPLITUDE_GAP_FRACTION`
of their local gap. A linear fluid does not care; a yield-stress fluid and a narrow gap do
(drillstring/docs/cfd.md, "Amplitude").

A sub-case whose force is not yet periodic over the fitted window (the start-up transient
of a yield-stress fluid or of an axial flow outlasting the first period) is run again over
twice, then four times the periods (``it<i>-<part>-x2``, ``-x4``), the fit always over the
last two periods; one still not periodic then is flagged (quality gate ``not-periodic``).

Resuming. Each sub-case counts as done only by its status file; a rerun of
:func:`run_unit` reuses every finished sub-case whose case.json still matches what the
iteration asks for, so a killed run continues where it stopped.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from drillstring.cfd.case import CaseSpec, Numerics, read_record, write_case
from drillstring.cfd.section import Section
from drillstring.cfd.unit import PipeUnitModel, UnitHarmonic, measured_coefficient
from drillstring.errors import SimulationError
from rsm.errors import RsmError

#: Paper §2.1.2: "an impulse was given at the mid-span of the beam with a maximum amplitude
#: of 100 N", held for one structural time step of 0.03 s.
PAPER_IMPULSE_N = 100.0
PAPER_TIME_STEP_S = 0.03
#: Last forcing frequency within this fraction of the unit's wet f_n: "at resonance".
RESONANCE_RTOL = 0.005
#: The second iteration is at least this far (relative) from the first, for the slope.
MIN_SLOPE_STEP = 0.01
MAX_ITERATIONS = 4
#: A sub-case whose force is not periodic yet is rerun over 2, then 4 times the periods.
MAX_EXTENSIONS = 2
#: ... and accepted when the longer run's damping and added mass agree within this fraction.
EXTENSION_RTOL = 0.02
#: Forced amplitude at most this fraction of the part's local wall gap (the mesh moves with it).
AMPLITUDE_GAP_FRACTION = 0.4
UNIT_FILE = "unit.json"
PARTS = ("body", "joint")


def impulse_peak(impulse_n_s: float, duration_s: float, mass: float, omega: float,
                 zeta: float) -> float:
    """First peak (m) of an oscillator's response to a rectangular force pulse.

    Force ``impulse_n_s/duration_s`` N for ``duration_s`` s on mass ``mass`` kg with wet
    angular frequency ``omega`` rad/s and damping ratio ``zeta`` (any value ≥ 0: an
    overdamped oscillator's single peak). Exact: the difference of two step responses.

    >>> round(impulse_peak(3.0, 1e-6, 160.0, 25.0, 0.0) * 1e3, 4)   # ≈ I/(Mω), mm
    0.75
    """
    if not (mass > 0 and omega > 0 and zeta >= 0 and duration_s > 0):
        raise SimulationError(f"impulse_peak: mass={mass} kg, omega={omega} rad/s, zeta={zeta}, "
                              f"duration={duration_s} s must be positive (zeta ≥ 0)")
    disc = complex(zeta * zeta - 1.0) ** 0.5
    r1, r2 = omega * (-zeta + disc), omega * (-zeta - disc)
    static = impulse_n_s / duration_s / (mass * omega * omega)
    if abs(r1 - r2) < 1e-9 * omega:       # critical damping: the double-root limit
        r2 = r1 * (1 + 1e-7)

    def step(t: np.ndarray) -> np.ndarray:
        tt = np.clip(t, 0.0, None)
        x = 1.0 + (r2 * np.exp(r1 * tt) - r1 * np.exp(r2 * tt)) / (r1 - r2)
        return np.where(t >= 0, x.real, 0.0)

    t = duration_s + np.linspace(0.0, 4 * math.pi / omega, 4001)
    x = static * (step(t) - step(t - duration_s))
    k = int(np.argmax(np.abs(x)))
    if 0 < k < t.size - 1:                # refine the peak on a fine grid around it
        fine = np.linspace(t[k - 1], t[k + 1], 2001)
        x = static * (step(fine) - step(fine - duration_s))
    return float(np.max(np.abs(x)))


@dataclass(frozen=True)
class UnitSpec:
    """One unit run: design factors (mm, Pa, Pa·sⁿ, kg/m³, m/s), the unit, the numerics.

    ``numerics`` applies to every sub-case; its ``frequency_hz`` and ``amplitude_m`` are
    set per iteration. ``n`` is the flow-behaviour index. ``amplitude_scale`` multiplies
    the paper's impulse amplitude (1: the paper's experiment; the amplitude study varies it).
    """

    run_id: str
    d_min_mm: float
    tau_pa: float
    kappa_pa_sn: float
    rho_kg_m3: float
    v_m_s: float
    unit: PipeUnitModel = field(default_factory=PipeUnitModel)
    numerics: Numerics = field(default_factory=lambda: Numerics(mesh_level=0, periods=3.0))
    n: float = 0.7
    amplitude_scale: float = 1.0

    def __post_init__(self) -> None:
        gap = self.unit.concentric_gap_m * 1e3
        if not (math.isfinite(self.d_min_mm) and 0.0 <= self.d_min_mm <= gap + 1e-9):
            raise SimulationError(f"UnitSpec {self.run_id}: d_min_mm={self.d_min_mm} must lie in "
                                  f"[0, {gap:g}] mm (wellbore minus tool-joint radius)")
        if not (math.isfinite(self.amplitude_scale) and self.amplitude_scale > 0):
            raise SimulationError(f"UnitSpec {self.run_id}: amplitude_scale="
                                  f"{self.amplitude_scale} must be a positive number")

    @property
    def d_min_simulated_mm(self) -> float:
        """The joint's meshed gap (d_min raised to ``numerics.min_gap_mm``), mm."""
        return max(self.d_min_mm, self.numerics.min_gap_mm)

    @property
    def eccentricity_m(self) -> float:
        return self.unit.eccentricity_m(self.d_min_simulated_mm * 1e-3)

    def local_gap_m(self, part: str) -> float:
        return self.unit.local_gap_m(part, self.d_min_simulated_mm * 1e-3)

    def section(self, part: str) -> Section:
        """The 2-D section of ``part``: its radius and bore, its own steel per length, on the
        spring that gives the unit's dry frequency (the section's own f_n and ζ are a
        by-product; the unit's come from the strip model)."""
        p, unit = self.unit.part(part), self.unit
        mass = unit.steel_density_kg_m3 * p.steel_area_m2
        k = mass * (2 * math.pi * unit.dry_frequency_hz()) ** 2
        return Section(outer_radius_m=p.outer_radius_m, wellbore_radius_m=unit.wellbore_radius_m,
                       mass_per_length_kg_m=mass, stiffness_per_length_n_m2=k,
                       bore_radius_m=p.inner_radius_m)

    def case(self, part: str, iteration: int, frequency_hz: float, amplitude_m: float,
             extension: int = 0) -> CaseSpec:
        """The forced case of ``part`` in ``iteration`` at ``frequency_hz``, ``amplitude_m``;
        ``extension`` k > 0 runs 2^k times the periods (case ``it<i>-<part>-x<2^k>``)."""
        factor = 2 ** extension
        numerics = replace(self.numerics, frequency_hz=float(frequency_hz),
                           amplitude_m=float(amplitude_m), min_gap_mm=0.1,
                           periods=self.numerics.periods * factor)
        name = f"it{iteration}-{part}" + (f"-x{factor}" if extension else "")
        return CaseSpec(name, self.local_gap_m(part), self.tau_pa,
                        self.kappa_pa_sn, self.rho_kg_m3, self.v_m_s,
                        section=self.section(part), method="forced", numerics=numerics, n=self.n)

    @classmethod
    def from_record(cls, record: dict) -> UnitSpec:
        """The spec a ``unit.json`` records (:meth:`record`)."""
        from drillstring.cfd.unit import Part

        try:
            f, u = record["factors"], record["unit"]
            unit = PipeUnitModel(body=Part(**u["body"]), joint=Part(**u["joint"]),
                                 mass_kg=u["mass_kg"], youngs_modulus_pa=u["youngs_modulus_pa"],
                                 wellbore_radius_m=u["wellbore_radius_m"])
            return cls(record["run_id"], f["d_min_mm"], f["tau_pa"], f["kappa_pa_sn"],
                       f["rho_kg_m3"], f["v_m_s"], unit=unit,
                       numerics=Numerics(**record["numerics"]), n=f["n"],
                       amplitude_scale=record.get("amplitude_scale", 1.0))
        except (KeyError, TypeError) as exc:
            raise SimulationError(f"unit record of run {record.get('run_id', '?')}: {exc!r} "
                                  "missing or invalid; rewrite it (drillrsm cfd cases)") from None

    def record(self) -> dict:
        return {"run_id": self.run_id,
                "factors": {"d_min_mm": self.d_min_mm, "tau_pa": self.tau_pa,
                            "kappa_pa_sn": self.kappa_pa_sn, "rho_kg_m3": self.rho_kg_m3,
                            "v_m_s": self.v_m_s, "n": self.n},
                "d_min_simulated_mm": self.d_min_simulated_mm,
                "eccentricity_m": self.eccentricity_m,
                "local_gap_m": {p: self.local_gap_m(p) for p in PARTS},
                "unit": asdict(self.unit), "numerics": asdict(self.numerics),
                "amplitude_scale": self.amplitude_scale}


def potential_flow(spec: UnitSpec) -> UnitHarmonic:
    """The unit's harmonic reading with the inviscid eccentric added mass of each part (no
    damping): the first forcing frequency."""
    from drillstring.cfd.theory import eccentric_added_mass_coefficient

    unit, rho, e = spec.unit, spec.rho_kg_m3, spec.eccentricity_m
    fluid = {}
    for p in unit.parts:
        q = rho * p.fluid_reference_mass_kg_m * eccentric_added_mass_coefficient(
            p.outer_radius_m, unit.wellbore_radius_m, e)
        fluid[p.name] = (lambda value: lambda s: complex(value))(q)
    return unit.harmonic(fluid, rho)


def amplitudes(spec: UnitSpec, harmonic: UnitHarmonic) -> dict[str, float]:
    """Forcing amplitude of each part for the paper's impulse (module docstring), m."""
    peak = impulse_peak(PAPER_IMPULSE_N * PAPER_TIME_STEP_S, PAPER_TIME_STEP_S,
                        harmonic.total_mass, 2 * math.pi * harmonic.f_n, max(harmonic.zeta, 0.0))
    peak *= spec.amplitude_scale
    return {p: min(peak * harmonic.deflection_ratio[p],
                   AMPLITUDE_GAP_FRACTION * spec.local_gap_m(p)) for p in PARTS}


#: Numbers of a finished sub-case's record that agree within this relative tolerance are the
#: same setting (the iteration recomputes frequencies and amplitudes from measured values; a
#: rebuilt interpreter, a BLAS, a solver tolerance or a constant rounded differently moves them
#: in the 6th to 8th digit).
RECORD_RTOL = 1e-5


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float | int) and isinstance(b, float | int) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=RECORD_RTOL, abs_tol=1e-12)
    return a == b


def _matches(folder: Path, case: CaseSpec) -> bool:
    """Whether the finished sub-case in ``folder`` ran what ``case`` asks for."""
    try:
        return _same(read_record(folder), json.loads(json.dumps(case.record())))
    except SimulationError:
        return False


@dataclass
class UnitResult:
    """What a unit run measured (SI units; ζ fractions, frequencies Hz).

    ``f_n``, ``zeta`` the free-decay root (the paper's log-decrement ζ; NaN ζ when
    overdamped); ``f_n_harmonic``, ``zeta_harmonic`` the forced-at-resonance reading;
    ``modal`` the unit's modal values at f_n (φ(L/2) = 1: stiffness N/m, structural_mass kg,
    added_mass kg, damping N·s/m, weight m); ``parts`` per part its local gap (m), forcing
    amplitude (m) and per-length added mass (kg/m), damping (N·s/m²), C_m, C_v at f_n;
    ``iterations`` every forced point; ``flags`` quality warnings of the sub-cases and of
    the iteration; ``state`` done / failed; ``error`` the reason of a failure.
    """

    state: str
    f_n: float = math.nan
    zeta: float = math.nan
    f_n_harmonic: float = math.nan
    zeta_harmonic: float = math.nan
    modal: dict = field(default_factory=dict)
    parts: dict = field(default_factory=dict)
    iterations: list = field(default_factory=list)
    flags: list = field(default_factory=list)
    error: str = ""
    wall_s: float = 0.0

    def as_dict(self) -> dict:
        return asdict(self)


def _measure(spec: UnitSpec, done: list[dict]):
    """q(s) per part from the done iterations, and the unit's harmonic reading at f_n."""
    points = {p: [(it["frequency_hz"], it["parts"][p]["added_mass"], it["parts"][p]["damping"])
                  for it in done] for p in PARTS}
    fluid = {p: measured_coefficient(points[p]) for p in PARTS}
    return fluid, spec.unit.harmonic(fluid, spec.rho_kg_m3)


def _same_coefficients(a, b, section: Section, rho: float) -> bool:
    """Two runs' coefficients agree within 2 % (damping of the damping, added mass of the
    section's whole moving mass: an added mass small beside the structure moves f_n little)."""
    moving = section.moving_mass_per_length(rho) + abs(b.added_mass)
    return (abs(a.damping - b.damping) <= EXTENSION_RTOL * abs(b.damping)
            and abs(a.added_mass - b.added_mass) <= EXTENSION_RTOL * moving)


def _run_part(folder: Path, spec: UnitSpec, part: str, iteration: int, frequency: float,
              amplitude: float, run_case: Callable, timeout_s: float | None) -> dict:
    """Run (or reuse) the part's case of this iteration and analyse its last two periods.

    A force that is not yet periodic (the start-up transient of a yield-stress fluid, or of
    an axial flow, outlasts the first period) is run again over twice, then four times the
    periods (:data:`MAX_EXTENSIONS`); the fit always takes the last two. It is accepted when
    its two halves agree (``forced``'s periodicity test) or when the run twice as long gives
    the same coefficients (:func:`_same_coefficients`).
    """
    from drillstring.cfd.forced import analyze_forced_case
    from drillstring.cfd.runner import read_status

    wall, previous = 0.0, None
    for extension in range(MAX_EXTENSIONS + 1):
        case = spec.case(part, iteration, frequency, amplitude, extension)
        sub = folder / case.run_id
        status = read_status(sub) if sub.exists() else None
        if not (status and status.get("state") == "done" and _matches(sub, case)):
            write_case(case, sub, force=True)
            run_case(sub, timeout_s=timeout_s)
            status = read_status(sub) or {}
        wall += float(status.get("wall_time_s") or 0.0)
        if status.get("state") != "done":
            raise SimulationError(f"{case.run_id}: {status.get('reason') or 'not run'}")
        res = analyze_forced_case(sub, transient_periods=case.numerics.periods - 2.0)
        if "not-periodic" not in res.flags:
            break
        if previous is not None and _same_coefficients(previous, res, case.section,
                                                       spec.rho_kg_m3):
            res.flags.remove("not-periodic")   # twice as long, the same answer: converged
            break
        previous = res
    return {"case": case.run_id, "amplitude_m": amplitude, "added_mass": res.added_mass,
            "damping": res.damping, "c_m": res.c_m, "c_v": res.c_v, "residual": res.residual,
            "lift_ratio": res.lift_ratio, "wall_s": wall,
            "flags": [f for f in res.flags if f != "off-resonance"]}


def write_unit(spec: UnitSpec, folder: str | os.PathLike, *, force: bool = False) -> Path:
    """Write the unit run's folder with its ``unit.json`` (the spec; no result yet)."""
    from rsm.fileio import write_text_atomic

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    write_text_atomic(folder / UNIT_FILE, json.dumps(spec.record(), indent=2) + "\n",
                      force=force)
    return folder


def run_unit(folder: str | os.PathLike, spec: UnitSpec | None = None, *,
             run_case: Callable | None = None, timeout_s: float | None = None) -> UnitResult:
    """Run (or resume) the unit's iteration in ``folder``; write and return its result.

    ``spec`` defaults to the one the folder's ``unit.json`` records (:func:`write_unit`).
    The result goes to ``unit.json`` and the outcome to ``drillrsm-status.json`` (done or
    failed, the reason, the solver time of all sub-cases), as for a single case, so a
    campaign tracks unit runs like cases.
    """
    from datetime import UTC, datetime

    from drillstring.cfd.runner import STATUS_FILE, read_status
    from drillstring.cfd.runner import run_case as default_run
    from drillstring.locking import this_process
    from rsm.fileio import write_text_atomic

    run_case = run_case or default_run
    folder = Path(folder)
    if spec is None:
        record = read_unit(folder)
        if not record:
            raise SimulationError(f"{folder / UNIT_FILE}: missing; write the unit run first "
                                  "(drillstring.cfd.resonance.write_unit)")
        spec = UnitSpec.from_record(record)
    folder.mkdir(parents=True, exist_ok=True)
    started = datetime.now(UTC).isoformat(timespec="seconds")
    write_text_atomic(folder / STATUS_FILE, json.dumps(
        {"state": "running", "started_utc": started, "process": this_process()}, indent=2)
        + "\n", force=True)
    result = UnitResult(state="failed")
    done: list[dict] = []
    start = potential_flow(spec)
    frequency, amp = start.f_n, amplitudes(spec, start)
    try:
        for iteration in range(1, MAX_ITERATIONS + 1):
            parts = {p: _run_part(folder, spec, p, iteration, frequency, amp[p], run_case,
                                  timeout_s) for p in PARTS}
            done.append({"iteration": iteration, "frequency_hz": frequency, "parts": parts,
                         "wall_s": sum(x["wall_s"] for x in parts.values())})
            result.wall_s = sum(it["wall_s"] for it in done)
            _, harmonic = _measure(spec, done[-2:])
            new_amp = amplitudes(spec, harmonic)
            close = abs(frequency / harmonic.f_n - 1) <= RESONANCE_RTOL and all(
                abs(new_amp[p] / amp[p] - 1) <= 0.05 for p in PARTS)
            if iteration >= 2 and close:
                break
            step = harmonic.f_n / frequency - 1
            if iteration == 1 and abs(step) < MIN_SLOPE_STEP:
                step = math.copysign(MIN_SLOPE_STEP, step or -1.0)
            frequency, amp = frequency * (1 + step), new_amp
        else:
            result.flags.append("not-at-resonance")
        if _slope_partner(done, done[-1]) is None:
            # the resonance point's amplitude differs from every other point's (an amplitude-
            # dependent fluid): one more at the same amplitude, 1 % lower, for the slope in ω
            iteration = len(done) + 1
            frequency = done[-1]["frequency_hz"] * (1 - MIN_SLOPE_STEP)
            last_amp = {p: done[-1]["parts"][p]["amplitude_m"] for p in PARTS}
            parts = {p: _run_part(folder, spec, p, iteration, frequency, last_amp[p], run_case,
                                  timeout_s) for p in PARTS}
            done.append({"iteration": iteration, "frequency_hz": frequency, "parts": parts,
                         "wall_s": sum(x["wall_s"] for x in parts.values()), "slope": True})
            result.wall_s = sum(it["wall_s"] for it in done)
        result = _finish(spec, done, result)
    except (SimulationError, RsmError) as exc:   # one bad run: its record says why
        result.state, result.error = "failed", str(exc)
        result.iterations = done
    except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        result.state, result.error = "failed", f"analysis failed: {type(exc).__name__}: {exc}"
        result.iterations = done
    record = {**spec.record(), "result": result.as_dict()}
    write_text_atomic(folder / UNIT_FILE, json.dumps(record, indent=2, default=float) + "\n",
                      force=True)
    versions = sorted({str((read_status(sub) or {}).get("openfoam_version"))
                       for sub in folder.glob("it*-*") if (sub / STATUS_FILE).is_file()})
    outcome = {"state": result.state, "reason": result.error or None,
               "wall_time_s": round(result.wall_s, 3),
               "openfoam_version": ", ".join(v for v in versions if v != "None") or "unknown",
               "n_cells": None, "end_time_s": None, "log_tail": "", "started_utc": started,
               "sub_cases": sorted(sub.name for sub in folder.glob("it*-*"))}
    write_text_atomic(folder / STATUS_FILE, json.dumps(outcome, indent=2) + "\n", force=True)
    return result


def _slope_partner(done: list[dict], point: dict) -> dict | None:
    """The other iteration nearest in frequency whose amplitudes are those of ``point``
    (within 2 %): the pair whose difference is the fluid's frequency dependence alone."""
    same = [it for it in done if it is not point and all(
        abs(it["parts"][p]["amplitude_m"] / point["parts"][p]["amplitude_m"] - 1) <= 0.02
        for p in PARTS)]
    return min(same, key=lambda it: abs(it["frequency_hz"] - point["frequency_hz"]),
               default=None)


def used_iterations(done: list[dict]) -> list[dict]:
    """The iterations a unit's readings come from: the last one at resonance, and its
    same-amplitude partner for the frequency slope (when there is one)."""
    resonant = [it for it in done if not it.get("slope")][-1]
    partner = _slope_partner(done, resonant)
    return [resonant] + ([partner] if partner is not None else [])


def _finish(spec: UnitSpec, done: list[dict], result: UnitResult) -> UnitResult:
    """The unit's readings from the iteration at its f_n and its same-amplitude partner."""
    nearest = used_iterations(done)
    fluid, harmonic = _measure(spec, nearest)
    root = spec.unit.decay_root(fluid, spec.rho_kg_m3)
    last = nearest[0]
    parts = {}
    for p in PARTS:
        ref = spec.rho_kg_m3 * spec.unit.part(p).fluid_reference_mass_kg_m
        m_a, c = harmonic.added_mass_per_length[p], harmonic.damping_per_length[p]
        parts[p] = {"local_gap_m": spec.local_gap_m(p), "amplitude_m": last["parts"][p][
            "amplitude_m"], "added_mass": m_a, "damping": c, "c_m": m_a / ref,
            "c_v": c / (ref * 2 * math.pi * harmonic.f_n), "weight_m": harmonic.weights[p]}
        for it in done:
            result.flags += [f"{p}:{f}" for f in it["parts"][p]["flags"]]
    flags = list(dict.fromkeys(result.flags))
    if abs(last["frequency_hz"] / harmonic.f_n - 1) > RESONANCE_RTOL:
        flags.append("not-at-resonance")
    if not math.isfinite(root.zeta):
        flags.append("overdamped")
    return replace(result, state="done", f_n=root.f_n, zeta=root.zeta,
                   f_n_harmonic=harmonic.f_n, zeta_harmonic=harmonic.zeta,
                   modal={"stiffness": harmonic.stiffness,
                          "structural_mass": harmonic.structural_mass,
                          "added_mass": harmonic.added_mass, "damping": harmonic.damping,
                          "weight": sum(harmonic.weights.values())},
                   parts=parts, iterations=done, flags=list(dict.fromkeys(flags)))


def read_unit(folder: str | os.PathLike) -> dict:
    """The ``unit.json`` of a unit run's folder ({} when it has not finished)."""
    path = Path(folder) / UNIT_FILE
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def reanalyse(folder: str | os.PathLike) -> dict:
    """A finished unit run's result recomputed from its sub-cases' force histories.

    The parts of the iterations the readings use (:func:`used_iterations`) are analysed
    again (:func:`drillstring.cfd.forced.analyze_forced_case`, the last two periods; the
    other iterations only steered the search and keep their recorded values) and the unit's
    readings formed as :func:`run_unit` forms them, so the responses follow the current
    analysis, not the one the run happened to use. Returns the ``unit.json`` result as a dict
    (``{}`` when the run has not ended; a failed run's record as it is).
    """
    from drillstring.cfd.forced import analyze_forced_case

    folder = Path(folder)
    record = read_unit(folder)
    result = record.get("result")
    if not result or result.get("state") != "done":
        return result or {}
    spec = UnitSpec.from_record(record)
    done = []
    try:
        used = {it["iteration"] for it in used_iterations(result["iterations"])}
        for it in result["iterations"]:
            if it["iteration"] not in used:
                done.append(it)
                continue
            parts = {}
            for p, old in it["parts"].items():
                case = folder / old["case"]
                periods = read_record(case)["numerics"]["periods"]
                res = analyze_forced_case(case, transient_periods=periods - 2.0)
                flags = [f for f in res.flags if f != "off-resonance"]
                if "not-periodic" in flags and "not-periodic" not in old["flags"]:
                    flags.remove("not-periodic")   # accepted: the longer run agreed (_run_part)
                parts[p] = {**old, "added_mass": res.added_mass, "damping": res.damping,
                            "c_m": res.c_m, "c_v": res.c_v, "residual": res.residual,
                            "lift_ratio": res.lift_ratio, "flags": flags}
            done.append({**it, "parts": parts})
        fresh = UnitResult(state="failed", wall_s=float(result.get("wall_s") or 0.0),
                           flags=[f for f in result.get("flags", ()) if f == "not-at-resonance"])
        return _finish(spec, done, fresh).as_dict()
    except (SimulationError, RsmError, ArithmeticError, ValueError,
            np.linalg.LinAlgError) as exc:
        return {**result, "state": "failed", "error": f"re-analysis failed: {exc}"}
