"""Configuration of a drill-string simulation: frozen dataclasses, SI units throughout.

A :class:`StringConfig` holds everything a run needs; it is immutable, so a
sweep derives variants with :func:`apply_overrides` and hashes the canonical
``to_dict()`` form. Default field values are those of the reference 20-sim
file (spec ``drillstring-reference-model.md`` §1); the presets in
:mod:`drillstring.presets` choose the fluid models and the quirk switches.

Examples
--------
>>> cfg = StringConfig()
>>> cfg.geometry.n_elements, cfg.top_drive.speed
(22, 10.0)
>>> fast = apply_overrides(cfg, {"rpm": 60, "rho": 1200, "contact.stiffness": 2e6})
>>> round(fast.top_drive.speed, 4), fast.fluid.rho, fast.contact.stiffness
(6.2832, 1200.0, 2000000.0)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, is_dataclass, replace
from typing import Any

from drillstring.errors import SimulationError


@dataclass(frozen=True)
class Geometry:
    """Elements and wellbore. Lengths in m, mass in kg, volume in m³, gravity in m/s²."""

    n_elements: int = 22
    mass: float = 196.8
    length: float = 9.32
    r_pipe_outer: float = 0.04445
    r_pipe_inner: float = 0.0351
    r_upset_outer: float = 0.06354
    r_well: float = 0.1
    #: displaced volume per element for buoyancy U = V·ρ·g (set in the file's experiment XML)
    volume: float = 0.0252
    gravity: float = 9.8066


@dataclass(frozen=True)
class Compliance:
    """Joint compliances (m/N, rad/(N·m)) and the joint rotational damping R_CON (N·m·s/rad)."""

    axial: float = 1.90e-8
    bending: float = 1.45e-5
    shear: float = 2.37e-7
    #: the file's value is L/(E·J) with E used for G (spec §12-13)
    torsion: float = 1.20e-5
    joint_damping: float = 1.0e4


@dataclass(frozen=True)
class Contact:
    """Wellbore contact: penalty stiffness (N/m), wall damper R_WB (N·s/m) and the law.

    ``law``: ``"componentwise"`` (the file: sign vector with an axial part) or
    ``"radial"``. ``clearance``: ``"pipe"`` (r_w − r_pipe_outer, the file) or
    ``"upset"`` (r_w − r_upset_outer). ``wall_damping_always``: the file applies
    R_WB at every end point at all times; False applies it only in contact.
    """

    stiffness: float = 1.0e6
    wall_damping: float = 100.0
    law: str = "componentwise"
    clearance: str = "pipe"
    wall_damping_always: bool = True


@dataclass(frozen=True)
class Supports:
    """Top (inertial) and bottom support springs (N/m) and dampers (N·s/m).

    ``bottom_frame``: ``"body"`` (the file: the bottom spring rotates with the
    last element) or ``"inertial"``.
    """

    top_stiffness: float = 1.0e8
    top_damping: float = 1.0e6
    bottom_stiffness: float = 1.0e6
    bottom_damping: float = 1.0e6
    bottom_frame: str = "body"


@dataclass(frozen=True)
class TopDrive:
    """Ideal speed source with the file's PID (spec §6.1).

    ``speed`` is the set-point in rad/s (the file's 10 rad/s = 95.49 rpm);
    ``ramp`` the time (s) of a linear ramp from 0, 0 for the file's step.
    """

    speed: float = 10.0
    ramp: float = 0.0
    kp: float = 5.0
    tau_d: float = 0.1
    beta: float = 0.01
    tau_i: float = 0.1

    @property
    def rpm(self) -> float:
        return self.speed * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class Pulse:
    """Force pulse (N, inertial) at the centre of mass of ``element`` (1-based; 0 = none)."""

    element: int = 10
    start: float = 0.1
    stop: float = 0.2
    force: tuple[float, float, float] = (1.0e4, 1.0e4, 0.0)


@dataclass(frozen=True)
class Unbalance:
    """Weightless point mass (kg) on a spring (N/m) and damper (N·s/m) at element B end.

    ``element`` is 1-based (0 = none); the mass sits at body (radius, 0, +L/2).
    """

    element: int = 11
    mass: float = 100.0
    radius: float = 0.1
    stiffness: float = 1.0e7
    damping: float = 1.0e5


@dataclass(frozen=True)
class FluidInputs:
    """Drilling-fluid inputs over time: τ_y (Pa), κ (Pa·s^n), ρ (kg/m³), v (m/s).

    ``kind``: ``"constant"`` (the values ``tau``, ``kappa``, ``rho``, ``v``),
    ``"series"`` (``series`` rows ``(t, tau, kappa, rho, v)``, linear
    interpolation, held at the ends; build from a DataFrame with
    :func:`drillstring.fluid.series_inputs`) or ``"noise"`` (the reference's
    |linearly interpolated uniform noise| with ``amplitudes``, knot
    ``frequencies`` in Hz and ``seeds``; equal seeds give equal normalised
    draws, as in 20-sim).
    """

    kind: str = "constant"
    tau: float = 5.0
    kappa: float = 1.0
    rho: float = 1000.0
    v: float = 0.75
    amplitudes: tuple[float, float, float, float] = (10.0, 2.0, 1500.0, 1.5)
    frequencies: tuple[float, float, float, float] = (0.75, 1.5, 1.0, 2.0)
    seeds: tuple[int, int, int, int] = (5, 1, 1000, 1)
    series: tuple[tuple[float, float, float, float, float], ...] | None = None


@dataclass(frozen=True)
class FluidModels:
    """Lateral damping, axial drag and buoyancy (spec §8).

    ``damping``: ``"fixed"`` (``damping_value`` = R in N·s/m), ``"zeta"``
    (``damping_value`` = ζ in percent of C_c = 2√(m/C_S)) or ``"model"``
    (``damping_model``: an ``rsm.ResponseModel``, a model JSON path, a
    generated module or a compiled closure; see :mod:`drillstring.fluid`).
    ``drag_model``: None or a model of F_a (N per element).
    ``model_units``: ``"metres"`` feeds d_min in m whatever the model declares
    (the file's slip, spec §8.5); ``"declared"`` converts every input to the
    unit the model declares. ``dmin``: ``"signed"`` (the file's x/y
    displacement gap) or ``"radial"``. ``drag_guard``: cap on |F_a| in N
    (None = no guard, the pole P = 0 can blow the run up).
    """

    damping: str = "fixed"
    damping_value: float = 1.0e4
    damping_model: Any = None
    drag_model: Any = None
    buoyancy: bool = False
    model_units: str = "metres"
    dmin: str = "signed"
    drag_guard: float | None = None


@dataclass(frozen=True)
class StringConfig:
    """A complete simulation set-up.

    ``t_end`` (s) is the default simulated time and ``output_rate`` (Hz) the
    sampling of the saved signals. ``preset`` names where it came from.
    """

    geometry: Geometry = field(default_factory=Geometry)
    compliance: Compliance = field(default_factory=Compliance)
    contact: Contact = field(default_factory=Contact)
    supports: Supports = field(default_factory=Supports)
    top_drive: TopDrive = field(default_factory=TopDrive)
    pulse: Pulse = field(default_factory=Pulse)
    unbalance: Unbalance = field(default_factory=Unbalance)
    fluid: FluidInputs = field(default_factory=FluidInputs)
    models: FluidModels = field(default_factory=FluidModels)
    t_end: float = 100.0
    output_rate: float = 100.0
    preset: str = "custom"

    def to_dict(self) -> dict:
        """Canonical JSON-able form (models as their JSON dict, path or name)."""
        return _to_jsonable(self)


def _to_jsonable(obj: Any) -> Any:
    if is_dataclass(obj) and not isinstance(obj, type):
        if hasattr(obj, "to_dict") and not isinstance(obj, StringConfig):
            return obj.to_dict()
        return {f.name: _to_jsonable(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, tuple | list):
        return [_to_jsonable(x) for x in obj]
    if obj is None or isinstance(obj, bool | int | float | str):
        return obj
    if hasattr(obj, "__fspath__"):
        return str(obj)
    if hasattr(obj, "__name__"):
        return f"<{type(obj).__name__} {obj.__name__}>"
    return repr(obj)


#: Short override names → (dotted path, converter from the given value).
SHORT_NAMES: dict[str, tuple[str, Any]] = {
    "rpm": ("top_drive.speed", lambda x: float(x) * 2.0 * math.pi / 60.0),
    "omega": ("top_drive.speed", float),
    "ramp": ("top_drive.ramp", float),
    "tau": ("fluid.tau", float),
    "kappa": ("fluid.kappa", float),
    "rho": ("fluid.rho", float),
    "v": ("fluid.v", float),
    "t_end": ("t_end", float),
    "output_rate": ("output_rate", float),
    "n_elements": ("geometry.n_elements", int),
    "zeta": ("models.damping_value", float),
    "damping_r": ("models.damping_value", float),
    "buoyancy": ("models.buoyancy", bool),
    "kw": ("contact.stiffness", float),
    "unbalance_mass": ("unbalance.mass", float),
    "pulse_element": ("pulse.element", int),
}
_FLUID_SHORT = {"tau", "kappa", "rho", "v"}


def apply_overrides(config: StringConfig, mapping: Mapping[str, Any]) -> StringConfig:
    """A new config with the given values replaced.

    Keys are short names (:data:`SHORT_NAMES`: ``rpm``, ``rho``, ``tau``,
    ``kappa``, ``v``, ``t_end``, ``zeta``, ``damping_r``, …) or dotted paths to
    any field (``"contact.stiffness"``). Setting a fluid input by short name
    makes the fluid inputs constant; ``zeta`` / ``damping_r`` select fixed ζ /
    fixed R damping.

    Examples
    --------
    >>> c = apply_overrides(StringConfig(), {"zeta": 17.35})
    >>> c.models.damping, c.models.damping_value
    ('zeta', 17.35)
    """
    for key, value in mapping.items():
        if key in SHORT_NAMES:
            path, convert = SHORT_NAMES[key]
            try:
                value = convert(value)
            except (TypeError, ValueError) as exc:
                raise SimulationError(
                    f"override {key!r}: cannot convert {value!r} ({exc}); give a number"
                ) from exc
            config = _set(config, path.split("."), value, key)
            if key in _FLUID_SHORT:
                config = _set(config, ["fluid", "kind"], "constant", key)
            elif key == "zeta":
                config = _set(config, ["models", "damping"], "zeta", key)
            elif key == "damping_r":
                config = _set(config, ["models", "damping"], "fixed", key)
        else:
            config = _set(config, key.split("."), value, key)
    return config


def _set(obj: Any, path: list[str], value: Any, key: str) -> Any:
    if not is_dataclass(obj):
        raise SimulationError(f"override {key!r}: {path[0]!r} is not a section of the config")
    names = {f.name: f for f in fields(obj)}
    head = path[0]
    if head not in names:
        raise SimulationError(
            f"override {key!r}: unknown field {head!r} in {type(obj).__name__}; valid: "
            f"{sorted(names)}; short names: {sorted(SHORT_NAMES)}"
        )
    if len(path) > 1:
        return replace(obj, **{head: _set(getattr(obj, head), path[1:], value, key)})
    current = getattr(obj, head)
    if is_dataclass(current) and not isinstance(value, type(current)):
        raise SimulationError(f"override {key!r}: {head!r} is a section; set its fields")
    if isinstance(current, float) and isinstance(value, int | float) and not isinstance(
            value, bool):
        value = float(value)
    elif isinstance(current, tuple) and isinstance(value, list):
        value = tuple(value)
    return dataclasses.replace(obj, **{head: value})
