"""Fluid adapters: inputs over time and damping/drag models, with explicit units.

This is the one place where a fitted model meets the simulator. A model is
flattened into arrays the compiled kernel evaluates at every step (exponent
matrix over the simulator quantities d_min, τ, κ, ρ, v; actual-unit
coefficients; transform code; per-input SI → model-unit scale factors), so the
kernel stays ``cache=True`` whatever the model.

Accepted model sources: an ``rsm.ResponseModel`` or its JSON dict, anything
with a ``.model`` attribute holding one (an ``rsm.FitResult``), a generated
module (``rsm.codegen.write_module``; it carries the model file as ``MODEL``),
a compiled closure from ``rsm.codegen.compile`` (a numba dispatcher; its
generated module's ``MODEL`` is used), or a path to a model JSON file.

Why a generated closure is read back as arrays: its model's arrays give the same
numbers (tested against the closure) through the kernel's polynomial path, which
reduces the model once per right-hand side for all elements. A law that is not a
polynomial enters as a :class:`drillstring.fluid_law.FluidLaw` instead, called in
the kernel through a function pointer (one cached kernel for every law
too). Factors are matched to
simulator quantities by name (:data:`FACTOR_ALIASES`) and their declared units
converted from the kernel's SI units (:data:`drillstring.layout.INPUT_UNITS`) by the
one unit registry, :mod:`rsm.units`; an unknown name or unit raises
:class:`~drillstring.SimulationError` naming it.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> m = ResponseModel(factors=(Factor("dmin", 0, 40, "mm"), Factor("rho", 0, 1500, "kg/m^3")),
...                   response="zeta", response_unit="%", terms=("Intercept", "dmin", "rho"),
...                   coefficients_actual={"Intercept": 10.0, "dmin": 0.1, "rho": 0.001})
>>> exps, coefs, mpar = model_arrays(m, units="declared", role="damping")
>>> exps.tolist(), coefs.tolist()   # d_min in m: 0.1 per mm is 100 per m
([[0, 0, 0, 0, 0], [1, 0, 0, 0, 0], [0, 0, 0, 1, 0]], [10.0, 100.0, 0.001])

A coefficient model of dimensionless groups takes its quantities in factor order:

>>> cm = ResponseModel(factors=(Factor("radius_ratio", 1.2, 3, "1"), Factor("beta", 10, 1e4,
...                             "1")), response="C_m", response_unit="1",
...                    terms=("Intercept", "radius_ratio"),
...                    coefficients_actual={"Intercept": 1.0, "radius_ratio": 0.5})
>>> _, _, mpar = model_arrays(cm, units="declared", role="added_mass")
>>> mpar[M_INPUTS:M_INPUTS + MODEL_SLOTS].tolist(), float(mpar[M_REDUCED])
([7.0, 12.0, -1.0, -1.0, -1.0], 0.0)
"""

from __future__ import annotations

import functools
import math
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from drillstring.errors import SimulationError
from drillstring.layout import (
    INPUT_UNITS,
    M_HIGH,
    M_INPUTS,
    M_K,
    M_LAM,
    M_LOW,
    M_OUT,
    M_REDUCED,
    M_SCALE,
    M_TRANSFORM,
    MODEL_INPUTS,
    MODEL_SLOTS,
    N_MPAR,
    OUT_COEFFICIENT,
    OUT_DIMENSIONLESS,
    OUT_FORCE,
    OUT_FRACTION,
    OUT_PER_LENGTH,
    OUT_PERCENT,
    QUANTITIES,
    TRANSFORM_CODES,
)

if TYPE_CHECKING:
    import pandas as pd

    from drillstring.config import FluidInputs
    from rsm.model import ResponseModel

#: Factor names understood for each simulator quantity (case-insensitive;
#: :data:`drillstring.layout.QUANTITIES` says what each is and its SI unit).
FACTOR_ALIASES = {
    "dmin": ("dmin", "d_min", "d", "gap", "min_gap"),
    "tau": ("tau", "tau_y", "yield_stress", "ty"),
    "kappa": ("kappa", "k", "consistency", "consistency_index"),
    "rho": ("rho", "density"),
    "v": ("v", "velocity", "flow_velocity", "u"),
    "radius": ("radius", "a", "pipe_radius"),
    "wellbore": ("wellbore", "b", "wellbore_radius", "hole_radius"),
    "radius_ratio": ("radius_ratio", "b_a", "b_over_a"),
    "gap_ratio": ("gap_ratio", "dmin_a", "d_a"),
    "eccentricity": ("eccentricity", "eccentricity_ratio", "epsilon"),
    "frequency": ("frequency", "f", "f_n"),
    "viscosity": ("viscosity", "nu", "nu_eff"),
    "stokes": ("stokes", "beta", "stokes_number"),
    "log_gap": ("log_gap",),
    "log_stokes": ("log_stokes",),
    "plastic": ("plastic", "plastic_share"),
}
_ZETA = {"%": OUT_PERCENT, "percent": OUT_PERCENT, "1": OUT_FRACTION, "-": OUT_FRACTION}
_DAMPER = {"n*s/m": OUT_COEFFICIENT, "n·s/m": OUT_COEFFICIENT, "ns/m": OUT_COEFFICIENT}
#: Response units → how the kernel reads the model output, per role: ζ or R of the lateral
#: damper (``damping``), F_a (``drag``), C_m or m_a' of the added mass (``added_mass``), C_v
#: or c' of a coefficient model of the damping (``damping_coefficient``).
RESPONSE_KINDS = {
    "damping": {**_ZETA, **_DAMPER},
    "drag": {"n": OUT_FORCE},
    "added_mass": {"1": OUT_DIMENSIONLESS, "-": OUT_DIMENSIONLESS, "kg/m": OUT_PER_LENGTH},
    "damping_coefficient": {"1": OUT_DIMENSIONLESS, "-": OUT_DIMENSIONLESS,
                            "n*s/m^2": OUT_PER_LENGTH, "n·s/m²": OUT_PER_LENGTH,
                            "n*s/m2": OUT_PER_LENGTH},
}
#: Prefix of an explicit "import and run this generated module" on the command line.
PY_PREFIX = "py:"
#: The published models (paper Eq. 6 and Eq. 7) in the bundled datasets.
PUBLISHED = {"eq6": "models/zeta_eq6", "eq7": "models/drag_eq7"}


def _polynomial(model: ResponseModel) -> tuple:
    """What makes a model the same polynomial: factors and their units, the response unit,
    the transform and the actual-unit coefficients (not its ranges, statistics or
    provenance)."""
    return (tuple((f.name, f.unit) for f in model.factors), model.response_unit,
            model.transform.kind, model.transform.k, model.transform.lam,
            tuple(model.coefficients_actual.items()))


@functools.cache
def _published() -> frozenset[tuple]:
    return frozenset(_polynomial(resolve_model(name)) for name in PUBLISHED)


def is_published(model: ResponseModel) -> bool:
    """Whether ``model`` is the published Eq. 6 or Eq. 7: the same polynomial in the same
    units as the bundled files (whatever its ranges, statistics or provenance).

    >>> is_published(resolve_model("eq6")), is_published(resolve_model("eq6").with_unit(
    ...     "dmin", "m"))
    (True, False)
    """
    return _polynomial(model) in _published()


def resolve_model(source: Any) -> ResponseModel:
    """An ``rsm.ResponseModel`` from a model, a FitResult/module with ``.model``, or a path.

    ``"eq6"`` / ``"eq7"`` name the published models in the bundled datasets. A path
    ending in ``.py`` is refused: a value that a sweep spec or an override can carry
    never executes code; import a generated module explicitly with :func:`load_module`.
    """
    from rsm.errors import RsmError
    from rsm.model import ResponseModel

    carried = isinstance(source, ResponseModel | Mapping) or any(
        isinstance(getattr(source, a, None), ResponseModel | Mapping) for a in ("model", "MODEL"))
    if carried:
        return _as_model(source)
    if callable(source) and not isinstance(source, str | os.PathLike):
        owner = sys.modules.get(getattr(getattr(source, "py_func", source), "__module__", ""))
        if isinstance(getattr(owner, "MODEL", None), Mapping):
            return _as_model(owner)
        raise SimulationError(
            f"compiled closure {source!r}: its module carries no MODEL; pass a closure from "
            "rsm.codegen.compile, the generated module, or the model itself")
    if isinstance(source, str) and source in PUBLISHED:
        from rsm import datasets

        try:
            return ResponseModel.load(datasets.path(PUBLISHED[source]))
        except RsmError as exc:
            raise SimulationError(
                f"published model {source!r} is not available ({exc}); pass the model "
                "object or a model JSON path instead"
            ) from exc
    if isinstance(source, str | os.PathLike) and (
            Path(source).suffix == ".py" or str(source).startswith(PY_PREFIX)):
        raise SimulationError(
            f"{source}: a configuration value is data and never runs code, so a Python file "
            f"is not imported from it; to use a generated module, load it explicitly: "
            f"drillrsm simulate --damping {PY_PREFIX}FILE.py (or --drag), or in Python "
            "drillstring.fluid.load_module(path), and pass the module — or give the model "
            "JSON it was generated from")
    if isinstance(source, str | os.PathLike):
        return _as_model(source)
    raise SimulationError(
        f"unsupported fluid model {source!r}: give an rsm.ResponseModel, a FitResult, a "
        "generated module, a closure from rsm.codegen.compile, a model JSON path, or "
        "'eq6'/'eq7'"
    )


def load_module(path: str | os.PathLike) -> ModuleType:
    """Import a generated model module (``rsm.codegen.write_module``) from its file.

    This runs the file's code: call it only for a file you trust (the CLI does so
    only for an explicit ``--damping py:FILE.py``). Any error the module raises
    while importing — ``SystemExit`` included — becomes a
    :class:`~drillstring.SimulationError` naming the file and the error.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     bad = Path(d, "bad.py")
    ...     _ = bad.write_text("raise ValueError('broken')")
    ...     try:
    ...         load_module(bad)
    ...     except SimulationError as exc:
    ...         print(str(exc).replace(str(bad), "bad.py"))
    bad.py: importing the model module raised ValueError: broken; fix or regenerate it
    """
    from rsm.codegen.compile import load_module as import_file

    p = Path(path)
    if not p.is_file():
        raise SimulationError(f"{p}: generated model module not found")
    try:
        return import_file(p)
    except (Exception, SystemExit) as exc:  # user code failing at import is reported
        raise SimulationError(
            f"{p}: importing the model module raised {type(exc).__name__}: {exc}; fix or "
            "regenerate it") from exc


def _as_model(source: Any) -> ResponseModel:
    """:func:`rsm.model.as_model`, its error in this package's family."""
    from rsm.errors import RsmError
    from rsm.model import as_model

    try:
        return as_model(source)
    except RsmError as exc:
        raise SimulationError(f"cannot load the fluid model: {exc}") from exc


def quantity(name: str) -> str:
    """The simulator quantity a model factor (or law input) named ``name`` stands for.

    >>> quantity("d_min"), quantity("beta")
    ('dmin', 'stokes')
    """
    low = name.lower()
    for q, aliases in FACTOR_ALIASES.items():
        if low in aliases:
            return q
    raise SimulationError(
        f"model factor {name!r} is not a simulator input; name factors after one of "
        f"{ {q: a[0] for q, a in FACTOR_ALIASES.items()} } (aliases {FACTOR_ALIASES})"
    )


#: Units with the dimension of a quantity's SI unit besides it (κ of a Newtonian fluid, n = 1).
ALSO_ACCEPTED = {"kappa": ("Pa*s",)}
#: Unit examples named in errors, per quantity.
UNIT_EXAMPLES = {"dmin": "m, mm, in", "tau": "Pa, kPa, lbf/100ft^2",
                 "kappa": "Pa*s^n, mPa*s^n, Pa*s, cP", "rho": "kg/m^3, g/cm^3", "v": "m/s, ft/s",
                 "radius": "m, mm, in", "wellbore": "m, mm, in", "radius_ratio": "1",
                 "gap_ratio": "1", "eccentricity": "1", "frequency": "Hz, 1/s",
                 "viscosity": "m^2/s, mm^2/s", "stokes": "1", "log_gap": "1",
                 "log_stokes": "1", "plastic": "1"}


def slots(quantities: tuple[str, ...], where: str, reorder: bool = True
          ) -> tuple[bool, list[int]]:
    """(reduced, the quantity index of each model slot) for a model of ``quantities``.

    A model of d_min, τ, κ, ρ, v only is *reduced*: slot k is quantity k (the kernel reduces
    it to a polynomial in d_min once per right-hand side; with ``reorder`` False, for a law
    whose argument order is fixed, only when they are exactly d_min, τ, κ, ρ, v); any other
    takes its quantities in slot order, at most :data:`~drillstring.layout.MODEL_SLOTS`.
    """
    if len(set(quantities)) != len(quantities):
        twice = sorted({q for q in quantities if quantities.count(q) > 1})
        raise SimulationError(f"{where}: two inputs for {twice}: rename one")
    names = [f.name for f in QUANTITIES]
    if (set(quantities) <= set(MODEL_INPUTS)) if reorder else tuple(quantities) == MODEL_INPUTS:
        return True, list(range(len(MODEL_INPUTS)))
    if len(quantities) > MODEL_SLOTS:
        raise SimulationError(f"{where}: {len(quantities)} inputs {list(quantities)}; the "
                              f"kernel feeds a model at most {MODEL_SLOTS}")
    return False, [names.index(q) for q in quantities] + [-1] * (MODEL_SLOTS - len(quantities))


def factor_slots(model: ResponseModel, where: str) -> tuple[bool, list[int], list[int]]:
    """(reduced, each slot's quantity index, each factor's slot) of a fitted model."""
    wanted = tuple(quantity(f.name) for f in model.factors)
    reduced, inputs = slots(wanted, where)
    columns = [MODEL_INPUTS.index(q) if reduced else k for k, q in enumerate(wanted)]
    return reduced, inputs, columns


def model_block(kind: int, reduced: bool, inputs: list[int], scales, low, high,
                transform=None) -> np.ndarray:
    """The kernel's ``mpar`` of a model: its transform, output kind, slots, scales, box."""
    mpar = np.zeros(N_MPAR)
    mpar[M_TRANSFORM] = TRANSFORM_CODES["none" if transform is None else transform.kind]
    mpar[M_K] = 0.0 if transform is None else transform.k
    mpar[M_LAM] = 1.0 if transform is None or transform.lam is None else transform.lam
    mpar[M_OUT] = kind
    mpar[M_SCALE:M_SCALE + MODEL_SLOTS] = scales
    mpar[M_INPUTS:M_INPUTS + MODEL_SLOTS] = inputs
    mpar[M_REDUCED] = 1.0 if reduced else 0.0
    # the box widened by round-off: an input at a bound computed in SI and scaled (36.46 mm
    # as 0.1 − 0.06354 m times 1000) is inside it
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    slack = 1e-9 * np.where(high > low, np.maximum(high - low, np.abs(high)), 0.0)
    mpar[M_LOW:M_LOW + MODEL_SLOTS] = low - slack
    mpar[M_HIGH:M_HIGH + MODEL_SLOTS] = high + slack
    return mpar


def response_kind(unit: str, role: str, described: str, fix: str = "") -> int:
    """The kernel's output code for a model of ``role`` whose response is in ``unit``.

    ``described`` names the output in the error (ending before the unit), ``fix`` how to
    declare another.
    """
    kinds = RESPONSE_KINDS[role]
    key = unit.strip().lower().replace(" ", "")
    if key not in kinds:
        raise SimulationError(f"{described} {unit!r}; declare one of {list(kinds)}{fix}")
    return kinds[key]


def unit_scale(quantity: str, unit: str, factor: str) -> float:
    """Multiply the kernel's SI value of ``quantity`` by this to get it in ``unit``.

    >>> unit_scale("dmin", "mm", "dmin"), unit_scale("kappa", "cP", "kappa")
    (1000.0, 1000.0)
    """
    from rsm.errors import RsmError
    from rsm.units import scale_from_si

    try:
        for si in (INPUT_UNITS[quantity], *ALSO_ACCEPTED.get(quantity, ())):
            scale = scale_from_si(unit, si)
            if scale is not None:
                return scale
    except RsmError as exc:
        raise SimulationError(f"model factor {factor!r}: {exc}") from exc
    raise SimulationError(
        f"model factor {factor!r} declares unit {unit!r}, which the fluid adapter cannot "
        f"convert to {INPUT_UNITS[quantity]}; use a unit of the same dimension with SI "
        f"prefixes, e.g. {UNIT_EXAMPLES[quantity]}"
    )


def model_arrays(source: Any, units: str, role: str) -> tuple[np.ndarray, np.ndarray,
                                                                np.ndarray]:
    """Flatten a model for the kernel: ``(exps (terms × slots), coefs, mpar)``.

    ``units="declared"`` converts each SI input to the unit the factor
    declares; ``units="metres"`` does the same except that d_min is fed in
    metres to the published Eq. 6 and Eq. 7 (the reference file's slip, reference model
    §Units; d_min is then not range-checked, being outside their box by construction). Any
    other model gets its declared units under either setting: the slip belongs to the
    file's two models, and no setting feeds a model a unit it does not declare. ``role``
    (:data:`RESPONSE_KINDS`) decides how the response unit is read. The factor box
    (``Factor.low``/``high``, in the kernel's SI inputs) goes with the arrays for the range
    check of the saved samples.
    """
    if units not in ("declared", "metres"):
        raise SimulationError(f"model_units {units!r}: use 'declared' or 'metres'")
    model = resolve_model(source)
    slip = units == "metres" and is_published(model)
    origin = source if isinstance(source, str | os.PathLike) else f"model {model.response!r}"
    kind = response_kind(model.response_unit, role,
                         f"{origin}: {role.replace('_', ' ')} model response "
                         f"{model.response!r} has unit", " (drillrsm fit --response-unit UNIT)")
    reduced, inputs, columns = factor_slots(model, str(origin))
    scales = np.ones(MODEL_SLOTS)
    low, high = np.full(MODEL_SLOTS, np.inf), np.full(MODEL_SLOTS, -np.inf)
    for f, k in zip(model.factors, columns):
        q = quantity(f.name)
        if not f.unit.strip():
            # An undeclared unit is never guessed: d_min in mm vs m is exactly the
            # slip of the reference file (reference model §Units).
            raise SimulationError(
                f"{origin}: factor {f.name!r} declares no unit; set it in the model file "
                f"(e.g. {UNIT_EXAMPLES[q]}): drillrsm fit --factor NAME:LOW:HIGH:UNIT"
            )
        if slip and q == "dmin":
            continue
        scales[k] = unit_scale(q, f.unit, f.name)
        low[k], high[k] = f.low / scales[k], f.high / scales[k]
    terms = model.actual_term_tuples
    exps = np.zeros((len(terms), MODEL_SLOTS), np.int64)
    for r, term in enumerate(terms):
        for i, e in enumerate(term):
            exps[r, columns[i]] = e
    # The polynomial reaches the kernel in SI inputs: c·(s·x)^p = (c·s^p)·x^p, so a model
    # fitted in mm and the same model in m (rsm.ResponseModel.with_unit) give the kernel the
    # same numbers, and the kernel's input scales stay 1 (a compiled law keeps its own).
    coefs = np.array([c * math.prod(float(scales[k]) ** int(e) for k, e in enumerate(row))
                      for c, row in zip(model.coefficients_actual.values(), exps, strict=True)],
                     dtype=float)
    return exps, coefs, model_block(kind, reduced, inputs, np.ones(MODEL_SLOTS), low, high,
                                    model.transform)


def no_model() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty model arrays (fixed values, no drag, no added-mass model)."""
    mpar = model_block(0, True, list(range(MODEL_SLOTS)), np.ones(MODEL_SLOTS),
                       np.full(MODEL_SLOTS, np.inf), np.full(MODEL_SLOTS, -np.inf))
    return np.zeros((0, MODEL_SLOTS), np.int64), np.zeros(0), mpar


def noise_knots(amplitude: float, frequency: float, seed: int, t_end: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """Knots of the reference random input: uniform[−A, A] draws every 1/f s from t = 0.

    The draws are ``A·u`` with ``u`` uniform on [−1, 1] from
    ``numpy.random.default_rng(seed)``, so inputs sharing a seed share their
    normalised draws (20-sim's rule, reference model §Fluid inputs). The abs() is applied by the
    kernel after the interpolation.

    >>> t, x = noise_knots(10.0, 0.75, 5, 4.0)
    >>> t.tolist(), bool(abs(x).max() <= 10.0)
    ([0.0, 1.3333333333333333, 2.6666666666666665, 4.0, 5.333333333333333], True)
    """
    if frequency <= 0 or amplitude < 0:
        raise SimulationError(
            f"noise input: frequency {frequency} Hz must be > 0 and amplitude {amplitude} >= 0"
        )
    count = int(np.floor(t_end * frequency + 1e-9)) + 2
    times = np.arange(count) / frequency
    draws = np.random.default_rng(seed).uniform(-1.0, 1.0, count)
    return times, amplitude * draws


def input_knots(fluid: FluidInputs, t_end: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(times (4×K), values (4×K), counts (4), take_abs (4))`` for the kernel (SI units)."""
    if fluid.kind == "constant":
        values = [np.array([float(x)]) for x in (fluid.tau, fluid.kappa, fluid.rho, fluid.v)]
        tables = [(np.zeros(1), x) for x in values]
        absolute = 0
    elif fluid.kind == "series":
        if not fluid.series:
            raise SimulationError("fluid.kind 'series' needs fluid.series rows (t, τ, κ, ρ, v)")
        arr = np.asarray(fluid.series, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 5 or np.any(np.diff(arr[:, 0]) <= 0):
            raise SimulationError(
                "fluid.series must be rows (t, tau, kappa, rho, v) with increasing t"
            )
        tables = [(arr[:, 0], arr[:, 1 + k]) for k in range(4)]
        absolute = 0
    else:  # "noise" (FluidInputs checks the kind)
        tables = [noise_knots(a, f, s, t_end)
                  for a, f, s in zip(fluid.amplitudes, fluid.frequencies, fluid.seeds)]
        absolute = 1
    width = max(len(t) for t, _ in tables)
    times = np.zeros((4, width))
    values = np.zeros((4, width))
    counts = np.zeros(4, np.int64)
    for k, (t, x) in enumerate(tables):
        times[k, :len(t)] = t
        values[k, :len(t)] = x
        counts[k] = len(t)
    return times, values, counts, np.full(4, absolute, np.int64)


def series_inputs(frame: pd.DataFrame, base: FluidInputs | None = None) -> FluidInputs:
    """:class:`~drillstring.config.FluidInputs` from a DataFrame with columns t, tau, kappa, rho, v.

    Units: t in s, tau in Pa, kappa in Pa·s^n, rho in kg/m³, v in m/s.

    >>> import pandas as pd
    >>> f = series_inputs(pd.DataFrame({"t": [0, 1], "tau": [5, 6], "kappa": [1, 1],
    ...                                 "rho": [1000, 1100], "v": [0.7, 0.8]}))
    >>> f.kind, f.series[1]
    ('series', (1.0, 6.0, 1.0, 1100.0, 0.8))
    """
    from dataclasses import replace

    from drillstring.config import FluidInputs

    cols = ["t", "tau", "kappa", "rho", "v"]
    missing = [c for c in cols if c not in frame.columns]
    if missing:
        raise SimulationError(f"fluid series lacks column(s) {missing}; it needs {cols}")
    rows = tuple(tuple(float(x) for x in row) for row in frame[cols].to_numpy())
    return replace(base or FluidInputs(), kind="series", series=rows)
