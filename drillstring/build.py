"""Build the kernel's immutable :class:`~drillstring.layout.Model` from a config (Python).

:func:`build_model` flattens a :class:`~drillstring.StringConfig` once;
:meth:`KernelModel.data` allocates the :class:`~drillstring.layout.Data` the
kernel writes (one per run, or per thread).

Examples
--------
>>> from drillstring.config import StringConfig
>>> km = build_model(StringConfig(), t_end=1.0)
>>> km.n_states, len(km.signal_names)
(402, 517)
>>> km.model.par.flags.writeable
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from drillstring import fluid
from drillstring import layout as L
from drillstring.config import StringConfig, choice_code
from drillstring.errors import SimulationError
from drillstring.fluid_law import FluidLaw
from drillstring.kernel.banded import band_storage
from drillstring.kernel.fluid_force import fluid_point
from drillstring.zeta_convention import file_critical_damping


@dataclass(frozen=True)
class KernelModel:
    """The compiled kernel's :class:`~drillstring.layout.Model` plus the names of its
    states and signals and the breakpoints (s) the integrator steps onto."""

    model: L.Model
    state_names: tuple[str, ...]
    signal_names: tuple[str, ...]
    breakpoints: tuple[float, ...]
    #: The compiled laws whose addresses ``model.laws`` holds (kept alive with the model).
    callbacks: tuple = ()
    #: The fluid models as resolved once for the kernel's arrays, by
    #: :data:`~drillstring.layout.ROLES` (``rsm.ResponseModel``; None for none, a fixed
    #: value, the potential-flow added mass or a compiled law).
    fluid_models: tuple = (None, None, None)

    @property
    def damping_model(self):
        """The damping model as resolved for ``model.damping_*`` (None if none)."""
        return self.fluid_models[L.LAW_DAMPING]

    @property
    def n_states(self) -> int:
        return len(self.state_names)

    @property
    def par(self) -> np.ndarray:
        return self.model.par

    @property
    def lay(self) -> np.ndarray:
        return self.model.lay

    def data(self, n_out: int = 0, signals: bool = False, kl: int = 0,
             ku: int = 0) -> L.Data:
        """Zeroed :class:`~drillstring.layout.Data` for this model.

        ``n_out`` output intervals of contact totals, room for the derived signals when
        ``signals``, band Jacobian storage for ``kl``/``ku`` off-diagonals.
        """
        n, n_elem, m = self.n_states, int(self.lay[L.LAY_N]), self.model
        poly = max(_degree(m.damping_exps, m.damping_mpar), _degree(m.drag_exps, m.drag_mpar),
                   _degree(m.added_mass_exps, m.added_mass_mpar)) + 1
        return L.Data(
            y=np.zeros(n), f=np.zeros(n), wk=np.zeros((n_elem, L.N_SLOTS, 3)),
            scratch=np.zeros((L.N_SCRATCH, max(3, len(L.QUANTITIES_KEY), poly))),
            sig=np.zeros(len(self.signal_names) if signals else 0),
            contact_start=np.zeros((2, 2 * n_elem)),
            fluid=np.zeros((n_elem, L.N_FLUID_SIGNALS)),
            quantities=np.zeros((n_elem, L.N_QUANTITIES)),
            section_models=np.zeros((n_elem, len(L.ROLES))),
            contacts=np.zeros((n_out, L.N_CONTACT_TOTALS)),
            ranges=np.zeros((len(L.ROLES), L.MODEL_SLOTS, L.N_RANGE)), st=np.zeros(L.N_ST),
            buf=np.zeros((L.N_BUF, n)), jb=np.zeros((n, kl + ku + 1)),
            lu=band_storage(n, kl, ku))

    def damping(self, d: float, tau: float, kappa: float, rho: float, v: float,
                element: int = 1) -> float:
        """Lateral damper R (N·s/m) the kernel applies to ``element`` (1-based) at gap ``d``
        (m) and fluid inputs τ (Pa), κ (Pa·s^n), ρ (kg/m³), v (m/s): the fixed value, fixed
        ζ or model, raised to the floor (reference model §Fluid damping)."""
        return fluid_point(d, tau, kappa, rho, v, self._element(element), self.model,
                           self.data())[0]

    def drag(self, d: float, tau: float, kappa: float, rho: float, v: float,
             element: int = 1) -> float:
        """Upward axial drag F_a (N) on ``element`` (1-based), guard included."""
        return fluid_point(d, tau, kappa, rho, v, self._element(element), self.model,
                           self.data())[1]

    def _element(self, number: int) -> int:
        n = int(self.lay[L.LAY_N])
        if not 1 <= number <= n:
            raise SimulationError(f"element {number}: give 1..{n}")
        return number - 1


def _degree(exps: np.ndarray, mpar: np.ndarray) -> int:
    """Highest power of d_min in a reduced model's exponent matrix (0 for an empty model or
    one the kernel does not reduce in d_min)."""
    return int(exps[:, 0].max()) if exps.shape[0] and mpar[L.M_REDUCED] != 0.0 else 0


def _fluid_model(source, units: str, role: str) -> tuple[tuple, object, object]:
    """(exps, coefs, mpar), the law and the resolved model of a model source: a
    :class:`FluidLaw` keeps empty polynomial arrays and its compiled callback, anything
    else is resolved once (:func:`drillstring.fluid.resolve_model`) into the arrays."""
    if isinstance(source, FluidLaw):
        exps, coefs, _ = fluid.no_model()
        # a law with a data box is range-checked like a model: its factors for the warning
        boxed = SimpleNamespace(factors=source.factors(), response=source.response
                                or source.name, law=True) if source.box else None
        return (exps, coefs, source.parameters(role)), source.compiled(), boxed
    model = fluid.resolve_model(source)
    return fluid.model_arrays(model, units, role), None, model


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


def _element(number: int, n: int, name: str) -> int:
    if not 0 <= number <= n:
        raise SimulationError(f"{name} = {number}: give an element 1..{n}, or 0 for none")
    return number - 1


def critical_damping(config: StringConfig) -> float:
    """The file's "critical damping" C_c = 2·sqrt(k_shear·m) in N·s/m.

    Reference model §Damping, §Quirks 14; the convention is :mod:`drillstring.zeta_convention`'s.
    """
    return file_critical_damping(config.geometry.unit.mass_kg, config.compliance.shear)


def element_sections(config: StringConfig) -> np.ndarray:
    """``Model.elem``: each element's section (:data:`~drillstring.layout.ELEMENT_PARAMETERS`).

    Every element is ``geometry.length_m`` long (the string's discretisation, the unit's
    length) and takes its own unit's mass per length, radii and bore, in its own wellbore
    (:meth:`drillstring.config.Geometry.element_units`); its buoyancy volume scales the
    configured one with the mass per length (the same steel). The pipe unit's stiffness per
    length k' of its first clamped–clamped mode (:meth:`drillstring.beam.ClampedUnit`) turns
    a unit's ζ into a damper (``zeta_convention="unit"``) and sets the unit's wet frequency
    of a coefficient model.
    """
    from drillstring.beam import ClampedUnit

    g, ct, mo = config.geometry, config.contact, config.models
    length, reference = g.length_m, g.unit
    clear = choice_code("contact", "clearance", ct.clearance)
    # d_min uses one clearance: the file's upset radius unless contact says otherwise
    fluid_joint = ct.clearance == "upset" or mo.dmin == "signed"
    rows = []
    for unit, wellbore in g.element_units():
        body, b = unit.body, wellbore.radius_m
        # the unit's own mass when it is an element long (bit for bit the file's 196.8 kg)
        mass = unit.mass_kg if unit.length_m == length else unit.mass_per_length_kg_m * length
        a = unit.outer_radius_m if fluid_joint else body.outer_radius_m
        row = np.zeros(L.N_EPAR)
        row[L.EP_M] = mass
        row[L.EP_IXX] = mass * length ** 2 / 12.0
        row[L.EP_IZZ] = 0.5 * mass * (body.inner_radius_m ** 2 + body.outer_radius_m ** 2)
        row[L.EP_VOLUME] = g.volume if unit == reference else \
            g.volume * unit.mass_per_length_kg_m / reference.mass_per_length_kg_m
        row[L.EP_CW] = b - (body.outer_radius_m, unit.outer_radius_m)[clear]
        row[L.EP_FLUID_CLEARANCE] = b - a
        row[L.EP_RADIUS], row[L.EP_WELL] = a, b
        row[L.EP_BORE] = body.bore_area_m2
        row[L.EP_POTENTIAL] = math.pi * a * a * (b * b + a * a) / (b * b - a * a)
        row[L.EP_CC] = file_critical_damping(mass, config.compliance.shear)
        row[L.EP_KUNIT] = ClampedUnit(unit, wellbore).stiffness_per_length
        row[L.EP_FREQUENCY] = mo.coefficient_frequency or 0.0
        rows.append(row)
    return np.array(rows)


def joint_stiffnesses(config: StringConfig) -> np.ndarray:
    """``Model.joints``: each joint's springs and dampers
    (:data:`~drillstring.layout.JOINT_PARAMETERS`).

    ``compliance`` is that of ``geometry.unit``'s joints (the reference file's); a joint
    between other units scales each stiffness by the section property it stands for —
    E·A (axial), E·I (bending and shear), E·J (torsion) of the pipe bodies — the two
    half-elements in series (the harmonic mean of the two ratios).
    """
    g, c = config.geometry, config.compliance
    units = [unit for unit, _ in g.element_units()]
    joints = np.zeros((len(units) - 1, L.N_JPAR))
    joints[:, L.JP_KS] = 1.0 / c.shear
    joints[:, L.JP_KA] = 1.0 / c.axial
    joints[:, L.JP_KB] = 1.0 / c.bending
    joints[:, L.JP_KT] = 1.0 / c.torsion
    joints[:, L.JP_RB] = c.joint_damping
    joints[:, L.JP_RT] = c.joint_damping

    def properties(unit) -> np.ndarray:
        body = unit.body
        area = math.pi * (body.outer_radius_m ** 2 - body.inner_radius_m ** 2)
        return unit.youngs_modulus_pa * np.array([area, body.polar_moment_m4 / 2.0,
                                                  body.polar_moment_m4])

    ref = properties(g.unit)
    for j, (upper, lower) in enumerate(zip(units[:-1], units[1:])):
        if upper == g.unit and lower == g.unit:
            continue
        ratio = 2.0 / (ref / properties(upper) + ref / properties(lower))
        joints[j, L.JP_KA] *= ratio[0]
        joints[j, L.JP_KS] *= ratio[1]
        joints[j, L.JP_KB] *= ratio[1]
        joints[j, L.JP_KT] *= ratio[2]
    return joints


def build_model(config: StringConfig, t_end: float) -> KernelModel:
    """Flatten ``config`` (fluid inputs generated up to ``t_end`` s)."""
    g, ct = config.geometry, config.contact
    s, td, pu, ub, mo = (config.supports, config.top_drive, config.pulse, config.unbalance,
                         config.models)
    # Ranges and choices are checked once, where the config is built (drillstring.config:
    # n_elements an integer >= 2; mass, length, the four compliances, beta, tau_d, tau_i
    # finite and > 0; element numbers >= 0; every string field one of config.CHOICES). Only
    # what one field cannot know is checked here, because overrides are applied one field
    # at a time: element numbers against n and the combinations below.
    n = int(g.n_elements)
    if td.kp / td.beta == 1.0:
        raise SimulationError("top_drive: kp/beta = 1 makes the speed-source loop singular")
    par = np.zeros(L.N_PAR)
    par[L.P_N] = n
    par[L.P_L] = g.length_m
    par[L.P_G] = g.gravity
    par[L.P_GRAVITY_ON] = 1.0
    par[L.P_RWB] = ct.wall_damping
    par[L.P_RWB_ALWAYS] = 1.0 if ct.wall_damping_always else 0.0
    par[L.P_KW] = ct.stiffness
    par[L.P_CONTACT_LAW] = choice_code("contact", "law", ct.law)
    par[L.P_KTOP] = s.top_stiffness
    par[L.P_RTOP] = s.top_damping
    par[L.P_KBOT] = s.bottom_stiffness
    par[L.P_RBOT] = s.bottom_damping
    par[L.P_BOTTOM_FRAME] = choice_code("supports", "bottom_frame", s.bottom_frame)
    par[L.P_KP], par[L.P_TD], par[L.P_BETA], par[L.P_TI] = td.kp, td.tau_d, td.beta, td.tau_i
    par[L.P_WSET] = td.speed
    par[L.P_RAMP] = td.ramp
    par[L.P_PULSE_ELEM] = _element(pu.element, n, "pulse.element")
    par[L.P_PULSE_T0], par[L.P_PULSE_T1] = pu.start, pu.stop
    par[L.P_PULSE_FX], par[L.P_PULSE_FY], par[L.P_PULSE_FZ] = pu.force
    ue = _element(ub.element, n, "unbalance.element")
    if ue >= 0 and not ub.mass > 0:
        raise SimulationError(f"unbalance.mass = {ub.mass}: must be > 0 (or element = 0)")
    par[L.P_UNB_ELEM] = ue
    par[L.P_MU] = ub.mass
    par[L.P_KU] = ub.stiffness
    par[L.P_RU] = ub.damping
    par[L.P_RCX], par[L.P_RCY], par[L.P_RCZ] = ub.radius, 0.0, 0.5 * g.length_m
    par[L.P_DMIN_MODE] = choice_code("models", "dmin", mo.dmin)
    par[L.P_BUOYANCY] = 1.0 if mo.buoyancy else 0.0
    par[L.P_DAMP_MODE] = choice_code("models", "damping", mo.damping)
    par[L.P_DAMP_VALUE] = mo.damping_value
    par[L.P_DAMP_FLOOR] = -math.inf if mo.damping_floor is None else float(mo.damping_floor)
    par[L.P_ZETA_CONVENTION] = choice_code("models", "zeta_convention", mo.zeta_convention)
    par[L.P_STRIP] = 1.0 if mo.strip_rotation else 0.0
    par[L.P_FLOW_INDEX] = config.fluid.flow_index
    par[L.P_AMPLITUDE] = mo.coefficient_amplitude
    no_law = (fluid.no_model(), None, None)
    if mo.damping in ("model", "coefficient"):
        if mo.damping_model is None:
            raise SimulationError(f"models.damping = {mo.damping!r} needs models.damping_model")
        role = "damping" if mo.damping == "model" else "damping_coefficient"
        damping = _fluid_model(mo.damping_model, mo.model_units, role)
    else:
        damping = no_law
    if mo.drag_model is not None:
        par[L.P_DRAG_MODE] = L.DRAG_MODEL
        drag = _fluid_model(mo.drag_model, mo.model_units, "drag")
    else:
        drag = no_law
    added = no_law
    if mo.added_mass is None:
        par[L.P_ADDED_MASS_MODE] = L.ADDED_NONE
    elif isinstance(mo.added_mass, str) and mo.added_mass == "potential":
        par[L.P_ADDED_MASS_MODE] = L.ADDED_POTENTIAL
    else:
        par[L.P_ADDED_MASS_MODE] = L.ADDED_MODEL
        added = _fluid_model(mo.added_mass, mo.model_units, "added_mass")
    roles = (damping, drag, added)  # in the order of layout.ROLES
    laws = np.array([0 if law is None else law.address for _, law, _ in roles], np.int64)
    par[L.P_DRAG_GUARD] = 0.0 if mo.drag_guard is None else float(mo.drag_guard)
    times, values, counts, take_abs = fluid.input_knots(config.fluid, t_end)
    lay, state_names = L.build_layout(n, ue)
    model = L.Model(*(_frozen(a) for a in (
        par, lay, element_sections(config), joint_stiffnesses(config), times, values, counts,
        take_abs, *damping[0], *drag[0], *added[0], laws)))
    edges = (pu.start, pu.stop) if pu.element > 0 else ()
    breaks = sorted({x for x in (*edges, td.ramp) if 0.0 < x < t_end})
    callbacks = tuple(law for _, law, _ in roles if law is not None)
    return KernelModel(model, tuple(state_names), tuple(L.signal_names(n)), tuple(breaks),
                       callbacks, tuple(resolved for _, _, resolved in roles))
