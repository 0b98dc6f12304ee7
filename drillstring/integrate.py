"""Stiff integrators for the drill-string kernel.

Methods (``method=``):

* ``"rosw"`` (``"auto"``): compiled, error-controlled Rosenbrock-W method
  ROS34PW2 (Rang & Angermann 2005; 4 stages, order 3, embedded order 2,
  L-stable, stiffly accurate). A W-method keeps its order with any
  approximation of the Jacobian, so the band Jacobian (coloured differences,
  :mod:`drillstring.kernel.banded`) and its LU factors are reused over many
  steps and step-size changes (the W matrix built with h_W stands for
  T = (h_W/h)·J), refactored when h/h_W leaves [0.8, 1.25] and recomputed after
  two rejections in a row or every ``jac_every`` steps. The string spins at
  ~10 rad/s, which turns a frozen Jacobian stale within a few steps; since
  the model is (nearly) symmetric under rotations about the well axis, the
  frozen J is carried along as T = S·J·Sᵀ, S rotating the lateral inertial
  pairs by the top angle turned since J was formed (:func:`rotation_pairs`),
  so W⁻¹ = S·W_J⁻¹·Sᵀ costs no refactorization. This cut rejections from
  ~35 % to ~3 % of the steps. Error norm: RMS of
  err/(atol + rtol·max(|y_n|, |y_n+1|)), as in 20-sim and scipy. Dense
  output by cubic Hermite interpolation; steps land on the breakpoints
  (pulse edges, end of the set-point ramp). ∂f/∂t is not used (W-method).
* ``"rosw-fixed"``: the same stepper at a fixed step ``h`` (default 4 ms)
  without error control, the fast scheme. It steps at h/4 over the start-up
  and the force pulse (:func:`fine_windows`), redoes a step in
  :data:`FAST_EVENT_SUBSTEPS` parts when a contact opens or closes within it,
  and refreshes the Jacobian every :data:`FAST_JAC_EVERY` steps and whenever
  the set of end points in contact changes. Measured against the reference
  over 30 s (metrics after 5 s; worst of the hook-load, WOB, bending-moment and
  contact statistics; bench/simulate.py and
  tests/drillstring/integrate/test_simulator_cases.py): 4 ms stays within 0.17 % (DM,
  constant fluid), 0.14 % (FD) and 1.05 % (DM with the seeded random inputs,
  which has contacts after 5 s); 5 ms within 0.53 %, 0.67 % and 1.73 %. The
  default stays 4 ms for the margin. Without the start-up windows 4 ms missed
  the DM wob_std by 1.7 % (the pulse's contacts land ~2 ms early and set the
  slow lateral creep that dominates it). Cheaper W-methods with the same
  Jacobian treatment are far off: ROS2 (2 stages, L-stable) at 2 ms misses
  wob_std by +1500 %, ROS3PRw (3 stages, R(∞) = −0.73) at 3 ms by −20 %.
  Every step accumulates the contact totals of its output interval (exact for
  a penetration linear over the step), so the contact metrics do not depend
  on the output rate. Validity: also within 0.3 % at 30 and 60 rpm (DM and
  FD), but with frequent wall contact (120 rpm, 4–11 onsets per second after
  the start-up) 10.6 % (FD) and 20.7 % (DM) off at 4 ms and 2.7 % at 2 ms, so
  :func:`drillstring.simulate` warns when a fast run is contact-rich
  (``FAST_CONTACT_RATE`` there).
* ``"bdf"``: ``scipy.integrate.solve_ivp(method="BDF")`` with the compiled
  right-hand side and the compiled band Jacobian as a sparse matrix (an
  independent cross-check).
* ``"bdf-dense"``: the same with scipy's dense finite-difference Jacobian
  (the benchmark baseline).

Examples
--------
>>> sorted(METHODS)
['auto', 'bdf', 'bdf-dense', 'rosw', 'rosw-fixed']
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field

import numpy as np

from drillstring import layout as L
from drillstring.errors import SimulationError
from drillstring.kernel.banded import band_jacobian
from drillstring.kernel.contact import contact_start
from drillstring.kernel.rhs import rhs
from drillstring.kernel.rosw import RUNAWAY_LIMIT, rosw_chunk
from rsm.progress import ticking

METHODS = ("auto", "rosw", "rosw-fixed", "bdf", "bdf-dense")
#: Default step (s) of the fixed-step fast scheme.
FAST_STEP = 4.0e-3
#: Steps between Jacobian refreshes of the error-controlled method.
JAC_EVERY = 60
#: The same at fixed steps (and a refresh whenever a contact opens or closes). Over 30 s
#: (metrics after 5 s, worst of DM, FD and DM with random inputs) 120, 240 and 480 give
#: 1.39 %, 1.68 % and 1.70 %: the step's truncation error dominates (with a fresh Jacobian
#: at every step the DM wob_std is still +1.8 % off at 4 ms, −0.3 % at 3 ms). 240 halves
#: the Jacobian work of 120 (~2.5 % of the run).
FAST_JAC_EVERY = 240
#: Parts a fixed step is redone in when a contact opens or closes within it.
FAST_EVENT_SUBSTEPS = 8
#: The fixed step is divided by this over the start-up and the force pulse
#: (:func:`fine_windows`).
FAST_REFINE = 4
#: Length (s) of the start-up window: gravity, the speed step and (in the reference) the
#: pulse all act from rest at once (reference model §Quirks 12).
FAST_START_UP = 0.1

# ROS34PW2 (Rang & Angermann, BIT 45 (2005) 761–787): α_ij, γ_ij, b, b̂.
_GAMMA = 0.435866521508459
_ALPHA = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [0.87173304301691801, 0.0, 0.0, 0.0],
    [0.84457060015369423, -0.11299064236484185, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0]])
_GAMMA_IJ = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [-0.87173304301691801, 0.0, 0.0, 0.0],
    [-0.90338057013044082, 0.054180672388095326, 0.0, 0.0],
    [0.24212380706095346, -1.2232505839045147, 0.54526025533510214, 0.0]])
_B = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, _GAMMA])
_BHAT = np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])


def transformed_tableau(alpha, gamma_ij, gamma: float, b, bhat) -> tuple:
    """Coefficients of the stepper for a Rosenbrock-W method in the variables u = Γ·k.

    Γ = γ_ij with γ on the diagonal (Hairer & Wanner IV.7): stage inputs
    y + Σ (αΓ⁻¹)_ij u_j, right-hand sides γ·(h f − Σ (Γ⁻¹)_ij u_j) for j < i, solution
    y + Σ (bΓ⁻¹)_i u_i, error estimate Σ ((b − b̂)Γ⁻¹)_i u_i; returns
    (αΓ⁻¹, strictly lower Γ⁻¹, bΓ⁻¹, (b − b̂)Γ⁻¹, c = Σ_j α_ij, γ).
    """
    alpha, b, bhat = np.asarray(alpha), np.asarray(b), np.asarray(bhat)
    ginv = np.linalg.inv(np.asarray(gamma_ij) + gamma * np.eye(b.size))
    return (alpha @ ginv, np.tril(ginv, -1), b @ ginv, (b - bhat) @ ginv, alpha.sum(axis=1),
            gamma)


ROS34PW2 = transformed_tableau(_ALPHA, _GAMMA_IJ, _GAMMA, _B, _BHAT)



@dataclass
class Solution:
    """Output samples ``t`` (s) and states ``y`` (rows) up to where the run got.

    ``contacts`` (rows like ``t``): the contact totals of the steps in each output interval
    (impulse N·s, time in contact s, onsets, peak N), None if the integrator did not
    accumulate them (scipy's BDF: :func:`drillstring.kernel.rosw.signals_at` does it from the
    samples).
    """

    t: np.ndarray
    y: np.ndarray
    contacts: np.ndarray | None = None
    stats: dict = field(default_factory=dict)
    message: str | None = None


_BANDS: dict[bytes, tuple[int, int]] = {}


def band_structure(km, rng_seed: int = 0) -> tuple[int, int]:
    """(kl, ku) of the Jacobian, from dense differences at two generic states.

    Memoised on the layout and on which parameters are zero (what can remove a coupling),
    so a sweep over parameter values pays for it once.
    """
    m = km.model
    key = b"".join(a.tobytes() for a in (m.lay, m.par != 0.0, m.elem != 0.0, m.joints != 0.0,
                                          m.damping_mpar, m.drag_mpar, m.added_mass_mpar))
    key += bytes([rng_seed])
    if key not in _BANDS:
        _BANDS[key] = _measure_band(km, rng_seed)
    return _BANDS[key]


def _measure_band(km, rng_seed: int) -> tuple[int, int]:
    n = km.n_states
    rng = np.random.default_rng(rng_seed)
    data = km.data()
    kl = ku = 0
    for scale in (1e-3, 5e-2):
        y = rng.normal(0.0, scale, n)
        f0 = np.empty(n)
        rhs(0.15, y, f0, km.model, data)
        f1 = np.empty(n)
        for j in range(n):
            yp = y.copy()
            yp[j] += 1e-7 * max(abs(y[j]), 1e-2)
            rhs(0.15, yp, f1, km.model, data)
            rows = np.flatnonzero(f1 != f0)
            if rows.size:
                kl = max(kl, int(rows.max()) - j)
                ku = max(ku, j - int(rows.min()))
    return kl, ku


def fine_windows(km, h: float, t_end: float) -> np.ndarray:
    """Windows (rows [start, end), s) where the fast scheme steps at h / :data:`FAST_REFINE`.

    The start-up [0, :data:`FAST_START_UP`) and the force pulse, each widened to whole
    steps h. They excite every mode at once; at 4 ms throughout, the 30 s DM case misses
    the reference's wob_std by 1.7 % (the contacts the pulse causes land ~2 ms early), with
    these windows at 1 ms by 0.2 %, for 150 more steps (2 %).

    >>> from drillstring import presets
    >>> from drillstring.build import build_model
    >>> fine_windows(build_model(presets.reference_2022(), 30.0), 0.004, 30.0).tolist()
    [[0.0, 0.1], [0.1, 0.2]]
    """
    rows = [(0.0, FAST_START_UP)]
    if km.par[L.P_PULSE_ELEM] >= 0:
        rows.append((km.par[L.P_PULSE_T0], km.par[L.P_PULSE_T1]))
    out = [(h * math.floor(a / h + 1e-9), min(t_end, h * math.ceil(b / h - 1e-9)))
           for a, b in rows if a < t_end]
    return np.array(out, dtype=float).reshape(-1, 2)


def rotation_pairs(km) -> np.ndarray:
    """(x, y) index pairs of the inertial lateral vectors (and tilt angles) of the state.

    A rotation of the world about the well axis rotates these pairs and leaves the body
    quantities alone; the model is (nearly) invariant under it, which lets the integrator
    carry a Jacobian along with the spinning string.
    """
    names = km.state_names
    pairs = [(names.index(f"{prefix}_x"), names.index(f"{prefix}_y"))
             for prefix in (nm[:-2] for nm in names if nm.endswith("_x"))
             if prefix.startswith(("angle_e", "momentum_e", "displacement_e"))
             or (prefix == "bottom_spring" and km.par[L.P_BOTTOM_FRAME] != 0.0)]
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def _state_message(km, index: int, t: float, what: str) -> str:
    name = km.state_names[index] if 0 <= index < km.n_states else "?"
    where = re.search(r"_([ej])(\d+)_", name)
    part = "" if where is None else \
        f"{'element' if where[1] == 'e' else 'joint'} {where[2]}, "
    return f"{what} at t = {t:.6g} s in {part}quantity {name!r} (state {index})"


def integrate(km, t_end: float, method: str = "auto", rtol: float = 1e-5,
              atol: float | None = None, output_rate: float = 100.0, progress: bool = False,
              y0: np.ndarray | None = None, h: float | None = None, jac_every: int | None = None,
              hmax: float = 0.05, facmax: float = 2.0, rej_jac: int = 2,
              substeps: int | None = None, refine: int | None = None) -> Solution:
    """Integrate the kernel model ``km`` from rest (or ``y0``) to ``t_end`` s.

    ``atol`` defaults to ``rtol`` (20-sim's absolute = relative tolerance);
    ``h`` is the fixed step of ``"rosw-fixed"`` (s); ``jac_every`` the steps between
    Jacobian refreshes (default :data:`JAC_EVERY` for the error-controlled method,
    :data:`FAST_JAC_EVERY` at fixed steps). On a blow-up the returned
    :class:`Solution` holds the samples up to it and ``message`` says what
    happened (:func:`drillstring.simulate` turns that into a SimulationError).
    """
    if method not in METHODS:
        raise SimulationError(f"method {method!r}: use one of {list(METHODS)}")
    if not (t_end > 0 and output_rate > 0 and rtol > 0):
        raise SimulationError(
            f"t_end = {t_end}, output_rate = {output_rate}, rtol = {rtol}: all must be > 0")
    atol = rtol if atol is None else atol
    n_out = int(math.floor(t_end * output_rate + 1e-9)) + 1
    t_out = np.arange(n_out) / output_rate
    y = np.zeros(km.n_states) if y0 is None else np.array(y0, dtype=float)
    start = time.perf_counter()
    if method in ("bdf", "bdf-dense"):
        sol = _scipy_bdf(km, y, t_out, t_end, rtol, atol, method == "bdf")
    else:
        fixed = 0.0 if method in ("auto", "rosw") else (FAST_STEP if h is None else float(h))
        if jac_every is None:
            jac_every = FAST_JAC_EVERY if fixed > 0.0 else JAC_EVERY
        sol = _rosw(km, y, t_out, t_end, rtol, atol, fixed, jac_every, hmax, progress, facmax,
                    rej_jac, FAST_EVENT_SUBSTEPS if substeps is None else int(substeps),
                    FAST_REFINE if refine is None else int(refine))
    sol.stats["wall_time"] = time.perf_counter() - start
    sol.stats["method"] = "rosw" if method == "auto" else method
    return sol


def _rosw(km, y, t_out, t_end, rtol, atol, fixed_h, jac_every, hmax, progress, facmax,
          rej_jac, substeps, refine, tab=ROS34PW2) -> Solution:
    bar = None
    if progress:
        from tqdm import tqdm

        # before the first calls: on a first run they compile the kernel (a minute or more),
        # and the bar's clock keeps moving meanwhile
        bar = tqdm(total=float(t_end), unit="s", desc="simulate (a first run compiles the "
                   "kernel first)", leave=False)
    with ticking(bar):
        try:
            return _rosw_run(km, y, t_out, t_end, rtol, atol, fixed_h, jac_every, hmax, bar,
                             facmax, rej_jac, substeps, refine, tab)
        finally:
            if bar is not None:
                bar.close()


def _rosw_run(km, y, t_out, t_end, rtol, atol, fixed_h, jac_every, hmax, bar, facmax,
              rej_jac, substeps, refine, tab) -> Solution:
    kl, ku = band_structure(km)
    data = km.data(n_out=t_out.size, kl=kl, ku=ku)
    st = data.st
    st[L.ST_H] = 1e-5 if fixed_h <= 0 else fixed_h
    st[L.ST_NEED_JAC] = 1.0
    data.y[:] = y
    rhs(0.0, data.y, data.f, km.model, data)
    st[L.ST_CONTACTS] = data.scratch[L.X_CONTACTS, 0]
    contact_start(data.wk, data.contact_start[0], data.contact_start[1])
    fine = fine_windows(km, fixed_h, t_end) if fixed_h > 0.0 and refine > 1 else np.zeros((0, 2))
    stepper = L.Stepper(float(rtol), float(atol), float(hmax), float(fixed_h), int(jac_every),
                        kl, ku, np.array(km.breakpoints, dtype=float), *tab, float(facmax),
                        int(rej_jac), rotation_pairs(km),
                        int(km.lay[L.LAY_EO]) + L.E_ANGLE + 2, substeps, fine, refine)
    y_out = np.empty((t_out.size, km.n_states))  # only the rows below k_out are returned
    y_out[0] = data.y
    k_out = 1
    chunks = max(1, min(200, int(math.ceil(t_end / 0.1))))
    message = None
    for c in range(1, chunks + 1):
        t_stop = t_end * c / chunks
        if fixed_h > 0.0:
            # chunk ends on the step grid: a clipped step would cost two refactorizations
            t_stop = min(t_end, math.ceil(t_stop / fixed_h - 1e-9) * fixed_h)
        k_out = rosw_chunk(km.model, data, stepper, t_stop, t_out, y_out, k_out)
        if bar is not None:
            if c == 1:
                bar.set_description("simulate", refresh=False)
            bar.update(st[L.ST_T] - bar.n)
        status = int(st[L.ST_STATUS])
        if status != L.OK:
            message = {
                L.NON_FINITE: _state_message(km, int(st[L.ST_BAD]), st[L.ST_T],
                                             "non-finite value (NaN/Inf)"),
                L.STEP_COLLAPSE: f"step size collapsed at t = {st[L.ST_T]:.6g} s",
                L.SINGULAR: f"singular iteration matrix at t = {st[L.ST_T]:.6g} s",
                L.RUNAWAY: _state_message(km, int(st[L.ST_BAD]), st[L.ST_T],
                                          f"runaway displacement beyond {RUNAWAY_LIMIT} "
                                          "m (energy growth)"),
            }[status]
            break
    stats = {"steps": int(st[L.ST_STEPS]), "rejected": int(st[L.ST_REJECT]),
             "jacobians": int(st[L.ST_JAC]), "factorizations": int(st[L.ST_LU]),
             "pivoted_factorizations": int(st[L.ST_PIVOTED]),
             "contact_jacobians": int(st[L.ST_CONTACT_JAC]),
             "contact_steps_split": int(st[L.ST_EVENTS]),
             "rhs_evaluations": int(st[L.ST_RHS]), "bandwidth": (kl, ku)}
    return Solution(t_out[:k_out], y_out[:k_out], data.contacts[:k_out], stats=stats,
                    message=message)


def _scipy_bdf(km, y0, t_out, t_end, rtol, atol, banded) -> Solution:
    from scipy import sparse
    from scipy.integrate import solve_ivp

    n = km.n_states
    data = km.data()
    calls = [0]

    def fun(t, y):
        dy = np.empty(n)
        rhs(t, y, dy, km.model, data)
        calls[0] += 1
        return dy

    jac = None
    if banded:
        kl, ku = band_structure(km)
        jb = np.zeros((n, kl + ku + 1))
        ytmp, ftmp = np.empty(n), np.empty(n)
        offsets = np.arange(-kl, ku + 1)

        def jac(t, y):
            f0 = fun(t, y)
            calls[0] += band_jacobian(t, y, f0, km.model, data, kl, ku, jb, ytmp, ftmp)
            diags = [np.roll(jb[:, d + kl], d) for d in offsets]
            return sparse.dia_matrix((np.array(diags), offsets), shape=(n, n)).tocsc()

    edges = [0.0, *km.breakpoints, t_end]
    ts, ys = [], []
    y = y0
    message = None
    nsteps = 0
    for a, b in zip(edges[:-1], edges[1:]):
        mask = (t_out >= a) & ((t_out < b) if b < t_end else (t_out <= b))
        try:
            res = solve_ivp(fun, (a, b), y, method="BDF", rtol=rtol, atol=atol, jac=jac,
                            t_eval=np.union1d(t_out[mask], [b]))
        except ValueError as exc:  # its finite-difference Jacobian overflowed to inf/NaN
            message = f"scipy BDF failed between t = {a:.6g} and {b:.6g} s: {exc}"
            break
        keep = res.t < b if b < t_end else res.t <= b
        ts.append(res.t[keep])
        ys.append(res.y.T[keep])
        if res.status != 0:
            message = f"scipy BDF failed at t = {res.t[-1] if res.t.size else a:.6g} s: " \
                      f"{res.message}"
            break
        y = res.y[:, -1]
        nsteps += res.nfev
    stats = {"rhs_evaluations": calls[0], "scipy_nfev": nsteps}
    if not ts:
        return Solution(t_out[:0], np.zeros((0, n)), stats=stats, message=message)
    return Solution(np.concatenate(ts), np.vstack(ys), stats=stats, message=message)

