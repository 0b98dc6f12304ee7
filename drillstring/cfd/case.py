"""Write one hand-runnable OpenFOAM v1912 case per design run.

A :class:`CaseSpec` holds one run of the case-study design (factors in SI
units), the :class:`~drillstring.cfd.section.Section`, the method and the
numerics; :func:`write_case` turns it into a plain OpenFOAM folder::

    system/   blockMeshDict controlDict fvSchemes fvSolution
    constant/ transportProperties turbulenceProperties dynamicMeshDict [fvOptions]
    0/        U p pointDisplacement
    Allrun    (blockMesh, pimpleFoam; logs beside it)
    case.json (the spec and every derived number, SI units in the key names)

Methods
-------
``free-decay``
    The coupled release (the paper's experiment): the mesh is built with the
    cylinder displaced by ``amplitude_m`` away from the narrow gap, a
    ``sixDoFRigidBodyMotion`` body (constrained to x) on a ``linearSpring``
    anchored at the equilibrium position is released; the trace is
    ``postProcessing/sixDoFRigidBodyState/0/sixDoFRigidBodyState.dat``.
``forced``
    Prescribed motion x(t) = A·sin(ωt) of the cylinder patch
    (``oscillatingDisplacement``, mesh by ``displacementLaplacian``) at the
    section's wet frequency; ``postProcessing/forces/0/force.dat`` holds the
    fluid force whose in- and out-of-phase parts give added mass and damping.

Axial flow v > 0: the slab's front/back are ``cyclic`` and a
``meanVelocityForce`` source keeps the mean axial velocity at v, so the axial
shear enters the apparent viscosity at 2D cost.

Examples
--------
>>> spec = CaseSpec("run001", d_min_m=0.01825, tau_pa=5.0, kappa_pa_sn=1.0,
...                 rho_kg_m3=1150.0, v_m_s=0.75)
>>> spec.d_min_simulated_mm, round(spec.frequency_hz, 3)
(18.25, 3.165)
>>> CaseSpec("run002", 0.0, 0.0, 0.0, 800.0, 0.0).d_min_simulated_mm   # touching → MIN_GAP_MM
2.0
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from drillstring.cfd.section import Section, paper_pipe_unit
from drillstring.errors import SimulationError

if TYPE_CHECKING:  # numpy loads with them, not when `drillrsm --help` reads METHODS, Numerics
    from drillstring.cfd.mesh import AnnulusMesh
    from drillstring.cfd.rheology import Rheology

METHODS = ("free-decay", "forced")
#: How a campaign measures each run: one forced case, one free decay, or the pipe unit's two
#: sections forced at the unit's wet frequency (:mod:`drillstring.cfd.resonance`).
CAMPAIGN_METHODS = ("forced", "free-decay", "unit")
#: Wall gap simulated for a design point with d_min below it (d_min = 0: touching), mm.
MIN_GAP_MM = 2.0
#: Commands of a case, in order; ``Allrun`` and :func:`drillstring.cfd.runner.run_case` run these.
COMMANDS = (("blockMesh",), ("pimpleFoam",))
SPEC_FILE = "case.json"
FORCE_FILE = "postProcessing/forces/0/force.dat"
STATE_FILE = "postProcessing/sixDoFRigidBodyState/0/sixDoFRigidBodyState.dat"


@dataclass(frozen=True)
class Numerics:
    """Numerical settings of a case; the defaults are the shipped campaign's
    (``datasets/openfoam_campaign/campaign.json``) and the validated settings of
    ``drillstring/docs/cfd.md`` ("Validation": mesh level 0, 100 steps per period).

    ``dt_s`` None → ``1/(f·steps_per_period)``. ``amplitude_m`` is the forced
    amplitude A, or the initial displacement X₀ of a free decay. ``consistent``
    selects the SIMPLEC form of the PIMPLE pressure correction; without it, cases
    with ν ≳ 1e-2 m²/s (Newtonian or yield-stress) blow up (stability study).
    ``cells_around`` overrides the mesh level's cells around the annulus
    (:class:`~drillstring.cfd.mesh.AnnulusMesh`).
    """

    mesh_level: int = 0
    steps_per_period: int = 100
    dt_s: float | None = None
    periods: float = 3.0
    amplitude_m: float = 5.0e-4
    n_outer: int = 2
    n_correctors: int = 3
    consistent: bool = True
    regularisation: str = "bi-viscosity"
    cap_shear_rate_s: float = 1.0
    frequency_hz: float | None = None
    min_gap_mm: float = MIN_GAP_MM
    tolerance: float = 1e-8
    cells_around: int | None = None

    def __post_init__(self) -> None:
        positive = {"steps_per_period": self.steps_per_period, "periods": self.periods,
                    "amplitude_m": self.amplitude_m, "n_outer": self.n_outer,
                    "n_correctors": self.n_correctors, "min_gap_mm": self.min_gap_mm,
                    "tolerance": self.tolerance,
                    "dt_s": 1.0 if self.dt_s is None else self.dt_s,
                    "frequency_hz": 1.0 if self.frequency_hz is None else self.frequency_hz}
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0):
                raise SimulationError(f"Numerics: {name}={value} must be a positive number")


@dataclass(frozen=True)
class CaseSpec:
    """One CFD run: design factors (SI units), section, method, numerics.

    ``d_min_m`` is the minimum wall gap (m); a run sheet's values reach it converted
    by :meth:`rsm.design.RunSheet.values` (:func:`drillstring.cfd.cases.case_specs`).
    """

    run_id: str
    d_min_m: float
    tau_pa: float
    kappa_pa_sn: float
    rho_kg_m3: float
    v_m_s: float
    section: Section = field(default_factory=paper_pipe_unit)
    method: str = "forced"
    numerics: Numerics = field(default_factory=Numerics)
    n: float = 0.7

    def __post_init__(self) -> None:
        if not self.run_id or any(c in self.run_id for c in "/\\ \t\n"):
            raise SimulationError(f"CaseSpec: run_id={self.run_id!r} must be a non-empty name "
                                  "without slashes or spaces")
        if self.method not in METHODS:
            raise SimulationError(f"CaseSpec {self.run_id}: method={self.method!r}; "
                                  f"choose one of {METHODS}")
        gap_mm = self.section.concentric_gap_m * 1e3
        if not (math.isfinite(self.d_min_m) and 0.0 <= self.d_min_m * 1e3 <= gap_mm + 1e-9):
            raise SimulationError(f"CaseSpec {self.run_id}: d_min = {self.d_min_m * 1e3:g} mm "
                                  f"(d_min_m={self.d_min_m}) must lie in [0, {gap_mm:g}] mm "
                                  "(the concentric gap b − a)")
        if not (math.isfinite(self.v_m_s) and self.v_m_s >= 0):
            raise SimulationError(f"CaseSpec {self.run_id}: v_m_s={self.v_m_s} must be ≥ 0 m/s")
        if self.numerics.min_gap_mm > gap_mm:
            raise SimulationError(
                f"CaseSpec {self.run_id}: numerics.min_gap_mm={self.numerics.min_gap_mm} "
                f"exceeds the concentric gap {gap_mm:g} mm")
        self.rheology  # noqa: B018 - validates τ, κ, ρ, n with the parameter named
        if self.numerics.amplitude_m >= 0.5 * self.d_min_simulated_m:
            raise SimulationError(
                f"CaseSpec {self.run_id}: numerics.amplitude_m={self.numerics.amplitude_m} m must "
                f"be below half the simulated gap ({self.d_min_simulated_mm} mm)")

    @property
    def rheology(self) -> Rheology:
        from drillstring.cfd.rheology import Rheology

        try:
            return Rheology(self.tau_pa, self.kappa_pa_sn, self.rho_kg_m3, n=self.n,
                            regularisation=self.numerics.regularisation,
                            cap_shear_rate_s=self.numerics.cap_shear_rate_s)
        except SimulationError as err:
            raise SimulationError(f"CaseSpec {self.run_id}: {err}") from None

    @property
    def d_min_simulated_m(self) -> float:
        """Minimum gap actually meshed, m (d_min raised to ``numerics.min_gap_mm``)."""
        return max(self.d_min_m, self.numerics.min_gap_mm * 1e-3)

    @property
    def d_min_simulated_mm(self) -> float:
        """:attr:`d_min_simulated_m` in mm (as ``case.json`` records it)."""
        return self.d_min_simulated_m * 1e3

    @property
    def eccentricity_m(self) -> float:
        return self.section.eccentricity_m(self.d_min_simulated_m)

    @property
    def frequency_hz(self) -> float:
        """Forcing frequency (forced) / expected frequency (free decay), Hz."""
        if self.numerics.frequency_hz is not None:
            return self.numerics.frequency_hz
        # scipy loads here, not when `drillrsm --help` reads METHODS and Numerics.
        from drillstring.cfd.theory import wet_frequency_hz

        return wet_frequency_hz(self.section, self.rho_kg_m3, self.eccentricity_m)

    @property
    def dt_s(self) -> float:
        if self.numerics.dt_s is not None:
            return self.numerics.dt_s
        return 1.0 / (self.frequency_hz * self.numerics.steps_per_period)

    @property
    def n_steps(self) -> int:
        return max(1, round(self.numerics.periods / (self.frequency_hz * self.dt_s)))

    def mesh(self) -> AnnulusMesh:
        from drillstring.cfd.mesh import AnnulusMesh

        x = self.eccentricity_m
        if self.method == "free-decay":
            x -= self.numerics.amplitude_m      # released from X0 away from the narrow gap
        return AnnulusMesh(a=self.section.outer_radius_m, b=self.section.wellbore_radius_m,
                           x_centre=x, depth=self.section.depth_m, level=self.numerics.mesh_level,
                           axial=self.v_m_s > 0, cells_around=self.numerics.cells_around)

    def record(self) -> dict:
        """Everything ``case.json`` holds (SI units in key names)."""
        s, m = self.section, self.mesh()
        depth = s.depth_m
        out = {
            "run_id": self.run_id, "method": self.method,
            "factors": {"d_min_mm": self.d_min_m * 1e3, "tau_pa": self.tau_pa,
                        "kappa_pa_sn": self.kappa_pa_sn, "rho_kg_m3": self.rho_kg_m3,
                        "v_m_s": self.v_m_s, "n": self.n},
            "d_min_simulated_mm": self.d_min_simulated_mm,
            "eccentricity_m": self.eccentricity_m,
            "section": asdict(s), "numerics": asdict(self.numerics),
            "rheology": self.rheology.as_dict(),
            "frequency_hz": self.frequency_hz, "dt_s": self.dt_s, "n_steps": self.n_steps,
            "end_time_s": self.n_steps * self.dt_s,
            "slab": {"depth_m": depth,
                     "mass_kg": s.moving_mass_per_length(self.rho_kg_m3) * depth,
                     "stiffness_n_m": s.stiffness_per_length_n_m2 * depth},
            "mesh": {"level": m.level, "n_cells": m.n_cells, "n_radial": m.n_radial,
                     "n_around": m.n_around,
                     "n_blocks": m.n_blocks, "first_cell_m": m.first_cell_m,
                     "cylinder_centre_x_m": m.x_centre, "axial_cyclic": m.axial},
            "commands": [list(c) for c in COMMANDS],
            "outputs": {"force": FORCE_FILE},
        }
        if self.method == "forced":
            out["motion"] = {"form": "x = A sin(omega t)", "amplitude_m": self.numerics.amplitude_m,
                             "omega_rad_s": 2 * math.pi * self.frequency_hz, "direction": [1, 0, 0]}
        else:
            out["outputs"]["state"] = STATE_FILE
            out["release"] = {"x0_m": -self.numerics.amplitude_m, "direction": [1, 0, 0]}
        return out


def foam_file(cls: str, location: str, obj: str, body: str, *,
              writer: str = "drillstring.cfd.case") -> str:
    """An OpenFOAM dictionary file: the FoamFile header, a line naming ``writer``, ``body``."""
    return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            f"    class       {cls};\n    location    \"{location}\";\n    object      {obj};\n}}\n"
            f"// written by {writer}\n\n" + body)


def control_dict(n_steps: int, dt_s: float, write_interval: int, functions: str) -> str:
    """Body of ``system/controlDict``: ``n_steps`` fixed steps of ``dt_s`` (s), fields every
    ``write_interval`` steps, the given function objects."""
    return (
        "application     pimpleFoam;\nstartFrom       startTime;\nstartTime       0;\n"
        f"stopAt          endTime;\nendTime         {n_steps * dt_s:.10g};\n"
        f"deltaT          {dt_s:.10g};\nwriteControl    timeStep;\n"
        f"writeInterval   {write_interval};\npurgeWrite      0;\nwriteFormat     ascii;\n"
        "writePrecision  10;\nwriteCompression off;\ntimeFormat      general;\n"
        "timePrecision   10;\nrunTimeModifiable false;\nadjustTimeStep  no;\n\n"
        "functions\n{\n" + functions + "}\n")


def _control_dict(spec: CaseSpec) -> str:
    s = spec.section
    rho = spec.rho_kg_m3
    centre = f"({spec.mesh().x_centre:.10g} 0 {s.depth_m / 2:.10g})"
    functions = (
        "    forces\n    {\n        type            forces;\n        libs            (forces);\n"
        "        writeControl    timeStep;\n        writeInterval   1;\n"
        "        patches         (cylinder);\n        rho             rhoInf;\n"
        f"        rhoInf          {rho:.10g};\n        CofR            {centre};\n    }}\n")
    if spec.method == "free-decay":
        functions += (
            "    sixDoFRigidBodyState\n    {\n        type            sixDoFRigidBodyState;\n"
            "        libs            (sixDoFRigidBodyState);\n"
            "        angleFormat     radians;\n    }\n")
    if spec.v_m_s > 0:
        functions += (
            "    meanU\n    {\n        type            volFieldValue;\n"
            "        libs            (fieldFunctionObjects);\n        fields          (U);\n"
            "        operation       volAverage;\n        regionType      all;\n"
            "        writeFields     false;\n        writeControl    timeStep;\n"
            "        writeInterval   10;\n    }\n")
    return control_dict(spec.n_steps, spec.dt_s, spec.n_steps, functions)


_SCHEMES = """ddtSchemes
{
    default         backward;
}

gradSchemes
{
    default         Gauss linear;
}

divSchemes
{
    default         none;
    div(phi,U)      Gauss linear;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}

laplacianSchemes
{
    default         Gauss linear corrected;
}

interpolationSchemes
{
    default         linear;
}

snGradSchemes
{
    default         corrected;
}
"""


def _fv_solution(spec: CaseSpec) -> str:
    num, tol = spec.numerics, spec.numerics.tolerance
    displacement = ""
    if spec.method == "forced":
        displacement = (
            "    \"cellDisplacement.*\"\n    {\n        solver          GAMG;\n"
            "        smoother        GaussSeidel;\n"
            f"        tolerance       {tol:g};\n        relTol          0;\n    }}\n")
    return (
        "solvers\n{\n"
        "    \"pcorr.*\"\n    {\n        solver          GAMG;\n"
        "        smoother        GaussSeidel;\n"
        f"        tolerance       {tol:g};\n        relTol          0;\n    }}\n"
        "    p\n    {\n        solver          GAMG;\n        smoother        GaussSeidel;\n"
        f"        tolerance       {tol:g};\n        relTol          0.01;\n    }}\n"
        "    pFinal\n    {\n        $p;\n        relTol          0;\n    }\n"
        "    \"U.*\"\n    {\n        solver          smoothSolver;\n"
        "        smoother        symGaussSeidel;\n"
        f"        tolerance       {tol:g};\n        relTol          0;\n    }}\n"
        + displacement + "}\n\n"
        "PIMPLE\n{\n    momentumPredictor yes;\n"
        f"    consistent      {'yes' if num.consistent else 'no'};\n"
        f"    nOuterCorrectors {num.n_outer};\n    nCorrectors     {num.n_correctors};\n"
        "    nNonOrthogonalCorrectors 0;\n    correctPhi      yes;\n"
        "    moveMeshOuterCorrectors yes;\n    pRefCell        0;\n    pRefValue       0;\n}\n")


def _dynamic_mesh_dict(spec: CaseSpec) -> str:
    head = "dynamicFvMesh   dynamicMotionSolverFvMesh;\n\n"
    if spec.method == "forced":
        return head + (
            "motionSolverLibs (fvMotionSolvers);\n\nmotionSolver    displacementLaplacian;\n\n"
            "displacementLaplacianCoeffs\n{\n"
            "    diffusivity     quadratic inverseDistance (cylinder);\n}\n")
    s, rho = spec.section, spec.rho_kg_m3
    m = spec.mesh()
    depth, zc = s.depth_m, s.depth_m / 2
    mass = s.moving_mass_per_length(rho) * depth
    inertia = 0.5 * mass * s.outer_radius_m**2
    gap = m.min_gap_m
    return head + (
        "motionSolverLibs (sixDoFRigidBodyMotion);\n\nmotionSolver    sixDoFRigidBodyMotion;\n\n"
        "sixDoFRigidBodyMotionCoeffs\n{\n    patches         (cylinder);\n"
        f"    innerDistance   {min(0.003, 0.25 * gap):.6g};\n"
        f"    outerDistance   {0.8 * gap:.6g};\n"
        f"    mass            {mass:.10g};\n"
        f"    centreOfMass    ({m.x_centre:.10g} 0 {zc:.10g});\n"
        f"    momentOfInertia ({inertia:.6g} {inertia:.6g} {inertia:.6g});\n"
        f"    rho             rhoInf;\n    rhoInf          {rho:.10g};\n"
        "    report          on;\n    accelerationRelaxation 0.5;\n"
        "    solver\n    {\n        type Newmark;\n    }\n"
        "    constraints\n    {\n        xLine\n        {\n"
        "            sixDoFRigidBodyMotionConstraint line;\n"
        f"            centreOfRotation ({m.x_centre:.10g} 0 {zc:.10g});\n"
        "            direction       (1 0 0);\n        }\n"
        "        fixedOrientation\n        {\n"
        "            sixDoFRigidBodyMotionConstraint orientation;\n        }\n    }\n"
        "    restraints\n    {\n        spring\n        {\n"
        "            sixDoFRigidBodyMotionRestraint linearSpring;\n"
        f"            anchor          ({spec.eccentricity_m:.10g} 0 {zc:.10g});\n"
        f"            refAttachmentPt ({m.x_centre:.10g} 0 {zc:.10g});\n"
        f"            stiffness       {s.stiffness_per_length_n_m2 * depth:.10g};\n"
        "            damping         0;\n            restLength      0;\n        }\n    }\n}\n")


def _ends(spec: CaseSpec) -> str:
    kind = "cyclic" if spec.v_m_s > 0 else "empty"
    return "".join(f"    {p}\n    {{\n        type            {kind};\n    }}\n"
                   for p in ("front", "back"))


def _velocity(spec: CaseSpec) -> str:
    if spec.v_m_s > 0:
        w = spec.mesh().axial_velocity(spec.v_m_s)
        internal = (f"nonuniform List<vector>\n{len(w)}\n(\n"
                    + "\n".join(f"(0 0 {x:.8g})" for x in w) + "\n)")
    else:
        internal = "uniform (0 0 0)"
    return ("dimensions      [0 1 -1 0 0 0 0];\n\n"
            f"internalField   {internal};\n\nboundaryField\n{{\n"
            "    cylinder\n    {\n        type            movingWallVelocity;\n"
            "        value           uniform (0 0 0);\n    }\n"
            "    wellbore\n    {\n        type            noSlip;\n    }\n" + _ends(spec) + "}\n")


def _pressure(spec: CaseSpec) -> str:
    return ("dimensions      [0 2 -2 0 0 0 0];\n\ninternalField   uniform 0;\n\nboundaryField\n{\n"
            "    cylinder\n    {\n        type            zeroGradient;\n    }\n"
            "    wellbore\n    {\n        type            zeroGradient;\n    }\n"
            + _ends(spec) + "}\n")


def _point_displacement(spec: CaseSpec) -> str:
    if spec.method == "forced":
        omega = 2 * math.pi * spec.frequency_hz
        cyl = ("        type            oscillatingDisplacement;\n"
               f"        amplitude       ({spec.numerics.amplitude_m:.10g} 0 0);\n"
               f"        omega           {omega:.10g};\n        value           uniform (0 0 0);\n")
    else:
        cyl = "        type            calculated;\n        value           uniform (0 0 0);\n"
    return ("dimensions      [0 1 0 0 0 0 0];\n\ninternalField   uniform (0 0 0);\n\n"
            "boundaryField\n{\n    cylinder\n    {\n" + cyl + "    }\n"
            "    wellbore\n    {\n        type            fixedValue;\n"
            "        value           uniform (0 0 0);\n    }\n" + _ends(spec) + "}\n")


def _fv_options(spec: CaseSpec) -> str:
    return ("axialFlow\n{\n    type            meanVelocityForce;\n    selectionMode   all;\n"
            f"    fields          (U);\n    Ubar            (0 0 {spec.v_m_s:.10g});\n}}\n")


def allrun_script(commands: tuple[tuple[str, ...], ...] = COMMANDS) -> str:
    """``Allrun``: the case's commands, each logged to ``log.<command>``."""
    lines = ["#!/bin/sh", "# Runs this case by hand; needs OpenFOAM v1912 in the environment",
             "# (Debian: apt-get install -y openfoam; . /usr/share/openfoam/etc/bashrc).",
             'cd "${0%/*}" || exit 1']
    lines += [f"{' '.join(c)} > log.{c[0]} 2>&1 || exit 1" for c in commands]
    return "\n".join(lines) + "\n"


def case_files(spec: CaseSpec) -> dict[str, str]:
    """Relative path → text of every file of the case."""
    files = {
        "system/blockMeshDict": foam_file("dictionary", "system", "blockMeshDict",
                                          spec.mesh().block_mesh_dict()),
        "system/controlDict": foam_file("dictionary", "system", "controlDict",
                                        _control_dict(spec)),
        "system/fvSchemes": foam_file("dictionary", "system", "fvSchemes", _SCHEMES),
        "system/fvSolution": foam_file("dictionary", "system", "fvSolution", _fv_solution(spec)),
        "constant/transportProperties": foam_file(
            "dictionary", "constant", "transportProperties", spec.rheology.transport_properties()),
        "constant/turbulenceProperties": foam_file(
            "dictionary", "constant", "turbulenceProperties", "simulationType  laminar;\n"),
        "constant/dynamicMeshDict": foam_file("dictionary", "constant", "dynamicMeshDict",
                                              _dynamic_mesh_dict(spec)),
        "0/U": foam_file("volVectorField", "0", "U", _velocity(spec)),
        "0/p": foam_file("volScalarField", "0", "p", _pressure(spec)),
        "0/pointDisplacement": foam_file("pointVectorField", "0", "pointDisplacement",
                                          _point_displacement(spec)),
        "Allrun": allrun_script(),
        SPEC_FILE: json.dumps(spec.record(), indent=2) + "\n",
    }
    if spec.v_m_s > 0:
        files["constant/fvOptions"] = foam_file("dictionary", "constant", "fvOptions",
                                                 _fv_options(spec))
    return files


def write_case(spec: CaseSpec, folder: str | Path, *, force: bool = False) -> Path:
    """Write the case for ``spec`` into ``folder`` (created) and return its path.

    Refuses an existing non-empty folder unless ``force``; even then it only
    replaces a folder that holds a ``case.json`` (a case this module wrote). The
    case is assembled in a temporary sibling folder and renamed into place, so a
    reader never sees a half-written case.
    """
    return write_case_files(case_files(spec), folder, force=force)


def write_case_files(files: Mapping[str, str], folder: str | Path, *,
                     force: bool = False) -> Path:
    """Write a case's files (relative path → text) as :func:`write_case` does.

    Shared by the 2-D cases and the 3-D segment cases (:mod:`drillstring.cfd.case3d`).
    """
    folder = Path(folder)
    if folder.exists() and any(folder.iterdir()):
        if not force:
            raise SimulationError(f"{folder} exists and is not empty; pass force=True "
                                  "(CLI: --force) to replace it")
        if not (folder / SPEC_FILE).is_file():
            raise SimulationError(f"{folder} holds no {SPEC_FILE}: not a case written by drillrsm; "
                                  "refusing to replace it even with force")
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=folder.parent))
    try:
        for rel, text in files.items():
            path = tmp / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
        (tmp / "Allrun").chmod(0o755)
        if folder.exists():
            shutil.rmtree(folder)
        tmp.rename(folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return folder


def read_record(folder: str | Path) -> dict:
    """The ``case.json`` of a case folder."""
    path = Path(folder) / SPEC_FILE
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SimulationError(f"{path} not found: not a drillrsm CFD case folder "
                              "(write one with drillstring.cfd.case.write_case)") from None
    except json.JSONDecodeError as err:
        raise SimulationError(f"{path}: not valid JSON ({err})") from None
