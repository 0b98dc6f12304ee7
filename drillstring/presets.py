"""Presets: the reference 2022 model exactly as published, and a corrected variant.

``reference_2022`` reproduces the 20-sim files (spec
``drillstring-reference-model.md``), quirks included (§12): component-wise
contact law with its axial part, signed x (y) displacement d_min with the
upset radius, d_min fed to the polynomials in metres, body-frame bottom
spring, E-based torsional compliance, always-on R_WB, ideal speed-source top
drive, no drag pole guard.

``corrected`` starts from it and fixes each quirk by a named switch
(all on by default):

============================ ===================================================
switch                       fix (and why)
============================ ===================================================
``radial_contact``           contact force along the radial unit vector, no axial
                             part (the sign vector points along 45° diagonals,
                             is √2 too large and hides a friction-like axial force)
``single_clearance``         one clearance (the upset radius, where the tool joints
                             touch first) for contact and d_min, and d_min as the
                             radial gap (the file mixes two radii and uses a signed
                             x displacement)
``torsion_from_g``           C_T = L/(G·J) with G = 80 GPa (the file used E)
``declared_units``           model inputs converted to the units the model
                             declares (the file feeds metres into polynomials
                             fitted in mm)
``drag_guard``               cap |F_a| at one element weight m·g (Eq. 7 has a pole
                             at P = 0 inside the input box)
``inertial_bottom``          bottom support in the inertial frame (the file's spring
                             rotates with the string: a follower load)
``contact_wall_damping``     R_WB only while in contact ("impact damping")
============================ ===================================================

The ideal speed-source top drive is kept in both (it is the model's boundary
condition, not a slip).

Examples
--------
>>> fd = reference_2022(damping=10000.0, drag=None, buoyancy=False)
>>> fd.models.damping, fd.models.damping_value, fd.models.buoyancy
('fixed', 10000.0, False)
>>> corrected(damping=10000.0, drag=None).contact.law
'radial'
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from drillstring.config import (
    Compliance,
    Contact,
    FluidInputs,
    FluidModels,
    StringConfig,
    Supports,
)
from drillstring.errors import SimulationError

#: Shear modulus used by ``corrected(torsion_from_g=True)`` (spec §12-13), Pa.
SHEAR_MODULUS = 80.0e9
#: 20-sim seeds of the DampingModel file (τ, κ, ρ, v); FixedDamping uses seed 0 (a new
#: sequence each run in 20-sim) for τ, κ, v — here 0 is an ordinary, reproducible seed.
DM_SEEDS = (5, 1, 1000, 1)
FD_SEEDS = (0, 0, 1000, 0)


def _damping(damping: Any) -> dict:
    if isinstance(damping, bool):
        raise SimulationError("damping: give a number (R in N·s/m), 'zeta:PERCENT' or a model")
    if isinstance(damping, int | float):
        return {"damping": "fixed", "damping_value": float(damping)}
    if isinstance(damping, str):
        kind, _, value = damping.partition(":")
        if kind in ("fixed", "zeta") and not value.strip():
            example = "fixed:10000 (R in N·s/m)" if kind == "fixed" else \
                "zeta:17.35 (ζ in percent of critical)"
            raise SimulationError(f"damping {damping!r} has no value; write e.g. {example}")
        if kind in ("fixed", "zeta"):
            try:
                return {"damping": kind, "damping_value": float(value)}
            except ValueError as exc:
                raise SimulationError(f"damping {damping!r}: {value!r} is not a number") from exc
    return {"damping": "model", "damping_model": damping}


def _fluid(fluid: Any, seeds: tuple[int, int, int, int]) -> FluidInputs:
    if isinstance(fluid, FluidInputs):
        return fluid
    if fluid == "noise":
        return FluidInputs(kind="noise", seeds=seeds)
    if fluid == "constant":
        return FluidInputs(kind="constant")
    raise SimulationError(f"fluid {fluid!r}: use 'noise', 'constant' or a FluidInputs")


def reference_2022(damping: Any = "eq6", drag: Any = "eq7", buoyancy: bool = True,
                   fluid: Any = "noise", t_end: float = 100.0) -> StringConfig:
    """The published 20-sim model.

    Defaults give the "DampingModel" case (Eq. 6 damping, Eq. 7 drag,
    buoyancy, the DM seeds); ``reference_2022(damping=10000.0, drag=None,
    buoyancy=False)`` gives the "FixedDamping" case (FD seeds). ``damping``: R
    in N·s/m, ``"zeta:PERCENT"``, ``"fixed:R"``, ``"eq6"`` or a model source
    (:func:`drillstring.fluid.resolve_model`); ``drag``: None, ``"eq7"`` or a
    model source; ``fluid``: ``"noise"``, ``"constant"`` (τ = 5 Pa, κ = 1,
    ρ = 1000 kg/m³, v = 0.75 m/s) or a :class:`FluidInputs`.
    """
    spec = _damping(damping)
    fixed_case = spec["damping"] != "model" and drag is None and not buoyancy
    models = FluidModels(drag_model=drag, buoyancy=bool(buoyancy), model_units="metres",
                         dmin="signed", drag_guard=None, **spec)
    return StringConfig(fluid=_fluid(fluid, FD_SEEDS if fixed_case else DM_SEEDS),
                        models=models, t_end=float(t_end), preset="reference-2022")


def corrected(damping: Any = "eq6", drag: Any = "eq7", buoyancy: bool = True,
              fluid: Any = "noise", t_end: float = 100.0, *, radial_contact: bool = True,
              single_clearance: bool = True, torsion_from_g: bool = True,
              declared_units: bool = True, drag_guard: bool = True,
              inertial_bottom: bool = True, contact_wall_damping: bool = True
              ) -> StringConfig:
    """The reference model with its quirks fixed by the named switches (module docstring)."""
    base = reference_2022(damping=damping, drag=drag, buoyancy=buoyancy, fluid=fluid,
                          t_end=t_end)
    g = base.geometry
    contact = Contact(law="radial" if radial_contact else "componentwise",
                      clearance="upset" if single_clearance else "pipe",
                      wall_damping_always=not contact_wall_damping)
    polar = math.pi / 2.0 * (g.r_pipe_outer ** 4 - g.r_pipe_inner ** 4)
    compliance = Compliance(torsion=g.length / (SHEAR_MODULUS * polar)) if torsion_from_g \
        else Compliance()
    models = replace(base.models, model_units="declared" if declared_units else "metres",
                     dmin="radial" if single_clearance else "signed",
                     drag_guard=g.mass * g.gravity if drag_guard else None)
    supports = Supports(bottom_frame="inertial" if inertial_bottom else "body")
    return replace(base, contact=contact, compliance=compliance, models=models,
                   supports=supports, preset="corrected")
