"""The one layout table of the compiled kernel: every offset, signal name and SI unit.

The kernel (:mod:`drillstring.kernel`) reads flat arrays. Every position in them is
generated here from a table of :class:`Field` rows (name, width, SI unit), laid end to
end by :func:`starts`, and nothing else in the package writes an offset as a literal:

* ``PARAMETERS`` — the parameter vector ``Model.par`` (``P_*``);
* ``ELEMENT_PARAMETERS`` and ``JOINT_PARAMETERS`` — a row per element (``EP_*``: its
  section: mass, inertias, radii, clearances) and per joint (``JP_*``: stiffnesses), so
  a string can mix drill pipe, heavy-weight pipe and collars;
* ``QUANTITIES`` — what a model can take as inputs (``Q_*``, SI units) and
  ``MODEL_PARAMETERS`` — the block ``mpar`` of a response model (``M_*``);
* ``LAYOUT_HEADER`` — the integer layout vector ``Model.lay``: the header
  (``LAY_*``), then the state offset of every element (``lay[LAY_EO + i]``), of its
  angular momentum (``lay[LAY_EO + n + i]``, −1 for element 1) and of every joint
  (``lay[LAY_EO + 2·n + j]``);
* the state blocks (``ELEMENT_STATES`` … ``BOTTOM_STATES``; offsets ``E_*``, ``PID_*``,
  ``U_*``, ``J_*`` within a block): per element Θ, p, X_G and h (for element 1,
  whose rotation is imposed, the PID states instead), the unbalance after its
  element, a joint after each element but the last, the bottom spring at the end
  (402 scalars for 22 elements; the reference model, ``drillstring/docs/reference-model.md``
  §State, without the algebraic contact displacements). This element-major order
  keeps the Jacobian banded;
* the output signals (``FIXED_SIGNALS`` ``S_*``, per joint ``JOINT_SIGNALS`` ``SJ_*``,
  per element ``ELEMENT_SIGNALS`` ``SE_*``) and the per-interval contact totals
  (``CONTACT_TOTALS`` ``ACC_*``), with their names (:func:`signal_names`) and units
  (:func:`unit_of`);
* the scratch of :class:`Data`: per-element slots ``wk`` (``W_*``), the right-hand
  side's rows ``scratch`` (``X_*``), the integrator's counters ``st`` (``ST_*``) and
  stage buffers ``buf`` (``B_*``).

:class:`Model` (immutable arrays, written once by :func:`drillstring.build.build_model`)
and :class:`Data` (everything the kernel writes) are the MuJoCo model/data split.

Examples
--------
>>> starts((Field("a", 3, "m"), Field("b", 1, "s"), Field("c", 2, "N")))
(0, 3, 4)
>>> E_ANGLE, E_MOMENTUM, E_DISPLACEMENT, N_ELEMENT_STATES
(0, 3, 6, 9)
>>> signal_names(2)[N_FIXED_SIGNALS:N_FIXED_SIGNALS + PER_JOINT]
['bending_moment_j1_x', 'bending_moment_j1_y', 'bending_moment_j1']
>>> unit_of("bending_moment_j13_x"), unit_of("damping_e13"), unit_of("added_mass_e2")
('N·m', 'N·s/m', 'kg')
"""

from __future__ import annotations

import re
from typing import NamedTuple

import numpy as np
from numba.core.types import float64

from drillstring.errors import SimulationError
from rsm.transform import CODES


class Field(NamedTuple):
    """One entry of a layout table: ``width`` consecutive slots named ``name``.

    ``name`` may hold ``{e}`` (element number), ``{j}`` (joint number) and, for a width
    of 3, ``{c}`` (the component x, y, z).
    """

    name: str
    width: int
    unit: str


def starts(table) -> tuple[int, ...]:
    """Offset of each field of ``table`` when the fields are laid end to end."""
    out, at = [], 0
    for f in table:
        out.append(at)
        at += f.width
    return tuple(out)


def width(table) -> int:
    """Slots taken by ``table``."""
    return sum(f.width for f in table)


def _names(table, **numbers) -> list[str]:
    out = []
    for f in table:
        if "{c}" in f.name:
            out += [f.name.format(c=c, **numbers) for c in "xyz"[:f.width]]
        else:
            out.append(f.name.format(**numbers))
    return out


def _scalars(table: str) -> tuple[Field, ...]:
    """Width-1 fields from ``name unit`` cells separated by ``" | "``."""
    cells = (cell.split() for line in table.strip().splitlines() for cell in line.split(" | "))
    return tuple(Field(name, 1, unit) for name, unit in cells)


# --- parameter vector ``Model.par`` (float64) -------------------------------------------
# damping_floor: lower bound on every element's lateral damper R, −inf for none (a fitted
# model may return R < 0 and pump energy in)
PARAMETERS = _scalars("""
    n 1 | length m | gravity m/s² | wall_damping N·s/m | wall_stiffness N/m | contact_law code
    top_stiffness N/m | top_damping N·s/m | bottom_stiffness N/m | bottom_damping N·s/m
    bottom_frame code | kp 1 | tau_d s | beta 1 | tau_i s | speed rad/s | ramp s
    pulse_element index | pulse_start s | pulse_stop s | pulse_fx N | pulse_fy N | pulse_fz N
    unbalance_element index | unbalance_mass kg | unbalance_stiffness N/m
    unbalance_damping N·s/m | unbalance_rx m | unbalance_ry m | unbalance_rz m
    dmin_mode code | buoyancy flag | damping_mode code | damping_value N·s/m|%
    drag_mode code | drag_guard N | gravity_on flag | wall_damping_always flag
    damping_floor N·s/m | added_mass_mode code | zeta_convention code | strip_rotation flag
    flow_index 1 | coefficient_amplitude m
""")
(P_N, P_L, P_G, P_RWB, P_KW, P_CONTACT_LAW, P_KTOP, P_RTOP, P_KBOT, P_RBOT, P_BOTTOM_FRAME,
 P_KP, P_TD, P_BETA, P_TI, P_WSET, P_RAMP, P_PULSE_ELEM, P_PULSE_T0, P_PULSE_T1, P_PULSE_FX,
 P_PULSE_FY, P_PULSE_FZ, P_UNB_ELEM, P_MU, P_KU, P_RU, P_RCX, P_RCY, P_RCZ, P_DMIN_MODE,
 P_BUOYANCY, P_DAMP_MODE, P_DAMP_VALUE, P_DRAG_MODE, P_DRAG_GUARD, P_GRAVITY_ON,
 P_RWB_ALWAYS, P_DAMP_FLOOR, P_ADDED_MASS_MODE, P_ZETA_CONVENTION, P_STRIP,
 P_FLOW_INDEX, P_AMPLITUDE) = starts(PARAMETERS)
N_PAR = width(PARAMETERS)

#: Contact laws: the file's component-wise sign vector with its axial part, or radial.
CONTACT_COMPONENTWISE, CONTACT_RADIAL = 0, 1
#: d_min definitions: the file's signed x (y) displacement, or the radial gap.
DMIN_SIGNED, DMIN_RADIAL = 0, 1
#: Lateral damping: fixed R (N·s/m), fixed ζ (percent), a model of ζ or R, or a
#: coefficient model (C_v or the damping per length c').
DAMP_FIXED_R, DAMP_FIXED_ZETA, DAMP_MODEL, DAMP_COEFFICIENT = 0, 1, 2, 3
#: Axial drag: none or a model.
DRAG_NONE, DRAG_MODEL = 0, 1
#: Lateral added mass: none (the file), the potential-flow concentric C_m, or a model.
ADDED_NONE, ADDED_POTENTIAL, ADDED_MODEL = 0, 1, 2
#: How a damping ratio ζ becomes a damper (:mod:`drillstring.zeta_convention`): the file's
#: C_c = 2√(k_shear·m), or the pipe unit's c' = 2ζ·ω_wet·(m' + m_a').
ZETA_CRITICAL_SHEAR, ZETA_UNIT = 0, 1

# --- per-element parameters ``Model.elem`` (n × N_EPAR, float64) ---------------------------
# Each element's own section (its pipe unit in its wellbore), written once by the builder:
# structural mass and inertias, buoyancy volume, the contact and fluid clearances, the
# radius a the fluid sees and the wellbore radius b, the bore area (its fluid moves with the
# pipe), the potential-flow added area π·a²·C_m,pot, the file's critical damping C_c, the
# unit's modal stiffness per length k' (first fixed-fixed bending mode) and a configured
# coefficient frequency (0: the unit's wet frequency, :func:`drillstring.kernel.fluid_force`).
ELEMENT_PARAMETERS = _scalars("""
    mass kg | ixx kg·m² | izz kg·m² | volume m³ | contact_clearance m | fluid_clearance m
    fluid_radius m | wellbore_radius m | bore_area m² | potential_area m²
    critical_damping N·s/m | unit_stiffness N/m² | coefficient_frequency Hz
""")
(EP_M, EP_IXX, EP_IZZ, EP_VOLUME, EP_CW, EP_FLUID_CLEARANCE, EP_RADIUS, EP_WELL, EP_BORE,
 EP_POTENTIAL, EP_CC, EP_KUNIT, EP_FREQUENCY) = starts(ELEMENT_PARAMETERS)
N_EPAR = width(ELEMENT_PARAMETERS)

# --- per-joint parameters ``Model.joints`` ((n − 1) × N_JPAR, float64) ----------------------
JOINT_PARAMETERS = _scalars("""
    shear_stiffness N/m | axial_stiffness N/m | bending_stiffness N·m/rad
    torsion_stiffness N·m/rad | bending_damping N·m·s/rad | torsion_damping N·m·s/rad
""")
JP_KS, JP_KA, JP_KB, JP_KT, JP_RB, JP_RT = starts(JOINT_PARAMETERS)
N_JPAR = width(JOINT_PARAMETERS)

# --- quantities a model can take, and the model parameter block ``mpar`` ------------------
#: What the kernel can feed a model, per element and time, in SI units: the fluid models'
#: inputs d_min, τ_y, κ, ρ, v (the paper's factors), then the element's section and the
#: dimensionless groups of a coefficient model — the radius a the fluid sees, the wellbore
#: radius b, b/a, the gap ratio d_min/a, the eccentricity ratio e/(b − a) = 1 − d_min/(b − a),
#: the coefficient frequency f (Hz), the apparent kinematic viscosity ν_eff and the Stokes
#: number β = 2πf·a²/ν_eff (:func:`drillstring.kernel.fluid.apparent_viscosity`); and the
#: groups of the CFD's coefficient models (:mod:`drillstring.cfd.groups`): ln((b − a)/a),
#: log10 of the Stokes number ρωa²/μ_app at the characteristic shear rate of the lateral
#: oscillation (amplitude ``models.coefficient_amplitude``) and the axial flow, and the
#: yield stress's share τ_y/(τ_y + κ·γ̇ⁿ) of the stress there
#: (:func:`drillstring.kernel.fluid_force.section_quantities`).
QUANTITIES = (Field("dmin", 1, "m"), Field("tau", 1, "Pa"), Field("kappa", 1, "Pa*s^n"),
              Field("rho", 1, "kg/m^3"), Field("v", 1, "m/s"), Field("radius", 1, "m"),
              Field("wellbore", 1, "m"), Field("radius_ratio", 1, "1"),
              Field("gap_ratio", 1, "1"), Field("eccentricity", 1, "1"),
              Field("frequency", 1, "Hz"), Field("viscosity", 1, "m^2/s"),
              Field("stokes", 1, "1"), Field("log_gap", 1, "1"), Field("log_stokes", 1, "1"),
              Field("plastic", 1, "1"))
(Q_DMIN, Q_TAU, Q_KAPPA, Q_RHO, Q_V, Q_RADIUS, Q_WELLBORE, Q_RATIO, Q_GAP_RATIO,
 Q_ECCENTRICITY, Q_FREQUENCY, Q_VISCOSITY, Q_STOKES, Q_LOG_GAP, Q_LOG_STOKES,
 Q_PLASTIC) = starts(QUANTITIES)
#: The CFD's regularisation of a yield-stress fluid, which its coefficient models' groups
#: follow: Newtonian below this shear rate (1/s), and the floor on the apparent viscosity
#: (Pa·s) (:mod:`drillstring.cfd.rheology`, :mod:`drillstring.cfd.groups`).
CAP_SHEAR_RATE_S = 1.0
MU_FLOOR_PA_S = 1.0e-3
N_QUANTITIES = width(QUANTITIES)
#: The SI unit of every quantity, as the kernel computes it (read by :mod:`rsm.units`;
#: :func:`rsm.units.pretty` prints ``kg/m^3`` as ``kg/m³``).
INPUT_UNITS = {f.name: f.unit for f in QUANTITIES}
#: The fluid models' inputs (d_min, τ, κ, ρ, v): the first quantities, in kernel order.
MODEL_INPUTS = tuple(f.name for f in QUANTITIES[:Q_V + 1])
#: The fluid inputs τ_y, κ, ρ, v of :class:`drillstring.config.FluidInputs` and their SI units.
FLUID_UNITS = {q: INPUT_UNITS[q] for q in MODEL_INPUTS[1:]}
#: Inputs a model (polynomial or law) takes: at most this many quantities.
MODEL_SLOTS = 5
# A model takes up to MODEL_SLOTS quantities (``inputs``: their indices in QUANTITIES, −1
# unused), each multiplied by its SI → model-unit ``scale``; ``reduced`` (1) when they are
# d_min, τ, κ, ρ, v in kernel order, so the right-hand side reduces the polynomial to one in
# d_min once for all elements; ``low``/``high`` the model's factor box in model units (the
# range check of the saved samples).
MODEL_PARAMETERS = (Field("transform", 1, "code"), Field("k", 1, "response unit"),
                    Field("lambda", 1, "1"), Field("output", 1, "code"),
                    Field("scale", MODEL_SLOTS, "model unit per SI unit"),
                    Field("inputs", MODEL_SLOTS, "index"), Field("reduced", 1, "flag"),
                    Field("low", MODEL_SLOTS, "model unit"),
                    Field("high", MODEL_SLOTS, "model unit"))
M_TRANSFORM, M_K, M_LAM, M_OUT, M_SCALE, M_INPUTS, M_REDUCED, M_LOW, M_HIGH = \
    starts(MODEL_PARAMETERS)
N_MPAR = width(MODEL_PARAMETERS)
#: Transform codes of the kernel, from the one transform table (:data:`rsm.transform.TABLE`).
TRANSFORM_CODES = CODES
(T_NONE, T_SQRT, T_LN, T_LOG10, T_INVERSE_SQRT, T_INVERSE,
 T_POWER) = (CODES[kind] for kind in ("none", "sqrt", "ln", "log10", "inverse-sqrt", "inverse",
                                     "power"))
#: Signature of a compiled fluid law (:class:`drillstring.fluid_law.FluidLaw`): its inputs
#: (d_min, τ, κ, ρ, v, or up to MODEL_SLOTS quantities it names) in the law's declared
#: units → its output in its declared unit.
LAW_SIGNATURE = float64(*([float64] * MODEL_SLOTS))
#: The fluid models, in the order of ``Model.laws`` and of the kernel's model blocks.
ROLES = ("damping", "drag", "added_mass")
#: ``Model.laws``: the address of each compiled law (a C callback of LAW_SIGNATURE), 0 where
#: the model's polynomial arrays are used instead.
LAWS = tuple(Field(role, 1, "address") for role in ROLES)
LAW_DAMPING, LAW_DRAG, LAW_ADDED_MASS = starts(LAWS)
#: Model output kinds: ζ in percent, ζ as a fraction, a damper R in N·s/m, a force in N, a
#: dimensionless coefficient (C_v of the damping, C_m of the added mass, per ρπa²), a
#: quantity per length (c' in N·s/m², m_a' in kg/m).
(OUT_PERCENT, OUT_FRACTION, OUT_COEFFICIENT, OUT_FORCE, OUT_DIMENSIONLESS,
 OUT_PER_LENGTH) = range(6)
#: Element slots of the range check ``Data.ranges`` (roles × MODEL_SLOTS): samples outside
#: the box, and the first: time (s), element (0-based), input value (model unit).
RANGE_FIELDS = (Field("count", 1, "1"), Field("time", 1, "s"), Field("element", 1, "index"),
                Field("value", 1, "model unit"))
R_COUNT, R_TIME, R_ELEMENT, R_VALUE = starts(RANGE_FIELDS)
N_RANGE = width(RANGE_FIELDS)

# --- integer layout vector ``Model.lay`` ---------------------------------------------------
LAYOUT_HEADER = (Field("n", 1, "1"), Field("pid", 1, "state index"),
                 Field("unbalance", 1, "state index"), Field("bottom", 1, "state index"),
                 Field("unbalance_element", 1, "index"))
LAY_N, LAY_PID, LAY_UNB, LAY_BOT, LAY_UE = starts(LAYOUT_HEADER)
#: Start of the per-element state offsets in ``lay`` (then angular momenta, then joints).
LAY_EO = width(LAYOUT_HEADER)

# --- state blocks ------------------------------------------------------------------------
ELEMENT_STATES = (Field("angle_e{e}_{c}", 3, "rad"), Field("momentum_e{e}_{c}", 3, "kg·m/s"),
                  Field("displacement_e{e}_{c}", 3, "m"))
E_ANGLE, E_MOMENTUM, E_DISPLACEMENT = starts(ELEMENT_STATES)
N_ELEMENT_STATES = width(ELEMENT_STATES)
ANGULAR_STATES = (Field("angular_momentum_e{e}_{c}", 3, "kg·m²/s"),)
#: The top drive's PID states, in element 1's block instead of its angular momentum.
PID_STATES = (Field("pid_pd_{c}", 3, "rad/s"), Field("pid_pi_{c}", 3, "rad/s"))
PID_PD, PID_PI = starts(PID_STATES)
UNBALANCE_STATES = (Field("unbalance_deflection_{c}", 3, "m"),
                    Field("unbalance_momentum_{c}", 3, "kg·m/s"))
U_DEFLECTION, U_MOMENTUM = starts(UNBALANCE_STATES)
JOINT_STATES = (Field("joint_shift_j{j}_{c}", 3, "m"), Field("joint_rotation_j{j}_{c}", 3, "rad"))
J_SHIFT, J_ROTATION = starts(JOINT_STATES)
BOTTOM_STATES = (Field("bottom_spring_{c}", 3, "m"),)

# --- output signals ----------------------------------------------------------------------
FIXED_SIGNALS = (
    Field("hook_load", 1, "N"),  # top spring z force k_top·s_top,z (the file's plot)
    Field("support_force_z", 1, "N"),  # incl. the top damper R1
    Field("wob", 1, "N"),  # bottom spring z force (weight on bit), body frame
    Field("top_speed", 1, "rad/s"), Field("top_torque", 1, "N·m"),
    Field("top_torque_x", 1, "N·m"), Field("top_torque_y", 1, "N·m"),
    Field("tau", 1, "Pa"), Field("kappa", 1, "Pa·s^n"), Field("rho", 1, "kg/m³"),
    Field("v", 1, "m/s"), Field("pulse_x", 1, "N"), Field("pulse_y", 1, "N"),
    Field("top_angle", 1, "rad"))
(S_HOOK, S_SUPPORT_Z, S_WOB, S_TOP_SPEED, S_TOP_TORQUE, S_TOP_TORQUE_X, S_TOP_TORQUE_Y,
 S_TAU, S_KAPPA, S_RHO, S_V, S_PULSE_X, S_PULSE_Y, S_TOP_ANGLE) = starts(FIXED_SIGNALS)
N_FIXED_SIGNALS = width(FIXED_SIGNALS)
#: Elastic bending moment k_b·β in the lower element's axes, and its magnitude.
JOINT_SIGNALS = (Field("bending_moment_j{j}_x", 1, "N·m"),
                 Field("bending_moment_j{j}_y", 1, "N·m"), Field("bending_moment_j{j}", 1, "N·m"))
SJ_X, SJ_Y, SJ_MAGNITUDE = starts(JOINT_SIGNALS)
PER_JOINT = width(JOINT_SIGNALS)
#: The fluid quantities of an element, in the order the fluid stage
#: (:func:`drillstring.kernel.fluid_force.fluid_stage`) writes them to its row of
#: ``Data.fluid``: d_min,x, d_min,y, R_x, R_y, F_a and the lateral added mass M_a (kg: the
#: fluid's added mass and the bore's fluid, 0 without added mass).
FLUID_SIGNALS = (Field("dmin_e{e}", 1, "m"), Field("dmin_e{e}_y", 1, "m"),
                 Field("damping_e{e}", 1, "N·s/m"), Field("damping_e{e}_y", 1, "N·s/m"),
                 Field("drag_e{e}", 1, "N"), Field("added_mass_e{e}", 1, "kg"))
D_DMIN_X, D_DMIN_Y, D_DAMPING_X, D_DAMPING_Y, D_DRAG, D_ADDED_MASS = starts(FLUID_SIGNALS)
N_FLUID_SIGNALS = width(FLUID_SIGNALS)
#: Per end point (A, B): the magnitude of the wall contact effort, then its components.
CONTACT_SIGNALS = (Field("contact_force_e{e}_{end}", 1, "N"),
                   Field("contact_force_e{e}_{end}_{c}", 3, "N"))
SC_MAGNITUDE, SC_COMPONENTS = starts(CONTACT_SIGNALS)
PER_END = width(CONTACT_SIGNALS)
ELEMENT_SIGNALS = (Field("contact_a", PER_END, "N"), Field("contact_b", PER_END, "N"),
                   Field("fluid", N_FLUID_SIGNALS, "SI"),
                   Field("position_e{e}_{c}", 3, "m"),  # centre of mass, z = depth
                   Field("angle_e{e}_{c}", 3, "rad"))  # Cardan angles φ, θ, ψ
SE_CONTACT, _, SE_FLUID, SE_POSITION, SE_ANGLE = starts(ELEMENT_SIGNALS)
PER_ELEMENT = width(ELEMENT_SIGNALS)
#: Contact totals of each output interval (over all end points), added by the integrator.
CONTACT_TOTALS = (Field("contact_impulse", 1, "N·s"),  # ∫|F| dt
                  Field("contact_time", 1, "s"),  # time in contact, summed over points
                  Field("contact_onsets", 1, "1"),  # end points entering contact
                  Field("contact_peak", 1, "N"))  # largest |F| at a step end
ACC_IMPULSE, ACC_TIME, ACC_ONSETS, ACC_PEAK = starts(CONTACT_TOTALS)
N_CONTACT_TOTALS = width(CONTACT_TOTALS)
CONTACT_TOTAL_NAMES = tuple(f.name for f in CONTACT_TOTALS)


def _element_signal_names(e: int) -> list[str]:
    out = []
    for end in "ab":
        out += _names(CONTACT_SIGNALS, e=e, end=end)
    return out + _names(FLUID_SIGNALS, e=e) + _names(ELEMENT_SIGNALS[3:], e=e)


def signal_names(n: int) -> list[str]:
    """Column names of the derived signals, in kernel order (1-based element/joint numbers)."""
    names = _names(FIXED_SIGNALS)
    for j in range(1, n):
        names += _names(JOINT_SIGNALS, j=j)
    for e in range(1, n + 1):
        names += _element_signal_names(e)
    return names


def _family(name: str) -> str:
    """The prefix shared by every signal of a table row (``dmin_e{e}_y`` → ``dmin``)."""
    return re.sub(r"_[ej]$", "", name.split("{")[0]).rstrip("_")


#: (family prefix, SI unit) of every signal, most specific first.
UNITS = tuple(dict.fromkeys(
    (_family(f.name), f.unit)
    for f in (*FIXED_SIGNALS, *JOINT_SIGNALS, *CONTACT_SIGNALS, *FLUID_SIGNALS,
              *ELEMENT_SIGNALS[3:], *CONTACT_TOTALS)))


def unit_of(signal: str) -> str:
    """SI unit of a signal column, or of a metric named after one (``hook_load_mean``)."""
    if signal == "t":
        return "s"
    for family, unit in UNITS:
        if signal == family or signal.startswith(family + "_"):
            return unit
    raise SimulationError(f"no signal {signal!r}")


# --- per-element scratch slots ``Data.wk`` (n × N_SLOTS × 3) -------------------------------
SLOTS = (Field("rotation", 3, "1"),  # A (3 rows), body → inertial
         Field("omega", 1, "rad/s"),  # ω, body
         Field("v_g", 1, "m/s"), Field("v_g_body", 1, "m/s"),  # v_G inertial and body
         Field("v_a_body", 1, "m/s"), Field("v_b_body", 1, "m/s"),
         Field("force", 1, "N"), Field("moment", 1, "N·m"),  # accumulators, inertial / body
         Field("s_a", 1, "m"), Field("s_b", 1, "m"),  # end point displacements, inertial
         Field("v_a", 1, "m/s"), Field("v_b", 1, "m/s"),  # end point velocities, inertial
         # the joint rotation A_lᵀ·A_u (3 rows), stored at the upper element's index
         Field("joint_rotation", 3, "1"),
         # per end point (A, B): the signed penetration force k_w·(δ − c_w), negative out
         # of contact, and the contact force magnitude, for the step-wise contact totals
         Field("penetration", 1, "N"), Field("contact_magnitude", 1, "N"),
         # lateral mass m + M_a, lateral and axial rotary inertia (with the fluid's)
         Field("inertia", 1, "kg, kg·m²"))
(W_A, W_OM, W_VG, W_VGB, W_VAB, W_VBB, W_F, W_M, W_SA, W_SB, W_VA, W_VB,
 W_JR, W_PEN, W_CMAG, W_INERTIA) = starts(SLOTS)
N_SLOTS = width(SLOTS)

# --- right-hand-side scratch rows ``Data.scratch`` ------------------------------------------
SCRATCH = (Field("top_omega", 1, "rad/s"), Field("top_omega_dot", 1, "rad/s²"),
           Field("contact_effort", 2, "N"),  # at end A, at end B
           # the damping and drag models reduced to polynomials in d_min (coefficients of
           # d_min^0 … up to the highest degree) at the current fluid inputs
           Field("damping_poly", 1, "model"), Field("drag_poly", 1, "model"),
           Field("added_mass_poly", 1, "model"),
           # slot 0: the contact signature Σ (2·i + end + 1)² over the end points in
           # contact at the last evaluation (0 = none); the integrator refreshes its
           # Jacobian when it changes
           Field("contacts", 1, "1"),
           # the fluid inputs (τ, κ, ρ, v) the elements' section quantities in
           # ``Data.quantities`` were computed at, and 1 once they are (they are recomputed
           # only when the inputs change: never for constant inputs)
           Field("quantities_key", 1, "SI"))
(X_TOP_OMEGA, X_TOP_OMEGA_DOT, X_CONTACT, X_DAMPING_POLY, X_DRAG_POLY,
 X_ADDED_MASS_POLY, X_CONTACTS, X_QUANTITIES_KEY) = starts(SCRATCH)
N_SCRATCH = width(SCRATCH)
#: The row ``scratch[X_QUANTITIES_KEY]``: the fluid inputs, then 1 once computed.
QUANTITIES_KEY = (Field("tau", 1, "Pa"), Field("kappa", 1, "Pa*s^n"),
                  Field("rho", 1, "kg/m^3"), Field("v", 1, "m/s"), Field("valid", 1, "flag"))
K_TAU, K_KAPPA, K_RHO, K_V, K_VALID = starts(QUANTITIES_KEY)

# --- integrator counters ``Data.st`` and stage buffers ``Data.buf`` --------------------------
COUNTERS = (Field("t", 1, "s"), Field("h", 1, "s"), Field("h_w", 1, "s"),
            Field("jacobian_age", 1, "steps"), Field("steps", 1, "1"),
            Field("rejected", 1, "1"), Field("jacobians", 1, "1"),
            Field("factorizations", 1, "1"), Field("rhs_evaluations", 1, "1"),
            Field("status", 1, "code"), Field("bad_state", 1, "index"),
            Field("need_jacobian", 1, "flag"), Field("failures", 1, "1"),
            Field("psi_at_jacobian", 1, "rad"), Field("pivoted_factorizations", 1, "1"),
            Field("contact_signature", 1, "1"), Field("contact_jacobians", 1, "1"),
            Field("split_end", 1, "s"), Field("contact_steps_split", 1, "1"))
(ST_T, ST_H, ST_HW, ST_AGE, ST_STEPS, ST_REJECT, ST_JAC, ST_LU, ST_RHS, ST_STATUS, ST_BAD,
 ST_NEED_JAC, ST_FAILS, ST_PSI_J, ST_PIVOTED, ST_CONTACTS, ST_CONTACT_JAC, ST_SUB_END,
 ST_EVENTS) = starts(COUNTERS)
N_ST = width(COUNTERS)
#: Integrator status codes (``st[ST_STATUS]``).
OK, NON_FINITE, STEP_COLLAPSE, SINGULAR, RUNAWAY = 0, 1, 2, 3, 4
#: Stage buffers: the stage increments u_s (one row per stage), stage input and
#: right-hand side, the step's solution, Jacobian work rows, f at the step end.
BUFFERS = (Field("stages", 4, "state"), Field("y_stage", 1, "state"),
           Field("f_stage", 1, "state"), Field("y_new", 1, "state"),
           Field("y_work", 1, "state"), Field("f_work", 1, "state"),
           Field("f_new", 1, "state"))
B_K0, B_Y, B_F, B_YN, B_YT, B_FT, B_F1 = starts(BUFFERS)
N_BUF = width(BUFFERS)


class Model(NamedTuple):
    """The kernel's immutable inputs (read-only arrays, written once by the builder).

    ``par`` (:data:`PARAMETERS`), ``lay`` (:data:`LAYOUT_HEADER` and offsets), ``elem``
    (:data:`ELEMENT_PARAMETERS`, a row per element) and ``joints``
    (:data:`JOINT_PARAMETERS`, a row per joint), the fluid-input knots
    (``fluid_t``/``fluid_v``: 4 × K times and SI values of τ, κ, ρ, v; ``fluid_n`` knots
    used per input; ``fluid_abs`` abs() after interpolation), the damping, drag and added
    mass polynomials (exponents terms × :data:`MODEL_SLOTS`, coefficients, ``mpar``) and
    ``laws`` (:data:`LAWS`: addresses of compiled laws, called through a function pointer
    of :data:`LAW_SIGNATURE`, so every law shares one compiled kernel).
    """

    par: np.ndarray
    lay: np.ndarray
    elem: np.ndarray
    joints: np.ndarray
    fluid_t: np.ndarray
    fluid_v: np.ndarray
    fluid_n: np.ndarray
    fluid_abs: np.ndarray
    damping_exps: np.ndarray
    damping_coefs: np.ndarray
    damping_mpar: np.ndarray
    drag_exps: np.ndarray
    drag_coefs: np.ndarray
    drag_mpar: np.ndarray
    added_mass_exps: np.ndarray
    added_mass_coefs: np.ndarray
    added_mass_mpar: np.ndarray
    laws: np.ndarray


class Data(NamedTuple):
    """Everything the kernel writes: state, scratch, contact accumulators, counters.

    ``y``/``f`` the integrator's state and its rate; ``wk`` (:data:`SLOTS`) and
    ``scratch`` (:data:`SCRATCH`) the right-hand side's; ``sig`` the derived signals of
    the last evaluation (empty: derivatives only); ``contact_start`` the penetration and
    magnitude of every end point at the step start (rows 0 and 1, index 2·element +
    end); ``fluid`` each element's :data:`FLUID_SIGNALS` (the fluid stage's, a row per
    element); ``quantities`` each element's :data:`QUANTITIES` (a row per element: what a
    model not reduced in d_min reads); ``section_models`` each role's model value at each
    element for a model of the section's quantities only (kept while they are unchanged);
    ``contacts`` the :data:`CONTACT_TOTALS` of every output interval; ``ranges``
    (:data:`ROLES` × :data:`MODEL_SLOTS` × :data:`RANGE_FIELDS`) the inputs of each model
    outside its factor box at the evaluations with signals; ``st`` (:data:`COUNTERS`),
    ``buf`` (:data:`BUFFERS`), ``jb`` (band Jacobian) and ``lu`` (its factors) the
    integrator's.
    """

    y: np.ndarray
    f: np.ndarray
    wk: np.ndarray
    scratch: np.ndarray
    sig: np.ndarray
    contact_start: np.ndarray
    fluid: np.ndarray
    quantities: np.ndarray
    section_models: np.ndarray
    contacts: np.ndarray
    ranges: np.ndarray
    st: np.ndarray
    buf: np.ndarray
    jb: np.ndarray
    lu: tuple


class Stepper(NamedTuple):
    """Options and tableau of the Rosenbrock-W stepper (:func:`drillstring.kernel.rosw.rosw_chunk`).

    Tolerances, largest step (s), fixed step (s; ≤ 0: error control), steps between
    Jacobians, band widths, breakpoints (s), the transformed tableau
    (:func:`drillstring.integrate.transformed_tableau`), largest step growth,
    rejections before a fresh Jacobian, the lateral index pairs rotated with the spin
    (:func:`drillstring.integrate.rotation_pairs`), the state index of the top angle,
    parts of a split contact step, the fine windows (s) and their refinement.
    """

    rtol: float
    atol: float
    hmax: float
    fixed_h: float
    jac_every: int
    kl: int
    ku: int
    breaks: np.ndarray
    a_t: np.ndarray
    c_t: np.ndarray
    m_t: np.ndarray
    e_t: np.ndarray
    c: np.ndarray
    gamma: float
    facmax: float
    rej_jac: int
    pairs: np.ndarray
    spin: int
    substeps: int
    fine: np.ndarray
    refine: int


def build_layout(n: int, unbalance_element: int) -> tuple[np.ndarray, list[str]]:
    """The integer layout vector and a name for every state (1-based numbers).

    ``unbalance_element`` is 0-based, or -1 for no unbalance mass.

    Examples
    --------
    >>> lay, names = build_layout(22, 10)
    >>> len(names)
    402
    >>> names[9:11]
    ['pid_pd_x', 'pid_pd_y']
    """
    names: list[str] = []
    eo = np.zeros(n, np.int64)
    ho = np.full(n, -1, np.int64)
    jo = np.zeros(max(n - 1, 0), np.int64)

    def add(table, **numbers) -> int:
        start = len(names)
        names.extend(_names(table, **numbers))
        return start

    unb = pid = -1
    for i in range(n):
        e = i + 1
        eo[i] = add(ELEMENT_STATES, e=e)
        if i > 0:
            ho[i] = add(ANGULAR_STATES, e=e)
        else:
            # the PID states set element 1's spin: keep them inside its block (narrow band)
            pid = add(PID_STATES)
        if i == unbalance_element:
            unb = add(UNBALANCE_STATES)
        if i < n - 1:
            jo[i] = add(JOINT_STATES, j=e)
    bot = add(BOTTOM_STATES)
    header = np.zeros(LAY_EO, np.int64)
    header[LAY_N], header[LAY_PID], header[LAY_UNB] = n, pid, unb
    header[LAY_BOT], header[LAY_UE] = bot, unbalance_element
    return np.concatenate([header, eo, ho, jo]), names
