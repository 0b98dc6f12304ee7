"""Configuration of a drill-string simulation: frozen dataclasses, SI units throughout.

A :class:`StringConfig` holds everything a run needs; it is immutable, so a
sweep derives variants with :func:`apply_overrides` and hashes the canonical
``to_dict()`` form. Default field values are those of the reference 20-sim
file (reference model ``drillstring/docs/reference-model.md`` §Parameters); the presets in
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
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any

from drillstring import layout
from drillstring.checks import check_field as _check
from drillstring.errors import SimulationError
from drillstring.geometry import (
    PAPER_WELLBORE,
    REFERENCE_2022_UNIT,
    PipeUnit,
    StringSection,
    Wellbore,
)
from rsm.units import pretty

#: Allowed values of the string-valued fields, in the kernel's code order
#: (:mod:`drillstring.layout`: a choice's code is its index here).
CHOICES = {
    ("contact", "law"): ("componentwise", "radial"),
    ("contact", "clearance"): ("pipe", "upset"),
    ("supports", "bottom_frame"): ("body", "inertial"),
    ("fluid", "kind"): ("constant", "series", "noise"),
    ("models", "damping"): ("fixed", "zeta", "model", "coefficient"),
    ("models", "dmin"): ("signed", "radial"),
    ("models", "model_units"): ("metres", "declared"),
    ("models", "zeta_convention"): ("critical-shear", "unit"),
}


def _choose(section: str, obj: Any, name: str) -> None:
    """Raise :class:`SimulationError` unless ``obj.name`` is one of :data:`CHOICES`."""
    allowed = CHOICES[section, name]
    value = getattr(obj, name)
    if value not in allowed:
        raise SimulationError(f"{section}.{name} = {value!r}: use one of {list(allowed)}")


def choice_code(section: str, name: str, value: str) -> int:
    """The kernel code of a validated choice (its index in :data:`CHOICES`).

    >>> choice_code("contact", "law", "radial")
    1
    """
    return CHOICES[section, name].index(value)


@dataclass(frozen=True)
class Geometry:
    """The string's elements and the wellbore.

    ``n_elements`` identical units (:class:`drillstring.geometry.PipeUnit`: pipe body,
    tool joint, length, mass, E) in a ``wellbore``; the defaults are the reference 20-sim
    file's (:data:`drillstring.geometry.REFERENCE_2022_UNIT`, r_w = 0.1 m). ``volume`` is
    the displaced volume per element for buoyancy U = V·ρ·g, m³ (set in the file's
    experiment XML), ``gravity`` in m/s².

    ``sections`` makes a string of several units, top to bottom
    (:class:`drillstring.geometry.StringSection`: drill pipe over heavy-weight pipe over
    collars, each in its own wellbore or this one); ``n_elements`` is then their total.
    Every element is ``unit.length_m`` long (:attr:`length_m`, the discretisation) and has
    its own unit's mass per length, radii and bore; ``compliance`` is ``unit``'s joints',
    scaled for other units (:func:`drillstring.build.joint_stiffnesses`).
    """

    n_elements: int = 22
    unit: PipeUnit = REFERENCE_2022_UNIT
    wellbore: Wellbore = PAPER_WELLBORE
    volume: float = 0.0252
    gravity: float = 9.8066
    sections: tuple[StringSection, ...] = ()

    def __post_init__(self) -> None:
        _check("geometry", self, "n_elements", "", 2, integer=True,
               why="joints sit between elements; the string needs at least 2")
        if not isinstance(self.unit, PipeUnit) or not isinstance(self.wellbore, Wellbore):
            raise SimulationError("geometry.unit must be a drillstring.geometry.PipeUnit and "
                                  "geometry.wellbore a drillstring.geometry.Wellbore")
        self.wellbore.check_fits(self.unit, "geometry.wellbore")
        _check("geometry", self, "volume", "m³")
        _check("geometry", self, "gravity", "m/s²")
        object.__setattr__(self, "sections", tuple(self.sections))
        for i, section in enumerate(self.sections):
            if not isinstance(section, StringSection):
                raise SimulationError(f"geometry.sections[{i}] = {section!r}: give a "
                                      "drillstring.geometry.StringSection(unit, count)")
            (section.wellbore or self.wellbore).check_fits(
                section.unit, f"geometry.sections[{i}].wellbore")
        total = sum(int(section.count) for section in self.sections)
        if self.sections and total != self.n_elements:
            raise SimulationError(
                f"geometry.n_elements = {self.n_elements} but geometry.sections hold {total} "
                f"elements; set n_elements to {total}")

    @property
    def length_m(self) -> float:
        """The elements' length (m): the unit's."""
        return self.unit.length_m

    def element_units(self) -> tuple[tuple[PipeUnit, Wellbore], ...]:
        """Each element's unit and wellbore, top to bottom."""
        if not self.sections:
            return ((self.unit, self.wellbore),) * int(self.n_elements)
        return tuple((section.unit, section.wellbore or self.wellbore)
                     for section in self.sections for _ in range(int(section.count)))


@dataclass(frozen=True)
class Compliance:
    """Joint compliances (m/N, rad/(N·m)) and the joint rotational damping R_CON (N·m·s/rad)."""

    axial: float = 1.90e-8
    bending: float = 1.45e-5
    shear: float = 2.37e-7
    #: the file's value is L/(E·J) with E used for G (reference model §Quirks 13)
    torsion: float = 1.20e-5
    joint_damping: float = 1.0e4

    def __post_init__(self) -> None:
        for name, unit in (("axial", "m/N"), ("bending", "rad/(N·m)"), ("shear", "m/N"),
                           ("torsion", "rad/(N·m)")):
            _check("compliance", self, name, unit, positive=True,
                   why="a joint's stiffness is 1/compliance")
        _check("compliance", self, "joint_damping", "N·m·s/rad",
               why="a negative damper is an energy source")


@dataclass(frozen=True)
class Contact:
    """Wellbore contact: penalty stiffness (N/m), wall damper R_WB (N·s/m) and the law.

    ``law``: ``"componentwise"`` (the file: sign vector with an axial part) or
    ``"radial"``. ``clearance``: ``"pipe"`` (r_w − pipe-body radius, the file) or
    ``"upset"`` (r_w − tool-joint radius). ``wall_damping_always``: the file applies
    R_WB at every end point at all times; False applies it only in contact.
    """

    stiffness: float = 1.0e6
    wall_damping: float = 100.0
    law: str = "componentwise"
    clearance: str = "pipe"
    wall_damping_always: bool = True

    def __post_init__(self) -> None:
        _choose("contact", self, "law")
        _choose("contact", self, "clearance")
        _check("contact", self, "stiffness", "N/m", positive=True)
        _check("contact", self, "wall_damping", "N·s/m",
               why="a negative damper is an energy source")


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

    def __post_init__(self) -> None:
        _choose("supports", self, "bottom_frame")
        for end in ("top", "bottom"):
            _check("supports", self, f"{end}_stiffness", "N/m", positive=True)
            _check("supports", self, f"{end}_damping", "N·s/m",
                   why="a negative damper is an energy source")


@dataclass(frozen=True)
class TopDrive:
    """Ideal speed source with the file's PID (reference model §Top drive).

    ``speed`` is the set-point in rad/s (the file's 10 rad/s = 95.49 rpm);
    ``ramp`` the time (s) of a linear ramp from 0, 0 for the file's step.
    """

    speed: float = 10.0
    ramp: float = 0.0
    kp: float = 5.0
    tau_d: float = 0.1
    beta: float = 0.01
    tau_i: float = 0.1

    def __post_init__(self) -> None:
        _check("top_drive", self, "speed", "rad/s", -math.inf)
        _check("top_drive", self, "ramp", "s")
        _check("top_drive", self, "kp", "")
        for name in ("tau_d", "beta", "tau_i"):
            _check("top_drive", self, name, "s" if name != "beta" else "", positive=True)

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

    def __post_init__(self) -> None:
        _check("pulse", self, "element", "", integer=True, why="1-based, 0 = none")
        _check("pulse", self, "start", "s")
        _check("pulse", self, "stop", "s", self.start, why="the pulse ends after it starts")
        if len(self.force) != 3 or not all(isinstance(f, int | float) and math.isfinite(f)
                                           for f in self.force):
            raise SimulationError(f"pulse.force = {self.force!r}: give three finite "
                                  "components (Fx, Fy, Fz) in N")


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

    def __post_init__(self) -> None:
        _check("unbalance", self, "element", "", integer=True, why="1-based, 0 = none")
        _check("unbalance", self, "mass", "kg")
        _check("unbalance", self, "radius", "m")
        _check("unbalance", self, "stiffness", "N/m", positive=True)
        _check("unbalance", self, "damping", "N·s/m", why="a negative damper is an energy source")


#: SI unit of each fluid input (τ_y, κ, ρ, v), as printed in messages.
FLUID_UNITS = {name: pretty(unit) for name, unit in layout.FLUID_UNITS.items()}
FLUID_WHY = "yield stress, consistency, density and flow speed are non-negative"


@dataclass(frozen=True)
class FluidInputs:
    """Drilling-fluid inputs over time: τ_y (Pa), κ (Pa·s^n), ρ (kg/m³), v (m/s).

    ``kind``: ``"constant"`` (the values ``tau``, ``kappa``, ``rho``, ``v``),
    ``"series"`` (``series`` rows ``(t, tau, kappa, rho, v)``, linear
    interpolation, held at the ends; build from a DataFrame with
    :func:`drillstring.fluid.series_inputs`) or ``"noise"`` (the reference's
    |linearly interpolated uniform noise| with ``amplitudes``, knot
    ``frequencies`` in Hz and ``seeds``; equal seeds give equal normalised
    draws, as in 20-sim). ``flow_index`` is the Herschel–Bulkley n of τ = τ_y + κ·γ̇ⁿ
    (dimensionless; the case study's 0.7, paper §2.1.1), used only for the apparent
    viscosity of a coefficient model's Stokes number
    (:func:`drillstring.kernel.fluid.apparent_viscosity`).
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
    flow_index: float = 0.7

    def __post_init__(self) -> None:
        _choose("fluid", self, "kind")
        _check("fluid", self, "flow_index", "", positive=True,
               why="the flow-behaviour index n of τ = τ_y + κ·γ̇ⁿ")
        for name, unit in FLUID_UNITS.items():
            _check("fluid", self, name, unit, why=FLUID_WHY)
        for i, row in enumerate(self.series or ()):
            values = dict(zip(FLUID_UNITS, tuple(row)[1:]))
            for name, unit in FLUID_UNITS.items():
                value = values.get(name)
                if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                    raise SimulationError(
                        f"fluid.series row {i} (t = {row[0] if len(row) else '?'}): {name} = "
                        f"{value!r} is not physical: allowed a finite number >= 0 {unit} "
                        f"({FLUID_WHY})")


@dataclass(frozen=True)
class FluidModels:
    """Lateral damping and added mass, axial drag and buoyancy (reference model §Fluid).

    ``damping``: ``"fixed"`` (``damping_value`` = R in N·s/m), ``"zeta"``
    (``damping_value`` = ζ in percent), ``"model"`` (``damping_model`` of ζ in % or 1,
    or of R in N·s/m: an ``rsm.ResponseModel``, a model JSON path, a generated module
    or a compiled closure, see :mod:`drillstring.fluid`; or a user's own compiled law,
    :class:`drillstring.fluid_law.FluidLaw`) or ``"coefficient"`` (``damping_model`` of
    the damping coefficient C_v, unit ``1``, with c' = ρπa²ωC_v, or of c' in N·s/m²;
    R = c'·L). A ζ becomes a damper by ``zeta_convention``
    (:mod:`drillstring.zeta_convention`): ``"critical-shear"``, the reference file's
    C_c = 2√(m/C_S), or ``"unit"``, the pipe unit's c' = 2ζ·ω_wet·(m' + m_a'). ζ above
    100 % (an overdamped section) is simulated as it is.
    ``added_mass``: None (the file: no fluid inertia), ``"potential"`` (the bore's fluid
    and the potential-flow concentric C_m = (b² + a²)/(b² − a²)) or a model (or law) of
    C_m (unit ``1``, m_a' = ρπa²C_m) or of m_a' in kg/m, entering each element's lateral
    mass m + M_a and, with ``strip_rotation``, its lateral rotary inertia (+M_a·L²/12; a
    damper per length then also damps the lateral rotation by R·L²/12, the strip
    integral over the element). ``coefficient_frequency``: the frequency (Hz) at which a
    coefficient model's C_v and Stokes number are taken; None: each element's unit wet
    first-mode frequency (:mod:`drillstring.kernel.fluid_force`). ``coefficient_amplitude``:
    the lateral oscillation amplitude (m) whose squeeze-flow shear rate sets the apparent
    viscosity of the CFD coefficient models' groups (``log_stokes``, ``plastic``,
    :mod:`drillstring.cfd.groups`; 0.5 mm, the paper's section study).
    ``drag_model``: None or a model (or law) of F_a (N per element).
    ``model_units``: ``"declared"`` converts every input to the unit the model declares;
    ``"metres"`` does too, except that the published Eq. 6 and Eq. 7 get d_min in m (the
    file's slip, reference model §Units): any other model is fed its declared units, so no
    setting makes a 1000× slip of a user's model. ``dmin``: ``"signed"`` (the file's x/y
    displacement gap) or ``"radial"``. ``drag_guard``: cap on |F_a| in N
    (None = no guard, the pole P = 0 can blow the run up). ``damping_floor``:
    lower bound on the lateral damper R of every element in N·s/m, for every
    ``damping`` kind (None = no floor, the file: a fitted model extrapolated
    outside its data can return R < 0, a damper that pumps energy into the
    string); stored as a float.

    Examples
    --------
    >>> FluidModels(damping_floor=0).damping_floor
    0.0
    >>> FluidModels(damping_floor=-1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    drillstring.errors.SimulationError: models.damping_floor = -1.0 N·s/m is not physical: ...
    """

    damping: str = "fixed"
    damping_value: float = 1.0e4
    damping_model: Any = None
    drag_model: Any = None
    buoyancy: bool = False
    model_units: str = "metres"
    dmin: str = "signed"
    drag_guard: float | None = None
    damping_floor: float | None = None
    added_mass: Any = None
    zeta_convention: str = "critical-shear"
    strip_rotation: bool = True
    coefficient_frequency: float | None = None
    coefficient_amplitude: float = 5.0e-4

    def __post_init__(self) -> None:
        for name in ("damping", "dmin", "model_units", "zeta_convention"):
            _choose("models", self, name)
        if self.damping == "fixed":
            _check("models", self, "damping_value", "N·s/m",
                   why="fixed R; a negative damper is an energy source")
        elif self.damping == "zeta":
            _check("models", self, "damping_value", "%",
                   why="fixed ζ in percent; a negative ζ is an energy source")
        if self.coefficient_frequency is not None:
            _check("models", self, "coefficient_frequency", "Hz", positive=True,
                   why="None for each element's unit wet frequency")
        _check("models", self, "coefficient_amplitude", "m", positive=True,
               why="the lateral amplitude of the coefficient models' shear rate")
        if self.drag_guard is not None:
            _check("models", self, "drag_guard", "N", positive=True,
                   why="cap on |F_a|; None for no guard")
        if self.damping_floor is not None:
            _check("models", self, "damping_floor", "N·s/m",
                   why="lower bound on the lateral damper R; None for no floor")
        # one canonical form: an override of 500 and a preset's 500.0 hash alike (sweep keys)
        for name in ("drag_guard", "damping_floor", "coefficient_frequency",
                     "coefficient_amplitude"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, float(getattr(self, name)))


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

    def __post_init__(self) -> None:
        _check("config", self, "t_end", "s", positive=True)
        _check("config", self, "output_rate", "Hz", positive=True)

    def to_dict(self) -> dict[str, Any]:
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
_DAMPING_SHORT = {"zeta": "zeta", "damping_r": "fixed"}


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
            if key in _DAMPING_SHORT:
                # kind and value change together: R = 5e4 N·s/m is no valid ζ in percent
                models = _replace(config.models, key, damping=_DAMPING_SHORT[key],
                                  damping_value=value)
                config = _replace(config, key, models=models)
                continue
            config = _set(config, path.split("."), value, key)
            if key in _FLUID_SHORT:
                config = _set(config, ["fluid", "kind"], "constant", key)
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
        return _replace(obj, key, **{head: _set(getattr(obj, head), path[1:], value, key)})
    current = getattr(obj, head)
    if is_dataclass(current) and not isinstance(value, type(current)):
        raise SimulationError(f"override {key!r}: {head!r} is a section; set its fields")
    if isinstance(current, float) and isinstance(value, int | float) and not isinstance(
            value, bool):
        value = float(value)
    elif isinstance(current, tuple) and isinstance(value, list):
        value = tuple(value)
    return _replace(obj, key, **{head: value})


def _replace(obj: Any, key: str, **changes: Any) -> Any:
    """``dataclasses.replace`` whose range errors name the override that caused them."""
    try:
        return dataclasses.replace(obj, **changes)
    except SimulationError as exc:
        raise SimulationError(f"override {key!r}: {exc}") from exc
