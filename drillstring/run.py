"""The Python entry point: ``simulate(config)`` → :class:`~drillstring.SimulationResult`.

Examples
--------
>>> from drillstring import presets
>>> cfg = presets.reference_2022(damping=10000.0, drag=None, buoyancy=False)
>>> res = simulate(cfg, t_end=0.05, output_rate=200)
>>> round(float(res["top_speed"][0]), 4)   # reference model §Checks 2: ω₁(0⁺) = 5000/499 rad/s
10.02
>>> res.frame(["hook_load"]).shape
(11, 2)
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pandas as pd

from drillstring.build import build_model
from drillstring.errors import AccuracyWarning, ModelRangeWarning, SimulationError
from drillstring.integrate import integrate
from drillstring.kernel.rosw import signals_at
from drillstring.layout import CONTACT_TOTAL_NAMES, R_COUNT
from drillstring.result import SimulationResult
from rsm.limits import check_size
from rsm.progress import status_line

#: Wall-contact onsets per simulated second (after the first second) above which a run of the
#: fast scheme warns (:class:`~drillstring.errors.AccuracyWarning`). Over 30 s, metrics
#: after 5 s: within 2 % of the reference at 0.14 onsets/s (DM, random inputs), 10.6 % and
#: 20.7 % off at 4/s and 11/s (FD and DM at 120 rpm; 2.7 % at h = 2 ms).
FAST_CONTACT_RATE = 0.5
#: The fluid-model gaps d_min (m) the damping model saw, element by element.
_GAP = re.compile(r"dmin_e\d+(_y)?")


def simulate(config, t_end: float | None = None, method: str = "auto", rtol: float = 1e-5,
             progress: bool = False, atol: float | None = None,
             output_rate: float | None = None, h: float | None = None,
             y0: np.ndarray | None = None) -> SimulationResult:
    """Run ``config`` (a :class:`~drillstring.StringConfig`) from rest to ``t_end`` s.

    ``t_end``/``output_rate`` default to the config's; ``method`` is one of
    :data:`drillstring.integrate.METHODS` (``"auto"`` = the error-controlled
    Rosenbrock-W reference); ``h`` is the fixed step (s) of ``"rosw-fixed"``;
    ``y0`` an initial state (default: the file's all-zero state). A blow-up
    raises :class:`SimulationError` naming time, element and quantity, with
    the result up to that point in ``exc.partial``. An output larger than the
    memory limit (:mod:`rsm.limits`) is refused before integrating; a fluid model fed
    an input outside its factor box (naming the element, time and factor) and a damping
    model whose polynomial leaves its transform's range are reported as a
    :class:`~drillstring.errors.ModelRangeWarning`.
    """
    t_end = float(config.t_end if t_end is None else t_end)
    rate = float(config.output_rate if output_rate is None else output_rate)
    # a first run after installing compiles the kernel (numba, cached beside the sources):
    # a minute or more in which only these status lines move
    with status_line("simulate: building the model (a first run compiles the kernel)",
                     on=progress):
        km = build_model(config, t_end)
    _check_output_size(km, t_end, rate)
    sol = integrate(km, t_end, method=method, rtol=rtol, atol=atol, output_rate=rate,
                    progress=progress, y0=y0, h=h)
    return result_of(config, km, sol, t_end, rtol, method, progress)


def result_of(config, km, sol, t_end: float, rtol: float, method: str,
              progress: bool = False) -> SimulationResult:
    """The :class:`SimulationResult` of an integrator's :class:`~drillstring.integrate.Solution`.

    Signals from the states, the contact totals (the integrator's, else from the samples),
    the range and accuracy warnings, and a :class:`SimulationError` with the partial result
    if the run stopped early. :func:`simulate` ends with it; a peer integrator outside the
    package (``bench/cvode_peer.py``) builds its result the same way. ``progress`` shows a
    status line while the signals are computed.
    """
    sig = np.zeros((sol.t.size, len(km.signal_names)))
    # contact totals per output interval: from the integrator's steps where it kept them,
    # else from the samples
    sampled = sol.contacts is None
    data = km.data(n_out=sol.t.size if sampled else 0, signals=True)
    with status_line("simulate: computing the signals (a first run compiles them)",
                     on=progress):
        signals_at(sol.t, np.ascontiguousarray(sol.y), km.model, data, sig)
    signals = pd.DataFrame(sig, columns=list(km.signal_names), copy=False)
    signals[list(CONTACT_TOTAL_NAMES)] = data.contacts if sampled else sol.contacts
    result = SimulationResult(
        t=sol.t, signals=signals,
        states=sol.y, state_names=km.state_names, stats={**sol.stats, "t_end": t_end, "rtol": rtol},
        config=config.to_dict())
    if method == "rosw-fixed":
        _warn_if_contact_rich(result, t_end)
    _warn_outside_data(result, km, data.ranges)
    if config.models.damping in ("model", "coefficient"):
        _warn_if_damper_negative(result)
    if config.models.damping == "model":
        _warn_if_outside_transform(result, km)
    if sol.message is not None:
        raise SimulationError(f"simulation stopped: {sol.message}; the result up to "
                              f"t = {sol.t[-1] if sol.t.size else 0:.6g} s is in exc.partial. "
                              "Try a smaller rtol, a drag guard or other inputs.",
                              partial=result)
    return result


def _check_output_size(km, t_end: float, rate: float) -> None:
    """Refuse an output that cannot fit in memory before integrating (:mod:`rsm.limits`)."""
    if not (math.isfinite(t_end) and math.isfinite(rate)):
        return  # integrate() names the bad value
    samples = math.floor(t_end * rate + 1e-9) + 1
    # states and signals per sample, each held twice on the way to the result frame
    per_sample = 2 * 8 * (len(km.state_names) + len(km.signal_names) + len(CONTACT_TOTAL_NAMES))
    check_size(f"the output of t_end = {t_end:g} s at output_rate = {rate:g} Hz "
               f"({samples:.3g} samples)", samples * per_sample, error=SimulationError)


def _warn_outside_data(result: SimulationResult, km, ranges: np.ndarray) -> None:
    """Warn, per model and factor, where the saved samples fed a model an input outside its
    factor box (the data it was fitted to), naming the element, the first time and value.

    An overdamped section (ζ above 100 %) inside a model's box is physics and is simulated
    as it is; only extrapolation is reported.
    """
    from drillstring.fluid import factor_slots, quantity, unit_scale
    from drillstring.layout import ROLES

    for role, model, hits in zip(ROLES, km.fluid_models, ranges):
        if model is None or not hits[:, R_COUNT].any():
            continue
        _, _, columns = factor_slots(model, role)
        for factor, slot in zip(model.factors, columns):
            count, t, element, value = hits[slot]
            if count == 0:
                continue
            # the kernel feeds a model SI values (shown in the factor's own unit), a law
            # its declared units
            if not getattr(model, "law", False):
                value *= unit_scale(quantity(factor.name), factor.unit, factor.name)
            field = "damping_model" if role == "damping" else \
                "drag_model" if role == "drag" else role
            warnings.warn(ModelRangeWarning(
                f"models.{field} ({model.response}) is fed {factor.name} = {value:.6g} "
                f"{factor.unit}, outside its data's range [{factor.low:g}, {factor.high:g}] "
                f"{factor.unit}, first at element {int(element) + 1}, t = {t:.6g} s "
                f"({int(count)} element samples); the model is extrapolated there"),
                stacklevel=4)


#: The lateral damper signals R (N·s/m) of every element and direction.
_DAMPER = re.compile(r"damping_e\d+(_y)?")


def _warn_if_damper_negative(result: SimulationResult) -> None:
    """Warn where a damping model's R is negative or not finite: an energy source, so the
    results are not physical (whatever the model's data say). A ζ above 100 % is not warned
    of: an overdamped element is what a CFD campaign measures next to the wall, and a model
    fed inputs outside its data is reported by the range check (:func:`_warn_outside_data`).
    """
    columns = [c for c in result.signals.columns if _DAMPER.fullmatch(c)]
    r = result.signals[columns].to_numpy()
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(r) | (r < 0.0)
    if bad.any():
        k, j = np.argwhere(bad)[0]
        warnings.warn(ModelRangeWarning(
            f"the damping model gives R = {r[k, j]:.4g} N·s/m in {columns[j]} at t = "
            f"{result.t[k]:.6g} s ({int(bad.sum())} samples); a negative or non-finite damper "
            "is an energy source, so these results are not physical (models.damping_floor "
            "bounds R from below)"), stacklevel=4)


def _warn_if_outside_transform(result: SimulationResult, km) -> None:
    """Warn where the damping model's polynomial η leaves its transform's range.

    η < 0 under ``sqrt`` is squared into a positive ζ by the back-transform; the kernel
    cannot see that, so η is re-evaluated here from the saved inputs (τ, κ, ρ, v and each
    element's d_min in both directions), with the kernel's own model arrays (the model as
    the builder resolved it, once).
    """
    from drillstring.layout import M_REDUCED, M_SCALE, MODEL_INPUTS
    from rsm.model import first_outside_transform, outside_transform
    from rsm.terms import model_matrix

    model = km.damping_model
    if model is None:
        return  # a law returns its quantity directly: no transform, no range to leave
    if not outside_transform(np.array([-1.0]), model.transform)[0].any():
        return  # a transform without a restricted range (none, ln, log10)
    m = km.model
    exps, coefs, mpar = m.damping_exps, m.damping_coefs, m.damping_mpar
    if mpar[M_REDUCED] == 0.0:
        return  # its inputs are not all saved signals (the range check covers its factors)
    sig = result.signals
    fluid = [sig[q].to_numpy() * mpar[M_SCALE + MODEL_INPUTS.index(q)]
             for q in MODEL_INPUTS[1:]]
    terms = [tuple(int(e) for e in row) for row in exps]
    for column in (c for c in sig.columns if _GAP.fullmatch(c)):
        x = np.column_stack([sig[column].to_numpy() * mpar[M_SCALE], *fluid])
        hit = first_outside_transform(model_matrix(x, terms) @ coefs, model.transform)
        if hit is not None:
            k, count, need = hit
            warnings.warn(ModelRangeWarning(
                f"the damping model's polynomial leaves the range of its transform "
                f"{model.transform.label(model.response)} ({need}) for the gap {column} at "
                f"t = {result.t[k]:.6g} s ({count} samples); the back-transform turns that "
                "into a ζ no data support"), stacklevel=4)
            return


def _warn_if_contact_rich(result: SimulationResult, t_end: float) -> None:
    late = result.t > 1.0
    if t_end <= 2.0 or not late.any():
        return
    rate = float(result.signals.loc[late, "contact_onsets"].sum()) / (result.t[-1] - 1.0)
    if rate > FAST_CONTACT_RATE:
        warnings.warn(AccuracyWarning(
            f"the fast scheme (method='rosw-fixed') saw {rate:.2g} wall-contact onsets per "
            f"simulated second after 1 s; it is validated within 2 % of the error-controlled "
            f"reference only for runs with few contacts (up to {FAST_CONTACT_RATE:g}/s; 10-21 % "
            "off at 4-11/s). Use method='rosw' (the default) for contact-rich runs, or a "
            "smaller h."), stacklevel=4)
