"""A user's own compiled damping or drag law, called inside the compiled kernel.

A fitted polynomial enters the kernel as arrays (:func:`drillstring.fluid.model_arrays`,
the default: one cached kernel for every model). A law that is not a polynomial — a
physics-based film-damping formula, say — enters as a :class:`FluidLaw`: any
numba-compiled function of the five simulator quantities (d_min, τ, κ, ρ, v, each in the
unit the law declares) returning ζ, R or F_a in its declared output unit. It is compiled
once as a C callback of :data:`~drillstring.layout.LAW_SIGNATURE` and reaches the kernel
as a function pointer (``Model.laws``), so a new law compiles only itself, never the
integrator.

Examples
--------
>>> import numba
>>> @numba.njit
... def film(d, tau, kappa, rho, v):
...     return 2.0 + 0.1 * d + 0.002 * rho
>>> law = FluidLaw(film, unit="%", units={"dmin": "mm"})
>>> law.parameters("damping")[4:].tolist()   # SI → declared unit, per input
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
from drillstring.fluid import RESPONSE_KINDS, unit_scale


@dataclass(frozen=True)
class FluidLaw:
    """``function(d_min, τ, κ, ρ, v) → output`` for the lateral damping or the axial drag.

    ``function``: a numba ``njit`` function (compiled here once per law for
    :data:`~drillstring.layout.LAW_SIGNATURE`) or a ``numba.cfunc`` of that signature.
    ``unit``: the output unit — ``"%"`` or ``"1"`` (ζ, of C_c = 2√(m/C_S)),
    ``"N·s/m"`` (R) for damping; ``"N"`` (F_a per element, upward) for drag.
    ``units``: the unit each input is given in, by simulator quantity (``dmin``,
    ``tau``, ``kappa``, ``rho``, ``v``); omitted ones are SI
    (:data:`drillstring.layout.INPUT_UNITS`).
    The preset's ``model_units`` (the reference file's d_min slip) applies to fitted
    models only: a law gets exactly the units it declares.
    """

    function: Any
    unit: str
    units: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        unknown = sorted(set(self.units) - set(L.MODEL_INPUTS))
        if unknown:
            raise SimulationError(f"FluidLaw units: {unknown} are not simulator inputs; use "
                                  f"{list(L.MODEL_INPUTS)}")
        object.__setattr__(self, "units", {**L.INPUT_UNITS, **self.units})

    @property
    def name(self) -> str:
        inner = getattr(self.function, "py_func", None) or getattr(self.function, "_pyfunc",
                                                                  self.function)
        return f"{getattr(inner, '__module__', '?')}.{getattr(inner, '__qualname__', inner)}"

    def to_dict(self) -> dict[str, Any]:
        """The config's JSON form (a law is code: named, not serialised)."""
        return {"law": self.name, "unit": self.unit, "units": dict(self.units)}

    def parameters(self, role: str) -> np.ndarray:
        """The kernel's model block ``mpar``: no transform, output kind, input scales."""
        kinds = RESPONSE_KINDS[role]
        unit = self.unit.strip().lower().replace(" ", "")
        if unit not in kinds:
            raise SimulationError(f"{role} law {self.name}: output unit {self.unit!r}; "
                                  f"declare one of {list(kinds)}")
        mpar = np.zeros(L.N_MPAR)
        mpar[L.M_TRANSFORM] = L.TRANSFORM_CODES["none"]
        mpar[L.M_LAM] = 1.0
        mpar[L.M_OUT] = kinds[unit]
        for k, q in enumerate(L.MODEL_INPUTS):
            mpar[L.M_SCALE + k] = unit_scale(q, self.units[q], f"{self.name} input {q!r}")
        return mpar

    def compiled(self):
        """The law as a C callback of :data:`~drillstring.layout.LAW_SIGNATURE`."""
        return _callback(self.function)


@cache
def _callback(function):
    from numba import cfunc
    from numba.core.ccallback import CFunc
    from numba.core.dispatcher import Dispatcher
    from numba.core.errors import NumbaError

    if isinstance(function, CFunc):
        if function._sig != L.LAW_SIGNATURE:
            raise SimulationError(f"fluid law {function!r} has signature {function._sig}; "
                                  f"declare {L.LAW_SIGNATURE} (d_min, tau, kappa, rho, v)")
        return function
    if not isinstance(function, Dispatcher):
        raise SimulationError(
            f"fluid law {function!r} is not numba-compiled; decorate it with numba.njit (or "
            f"numba.cfunc('{L.LAW_SIGNATURE}')) so the kernel can call it")
    try:
        return cfunc(L.LAW_SIGNATURE)(function.py_func)
    except NumbaError as exc:
        raise SimulationError(
            f"fluid law {function.py_func.__qualname__}: cannot be compiled as "
            f"{L.LAW_SIGNATURE} (d_min, tau, kappa, rho, v -> float): {exc}") from exc

