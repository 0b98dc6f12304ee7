"""A user's own compiled damping, drag or added-mass law, called inside the compiled kernel.

A fitted polynomial enters the kernel as arrays (:func:`drillstring.fluid.model_arrays`,
the default: one cached kernel for every model). A law that is not a polynomial — a
physics-based film-damping formula, say — enters as a :class:`FluidLaw`: any
numba-compiled function of up to five simulator quantities (by default d_min, τ, κ, ρ, v;
or the dimensionless groups of a coefficient model, :data:`drillstring.layout.QUANTITIES`,
each in the unit the law declares) returning ζ, R, F_a, C_m, C_v, m_a' or c' in its
declared output unit. It is compiled once as a C callback of
:data:`~drillstring.layout.LAW_SIGNATURE` and reaches the kernel as a function pointer
(``Model.laws``), so a new law compiles only itself, never the integrator.

Examples
--------
>>> import numba
>>> @numba.njit
... def film(d, tau, kappa, rho, v):
...     return 2.0 + 0.1 * d + 0.002 * rho
>>> law = FluidLaw(film, unit="%", units={"dmin": "mm"})
>>> law.parameters("damping")[L.M_SCALE:L.M_SCALE + 5].tolist()   # SI → declared unit
[1000.0, 1.0, 1.0, 1.0, 1.0]
>>> round(law.compiled()(36.46, 5.0, 1.0, 1000.0, 0.75), 9)   # as the kernel calls it
7.646
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from typing import Any

import numpy as np

from drillstring import layout as L
from drillstring.errors import SimulationError
from drillstring.fluid import model_block, response_kind, slots, unit_scale


@dataclass(frozen=True)
class FluidLaw:
    """``function(inputs…) → output`` for the lateral damping, the axial drag or the added mass.

    ``function``: a numba ``njit`` function (compiled here once per law as a C callback of
    :data:`~drillstring.layout.LAW_SIGNATURE`) or a ``numba.cfunc`` of that signature.
    ``unit``: the output unit — ``"%"`` or ``"1"`` (ζ, made a damper by the config's
    ζ convention) or ``"N·s/m"`` (R) for damping; ``"N"`` (F_a per element, upward) for
    drag; ``"1"`` (C_m) or ``"kg/m"`` (m_a') for the added mass; ``"1"`` (C_v) or
    ``"N·s/m^2"`` (c') for a coefficient model of the damping.
    ``inputs``: the simulator quantities the function takes, in order (at most
    :data:`~drillstring.layout.MODEL_SLOTS`; :data:`drillstring.layout.QUANTITIES`: d_min,
    τ, κ, ρ, v by default, or e.g. ``("radius_ratio", "gap_ratio", "stokes")``).
    ``units``: the unit each input is given in, by quantity; omitted ones are SI
    (:data:`drillstring.layout.INPUT_UNITS`).
    ``box``: the law's data range, (low, high) per input in its declared unit (all inputs or
    none): the simulator warns where it feeds the law an input outside it, naming the
    element, time and input (as for a fitted model's factors); ``response`` names the
    output in that warning.
    The preset's ``model_units`` (the reference file's d_min slip) applies to fitted
    models only: a law gets exactly the units it declares.
    """

    function: Any
    unit: str
    units: Mapping[str, str] = field(default_factory=dict)
    inputs: tuple[str, ...] = L.MODEL_INPUTS
    box: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    response: str = ""

    def __post_init__(self) -> None:
        known = tuple(L.INPUT_UNITS)
        unknown = sorted(set(self.units) - set(known)) + sorted(set(self.inputs) - set(known))
        if unknown:
            raise SimulationError(f"FluidLaw {self.name}: {unknown} are not simulator "
                                  f"inputs; use {list(known)}")
        object.__setattr__(self, "inputs", tuple(self.inputs))
        slots(self.inputs, f"FluidLaw {self.name}", reorder=False)
        object.__setattr__(self, "units", {**L.INPUT_UNITS, **self.units})
        if self.box and set(self.box) != set(self.inputs):
            raise SimulationError(f"FluidLaw {self.name}: box gives {sorted(self.box)}; give "
                                  f"(low, high) for every input {list(self.inputs)} or none")
        box = {q: (float(lo), float(hi)) for q, (lo, hi) in dict(self.box).items()}
        object.__setattr__(self, "box", box)

    @property
    def name(self) -> str:
        inner = getattr(self.function, "py_func", None) or getattr(self.function, "_pyfunc",
                                                                  self.function)
        return f"{getattr(inner, '__module__', '?')}.{getattr(inner, '__qualname__', inner)}"

    def to_dict(self) -> dict[str, Any]:
        """The config's JSON form (a law is code: named, not serialised)."""
        out = {"law": self.name, "unit": self.unit, "units": dict(self.units),
               "inputs": list(self.inputs)}
        if self.box:
            out["box"] = {q: list(b) for q, b in self.box.items()}
        return out

    def parameters(self, role: str) -> np.ndarray:
        """The kernel's model block ``mpar``: no transform, output kind, slots, scales and the
        box (none: its inputs are not range-checked)."""
        kind = response_kind(self.unit, role,
                             f"{role.replace('_', ' ')} law {self.name}: output unit")
        reduced, index = slots(self.inputs, f"FluidLaw {self.name}", reorder=False)
        order = L.MODEL_INPUTS if reduced else self.inputs
        scales = [unit_scale(q, self.units[q], f"{self.name} input {q!r}") for q in order]
        scales += [1.0] * (L.MODEL_SLOTS - len(scales))
        low, high = [np.inf] * L.MODEL_SLOTS, [-np.inf] * L.MODEL_SLOTS
        for k, q in enumerate(order):
            if q in self.box:
                low[k], high[k] = self.box[q]
        return model_block(kind, reduced, index, scales, low, high)

    def factors(self) -> tuple:
        """The box as ``rsm`` factors (name, low, high, unit), for the range warning."""
        from rsm.factors import Factor

        return tuple(Factor(q, *self.box[q], self.units[q]) for q in self.inputs if q in self.box)

    def compiled(self):
        """The law as a C callback of :data:`~drillstring.layout.LAW_SIGNATURE`."""
        return _callback(self.function, len(self.inputs))


@cache
def _callback(function, arity: int = L.MODEL_SLOTS):
    from numba import cfunc
    from numba.core.ccallback import CFunc
    from numba.core.dispatcher import Dispatcher
    from numba.core.errors import NumbaError

    if isinstance(function, CFunc):
        if function._sig != L.LAW_SIGNATURE:
            raise SimulationError(f"fluid law {function!r} has signature {function._sig}; "
                                  f"declare {L.LAW_SIGNATURE} (its five inputs)")
        return function
    if not isinstance(function, Dispatcher):
        raise SimulationError(
            f"fluid law {function!r} is not numba-compiled; decorate it with numba.njit (or "
            f"numba.cfunc('{L.LAW_SIGNATURE}')) so the kernel can call it")
    try:
        return cfunc(L.LAW_SIGNATURE)(_padded(function, arity))
    except NumbaError as exc:
        raise SimulationError(
            f"fluid law {function.py_func.__qualname__}: cannot be compiled as a function of "
            f"{arity} float inputs returning a float: {exc}") from exc


def _padded(function, arity: int):
    """``function`` of ``arity`` inputs as a function of the kernel's five (the rest unused)."""
    if arity == L.MODEL_SLOTS:
        return function.py_func
    from numba import njit

    inner = njit(function.py_func)
    takes = {1: lambda a, b, c, d, e: inner(a), 2: lambda a, b, c, d, e: inner(a, b),
             3: lambda a, b, c, d, e: inner(a, b, c), 4: lambda a, b, c, d, e: inner(a, b, c, d)}
    return takes[arity]
