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
    M_K,
    M_LAM,
    M_OUT,
    M_SCALE,
    M_TRANSFORM,
    MODEL_INPUTS,
    N_MPAR,
    OUT_COEFFICIENT,
    OUT_FORCE,
    OUT_FRACTION,
    OUT_PERCENT,
    TRANSFORM_CODES,
)

if TYPE_CHECKING:
    import pandas as pd

    from drillstring.config import FluidInputs
    from rsm.model import ResponseModel

#: Factor names understood for each simulator quantity (case-insensitive).
FACTOR_ALIASES = {
    "dmin": ("dmin", "d_min", "d", "gap", "min_gap"),
    "tau": ("tau", "tau_y", "yield_stress", "ty"),
    "kappa": ("kappa", "k", "consistency", "consistency_index"),
    "rho": ("rho", "density"),
    "v": ("v", "velocity", "flow_velocity", "u"),
}
#: Response units → how the kernel reads the model output.
RESPONSE_KINDS = {
    "damping": {"%": OUT_PERCENT, "percent": OUT_PERCENT, "1": OUT_FRACTION,
                "-": OUT_FRACTION, "n*s/m": OUT_COEFFICIENT, "n·s/m": OUT_COEFFICIENT,
                "ns/m": OUT_COEFFICIENT},
    "drag": {"n": OUT_FORCE},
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


def _quantity(name: str) -> str:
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
                 "kappa": "Pa*s^n, mPa*s^n, Pa*s, cP", "rho": "kg/m^3, g/cm^3", "v": "m/s, ft/s"}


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
    """Flatten a model for the kernel: ``(exps (terms×5), coefs, mpar)``.

    ``units="declared"`` converts each SI input to the unit the factor
    declares; ``units="metres"`` does the same except that d_min is fed in
    metres to the published Eq. 6 and Eq. 7 (the reference file's slip, reference model
    §Units). Any other model gets its declared units under either setting: the slip
    belongs to the file's two models, and no setting feeds a model a unit it does not
    declare. ``role`` is ``"damping"`` or ``"drag"`` and decides how the response unit
    is read.
    """
    model = resolve_model(source)
    origin = source if isinstance(source, str | os.PathLike) else f"model {model.response!r}"
    columns, scales = _input_scales(model, units, origin)
    terms = model.actual_term_tuples
    exps = np.zeros((len(terms), len(MODEL_INPUTS)), np.int64)
    for r, term in enumerate(terms):
        for i, e in enumerate(term):
            exps[r, columns[i]] = e
    # The polynomial reaches the kernel in SI inputs: c·(s·x)^p = (c·s^p)·x^p, so a model
    # fitted in mm and the same model in m (rsm.ResponseModel.with_unit) give the kernel the
    # same numbers, and the kernel's input scales stay 1 (a compiled law keeps its own).
    coefs = np.array([c * math.prod(float(scales[k]) ** int(e) for k, e in enumerate(row))
                      for c, row in zip(model.coefficients_actual.values(), exps, strict=True)],
                     dtype=float)
    scales = np.ones(len(MODEL_INPUTS))
    unit = model.response_unit.strip().lower().replace(" ", "")
    kinds = RESPONSE_KINDS[role]
    if unit not in kinds:
        raise SimulationError(
            f"{origin}: {role} model response {model.response!r} has unit "
            f"{model.response_unit!r}; declare one of {list(kinds)} "
            "(drillrsm fit --response-unit UNIT)"
        )
    mpar = np.zeros(N_MPAR)
    tr = model.transform
    mpar[M_TRANSFORM] = TRANSFORM_CODES[tr.kind]
    mpar[M_K] = tr.k
    mpar[M_LAM] = tr.lam if tr.lam is not None else 1.0
    mpar[M_OUT] = kinds[unit]
    mpar[M_SCALE:] = scales
    return exps, coefs, mpar


def _input_scales(model: ResponseModel, units: str, origin: str) -> tuple[list[int],
                                                                         np.ndarray]:
    """(the kernel input each factor is, and per kernel input the scale from its SI value to
    what the model is fed) under ``units`` (see :func:`model_arrays`)."""
    if units not in ("declared", "metres"):
        raise SimulationError(f"model_units {units!r}: use 'declared' or 'metres'")
    slip = units == "metres" and is_published(model)
    columns = []
    scales = np.ones(len(MODEL_INPUTS))
    for f in model.factors:
        q = _quantity(f.name)
        k = MODEL_INPUTS.index(q)
        if k in columns:
            raise SimulationError(f"model has two factors for {q!r}: rename one")
        columns.append(k)
        if not f.unit.strip():
            # An undeclared unit is never guessed: d_min in mm vs m is exactly the
            # slip of the reference file (reference model §Units).
            raise SimulationError(
                f"{origin}: factor {f.name!r} declares no unit; set it in the model file "
                f"(e.g. {UNIT_EXAMPLES[q]}): drillrsm fit --factor NAME:LOW:HIGH:UNIT"
            )
        if not (slip and q == "dmin"):
            scales[k] = unit_scale(q, f.unit, f.name)
    return columns, scales


def factor_box(source: Any, units: str) -> dict[str, tuple[float, float]]:
    """The model's data box in the kernel's SI inputs: per kernel input its factor covers,
    (low, high) of that factor's range as the kernel's value that the model is fed at it
    (d_min in m; under ``units="metres"`` the published models' d_min range reads as m).

    >>> factor_box("eq6", "declared")["dmin"], factor_box("eq6", "metres")["dmin"]
    ((0.0, 0.03646), (0.0, 36.46))
    """
    model = resolve_model(source)
    columns, scales = _input_scales(model, units, f"model {model.response!r}")
    return {MODEL_INPUTS[k]: (float(f.low / scales[k]), float(f.high / scales[k]))
            for k, f in zip(columns, model.factors, strict=True)}


def no_model() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty model arrays (fixed values or no drag)."""
    return np.zeros((0, len(MODEL_INPUTS)), np.int64), np.zeros(0), np.zeros(N_MPAR)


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
