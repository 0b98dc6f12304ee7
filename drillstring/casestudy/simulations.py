"""Stage 6 of the case study: the reference string with fixed vs model damping, per speed.

Two cases per rotary speed, everything else as in the reference 20-sim model
(22 elements, the 10 kN·0.1 s pulse on element 10, the 100 kg unbalance on
element 11; spec drillstring-reference-model.md §7):

* ``fixed`` — the paper's "FixedDamping" file: lateral R = 10,000 N·s/m, no
  buoyancy, no drag;
* ``model`` — the paper's "DampingModel" file with OUR refitted ζ model
  (zeta_model.json, d_min in mm), the published drag model Eq. 7 (d_min in mm)
  and buoyancy U = V·ρ·g. Every model input is converted to the unit the model
  declares (``models.model_units = "declared"``), unlike the 20-sim file, which
  feeds d_min in metres.

The drilling fluid is held at the centre of the case-study box (τ 5 Pa,
κ 1 Pa·s^n, ρ 1150 kg/m³, v 0.75 m/s) instead of the file's random inputs: the
file's ρ wanders down to 0 kg/m³, outside the box the model was fitted on, and
constant inputs make the two cases differ by the damping/drag model alone.
Eq. 7 has a pole (reference model §Drag); its force is capped at one element's weight.
Metrics (per run, after the start-up :data:`TRANSIENT_S`) are those of
:meth:`drillstring.SimulationResult.metrics`: bending-moment std and
peak-to-peak per joint, wellbore contact onsets/duration/impulse, hook load
(apparent weight, Fig. 20) and WOB mean and std, plus the mean lateral damper
R and gap d_min the run saw (:func:`fluid_model_means`), and the largest
lateral end-point displacement against the wellbore clearance
(:func:`end_displacement_max`, :func:`clearance_m`), which shows how far a run
without contact stayed from the wall.

Contact: the fixed case has no fluid inputs, so its wellbore contact does not
depend on the fluid setting; over 20 s it stays at most 34.5 mm from the axis
at 50 rpm and 53.2 mm at 95.5 rpm against the 55.55 mm clearance, and first
touches between 110 and 120 rpm. The model case with the reference's own
random inputs (``fluid.kind = "noise"``, ρ 0–1500 kg/m³, outside the fitted
box) reaches 41.9 mm at 50 rpm (no contact either). So no honest fluid
setting makes the paper's "around 50 rpm" contact comparison testable on this
string; the default speeds add 120 rpm, where the fixed case touches, to judge
the paper's other wording, "exaggerated at higher rotational speeds"
(:mod:`drillstring.casestudy.findings`).

Examples
--------
>>> case_overrides(50.0, 3.0)["rpm"]
50.0
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from drillstring.errors import SimulationError
from drillstring.result import STARTUP_S
from rsm.errors import RsmError

#: Fixed lateral damping of the paper's FixedDamping file, N·s/m (reference model §Cases).
FIXED_DAMPING_NS_M = 1.0e4
#: Fluid held at the centre of the case-study box (actual units: Pa, Pa·s^n, kg/m³, m/s).
FLUID = {"tau": 5.0, "kappa": 1.0, "rho": 1150.0, "v": 0.75}
#: Cap on |F_a| per element (N): the element weight 196.8 kg · 9.8066 m/s².
DRAG_GUARD_N = 196.8 * 9.8066
#: Start-up left out of the metrics, s: the simulator's one value, also the sweeps'.
TRANSIENT_S = STARTUP_S
CASES = ("fixed", "model")
#: Relative tolerances tried in turn. The simulator's default 1e-5 can collapse its step at
#: the pulse edge for some smooth damping models; a tighter tolerance gets past it.
RTOLS = (1e-5, 1e-6)


def case_overrides(rpm: float, t_end: float) -> dict:
    """Overrides shared by both cases: speed, simulated time, constant fluid, unit handling."""
    return {"rpm": float(rpm), "t_end": float(t_end), "fluid.kind": "constant", **FLUID,
            "models.model_units": "declared", "models.drag_guard": DRAG_GUARD_N}


def case_config(case: str, model_path: str | Path, rpm: float, t_end: float):
    """The :class:`drillstring.StringConfig` of one case at one speed."""
    from drillstring import presets
    from drillstring.config import apply_overrides
    from rsm.datasets import path as dataset_path

    if case == "fixed":
        base = presets.reference_2022(damping=FIXED_DAMPING_NS_M, drag=None, buoyancy=False)
    else:
        base = presets.reference_2022(damping=str(model_path),
                                      drag=str(dataset_path("models/drag_eq7")), buoyancy=True)
    return apply_overrides(base, case_overrides(rpm, t_end))


def result_path(folder: str | Path, case: str, rpm: float) -> Path:
    """``simulations/<case>_rpm<rpm>.parquet``."""
    return Path(folder) / f"{case}_rpm{rpm:g}.parquet"


def fluid_model_means(result) -> dict[str, float]:
    """Mean lateral damper R (N·s/m) and gap d_min (mm) over elements and time after start-up.

    They show what the damping model actually did in the run (fixed: R = 10,000 N·s/m).
    """
    late = result.signals[result.t >= TRANSIENT_S]
    damping = [c for c in late.columns if c.startswith("damping_e")]
    gaps = [c for c in late.columns if c.startswith("dmin_e")]
    return {"lateral_damping_mean": float(late[damping].to_numpy().mean()),
            "dmin_mean_mm": 1e3 * float(late[gaps].to_numpy().mean())}


def clearance_m(config) -> float:
    """Radial clearance c_w (m) at which an end point touches the wellbore (ref. model §Contact)."""
    g = config.geometry
    pipe = g.unit.outer_radius_m if config.contact.clearance == "upset" \
        else g.unit.body.outer_radius_m
    return g.wellbore.radius_m - pipe


def end_displacement_max(result, half_length: float) -> float:
    """Largest lateral distance (m) of any element end point from the wellbore axis after start-up.

    The contact law's δ = |s_P| in x–y with s_P = X_G + (A − I)·r_P and
    r_P = (0, 0, ∓L/2) (reference model §Contact; drillstring.kernel.element): from the Cardan
    angles φ, θ, the lateral part of (A − I)·r_P is z·(sin θ, −sin φ·cos θ).
    A run touches the wellbore exactly where this reaches :func:`clearance_m`.
    """
    import numpy as np

    late = result.signals[result.t >= TRANSIENT_S]
    n = sum(1 for c in late.columns if c.startswith("position_e") and c.endswith("_x"))
    largest = 0.0
    for e in range(1, n + 1):
        phi, theta = late[f"angle_e{e}_x"].to_numpy(), late[f"angle_e{e}_y"].to_numpy()
        x, y = late[f"position_e{e}_x"].to_numpy(), late[f"position_e{e}_y"].to_numpy()
        for z in (-half_length, half_length):
            delta = np.hypot(x + z * np.sin(theta), y - z * np.sin(phi) * np.cos(theta))
            largest = max(largest, float(delta.max()))
    return largest


def _simulate_with_fallback(config):
    """Simulate at :data:`RTOLS` in turn: a step-size collapse is retried at a tighter rtol.

    Returns the result, the rtol and the simulator's warnings of the run that was kept (they
    go to metrics.csv and into the report beside the finding they touch, not to the console).
    """
    import warnings

    from drillstring import simulate

    for k, rtol in enumerate(RTOLS):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                result = simulate(config, rtol=rtol)
            except SimulationError:
                if k == len(RTOLS) - 1:
                    raise
                continue
        return result, rtol, list(dict.fromkeys(str(w.message) for w in caught))
    raise AssertionError("unreachable")  # pragma: no cover


def outside_data(result, model_path: str | Path) -> str:
    """Where the run's damping-model inputs left the model's data (its factors' ranges).

    The fluid inputs are constant (:data:`FLUID`, inside the box); d_min changes with the
    string's lateral motion (signals ``dmin_e<k>``, m). Returns "" when every input stayed
    inside, else the first excursion: element, time, value and the range.
    """
    import numpy as np

    from rsm.model import ResponseModel

    factor = next((f for f in ResponseModel.load(model_path).factors if f.name == "dmin"), None)
    late = result.signals[result.t >= TRANSIENT_S]
    columns = [c for c in late.columns if c.startswith("dmin_e") and c[6:].isdigit()]
    if factor is None or not columns:
        return ""
    scale = 1e3 if factor.unit in ("mm",) else 1.0
    values = late[columns].to_numpy() * scale
    bad = (values < factor.low - 1e-9) | (values > factor.high + 1e-9)
    if not bad.any():
        return ""
    k, j = np.argwhere(bad)[0]
    t = float(result.t[result.t >= TRANSIENT_S][k])
    beyond = np.maximum(factor.low - values, values - factor.high).max()
    return (f"d_min left the model's data ({factor.low:g}–{factor.high:g} {factor.unit}) in "
            f"{int(bad.any(axis=0).sum())} element(s), first element {columns[j][6:]} at "
            f"t = {t:.4g} s (d_min = {values[k, j]:.4g} {factor.unit}), at most "
            f"{beyond:.3g} {factor.unit} beyond it, {int(bad.sum())} samples in all (the file's "
            "signed d_min, reference model Quirk 3, exceeds the concentric gap when the string "
            "moves towards −x)")


def run_simulations(
    model_path: str | Path,
    folder: str | Path,
    rpm: Sequence[float],
    t_end: float,
    force: bool = False,
    progress: bool = False,
) -> pd.DataFrame:
    """Simulate both cases at every speed; save each result; return one metrics row per run."""
    from tqdm import tqdm

    rows = []
    jobs = [(case, r) for r in rpm for case in CASES]
    for case, r in tqdm(jobs, desc="simulations", unit="run", disable=not progress):
        out = result_path(folder, case, r)
        if out.exists() and not force:
            raise RsmError(f"{out} exists; pass --force to overwrite it")
        row = {"case": case, "rpm": float(r), "t_end_s": float(t_end), "file": out.name}
        config = case_config(case, model_path, r, t_end)
        try:
            result, row["rtol"], caught = _simulate_with_fallback(config)
        except SimulationError as exc:
            # A batch keeps going past a bad run: the row records why it has no metrics.
            rows.append({**row, "error": str(exc)})
            continue
        result.save(out, force=force)
        reach = end_displacement_max(result, config.geometry.unit.length_m / 2)
        row["warnings"] = " | ".join(caught)
        row["outside_data"] = outside_data(result, model_path) if case == "model" else ""
        rows.append({**row, "error": "", **result.metrics(after=TRANSIENT_S),
                     **fluid_model_means(result), "end_displacement_max_mm": 1e3 * reach,
                     "clearance_mm": 1e3 * clearance_m(config)})
    return pd.DataFrame(rows)
